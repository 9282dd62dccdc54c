#pragma once
// Small renders of built-in scenes for the sampler tests (sampler_test.cpp,
// sampler_stratified_render_test.cpp): one render, and how fast a sampler's uniform
// estimate converges against a 2048-ray Sobol reference.

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/render_settings.h>

#include <cmath>
#include <string>

namespace adaptrace::testing {

// builtin:NAME at 32 x 24; "lens" is the default scene with a thin lens (depth of field).
inline RenderResult RenderSmall(const std::string& name, const RenderSettings& settings,
                                int threads, int tile, uint64_t seed = 0) {
  SceneDescription d = MakeBuiltinScene(name == "lens" ? "default" : name);
  if (name == "lens") d.camera.aperture_radius = 0.15f;
  d.image = {32, 24};
  RenderOptions options;
  options.settings = settings;
  options.threads = threads;
  options.tile_size = tile;
  options.seed = seed;
  return Render(Scene(d), options);
}

struct Convergence {
  double slope;         // of relMSE against N, from N = 16 to 256
  double error_at_256;  // relMSE
};

// `method` of `effect` at 16 and 256 rays under `sampler`, against a 2048-ray Sobol
// reference rendered with `reference_seed`.
inline Convergence Measure(const std::string& scene, Effect effect, Method method,
                           SampleSequence sampler, uint64_t reference_seed = 0) {
  RenderSettings reference_settings;
  reference_settings[effect] = {method, 2048, 0};
  reference_settings.sampler = SampleSequence::kSobol;
  const Image reference =
      RenderSmall(scene, reference_settings, 2, 16, reference_seed).film.ToImage();
  double errors[2];
  const int counts[2] = {16, 256};
  for (int i = 0; i < 2; ++i) {
    RenderSettings s;
    s.sampler = sampler;
    s[effect] = {method, counts[i], 0};
    errors[i] = RelativeMse(RenderSmall(scene, s, 2, 16).film.ToImage(), reference);
  }
  return {std::log(errors[1] / errors[0]) / std::log(16.0), errors[1]};
}

}  // namespace adaptrace::testing
