#include <adaptrace/errors.h>
#include <adaptrace/image_io.h>
#include <adaptrace/method_comparison.h>
#include <adaptrace/random.h>
#include <adaptrace/scene_file.h>
#include <fmt/format.h>

namespace adaptrace {

namespace {

uint64_t HashText(const std::string& text, uint64_t hash) {
  for (unsigned char c : text) hash = HashCombine(hash, c);
  return hash;
}

std::string SettingsKey(const RenderSettings& settings) {
  std::string key;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    key += fmt::format("{}:{}:{}:{}:{}:{};", EffectName(e), MethodName(e, s.method), s.rays, s.eps,
                       s.sqm_depth, s.sqm_reuse);
  }
  return key;
}

}  // namespace

RenderSettings ReferenceSettings(const RenderSettings& base, Effect effect, int rays) {
  RenderSettings settings = base;
  EffectSettings& s = settings[effect];
  s.method = effect == Effect::kAa ? Method::kStratified : Method::kUniform;
  s.rays = rays;
  return settings;
}

Image ReferenceImage(const Scene& scene, Effect effect, const ReferenceOptions& reference,
                     const RenderOptions& options, bool* rendered) {
  RenderOptions reference_options = options;
  reference_options.settings = ReferenceSettings(options.settings, effect, reference.rays);
  std::filesystem::path cached;
  if (!reference.cache_dir.empty()) {
    // Everything the image depends on: the scene (as its file text), settings and seed.
    uint64_t hash = HashText(SceneToJson(scene.description()), 0x5eed);
    hash = HashText(SettingsKey(reference_options.settings), hash);
    hash = HashCombine(hash, options.seed);
    cached = reference.cache_dir / fmt::format("reference-{:016x}.exr", hash);
    if (std::filesystem::exists(cached)) {
      if (rendered) *rendered = false;
      return ReadExr(cached);
    }
  }
  const RenderResult result = Render(scene, reference_options);
  Image image = result.film.ToImage();
  if (!cached.empty()) {
    std::filesystem::create_directories(reference.cache_dir);
    WriteExr(cached, image);
  }
  if (rendered) *rendered = true;
  return image;
}

std::vector<MethodResult> CompareMethods(
    const Scene& scene, const std::vector<MethodRun>& runs, const Image& reference,
    const RenderOptions& options,
    const std::function<void(int, int, const std::string&)>& progress) {
  std::vector<MethodResult> results;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (progress) progress(static_cast<int>(i), static_cast<int>(runs.size()), runs[i].label);
    RenderOptions run_options = options;
    run_options.settings = runs[i].settings;
    RenderResult rendered = Render(scene, run_options);
    MethodResult result{runs[i],
                        rendered.seconds,
                        rendered.counts,
                        rendered.film.ToImage(),
                        std::move(rendered.film),
                        {},
                        0};
    result.errors = CompareImages(result.image, reference);
    result.rays_per_pixel = static_cast<double>(result.counts.rays.total()) /
                            (static_cast<double>(result.image.width) * result.image.height);
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace adaptrace
