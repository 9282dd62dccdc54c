#include <adaptrace/pixel_sampler.h>
#include <adaptrace/sample_streams.h>
#include <adaptrace/sampling.h>

#include <algorithm>

namespace adaptrace {

PixelSampler::PixelSampler(const RenderSettings& settings)
    : settings_(settings),
      samples_(std::max({Count(settings.aa), Count(settings.motion), Count(settings.dof)})) {}

CameraSample PixelSampler::Sample(int x, int y, int j, const RandomStream& pixel) const {
  CameraSample sample;
  Vec2 offset{0.5f, 0.5f};
  const EffectSettings& aa = settings_.aa;
  if (aa.method == Method::kUniform) {
    offset = pixel.Child(streams::kFilm).Uniform2D(j % aa.rays);
  } else if (aa.method == Method::kStratified) {
    offset =
        StratifiedSample(j % aa.rays, aa.rays, pixel.Child(streams::kFilm).Uniform2D(j % aa.rays));
  }
  sample.film = {static_cast<float>(x) + offset.x, static_cast<float>(y) + offset.y};

  const EffectSettings& motion = settings_.motion;
  if (motion.method == Method::kUniform) {
    sample.time = EvenTime(j % motion.rays, motion.rays);
  } else if (motion.method == Method::kJittered) {
    const int slot = j % motion.rays;
    sample.time = JitteredTime(slot, motion.rays, pixel.Child(streams::kTime).Uniform(slot));
  }

  if (settings_.dof.method == Method::kUniform)
    sample.lens = pixel.Child(streams::kLens).Uniform2D(j % settings_.dof.rays);
  return sample;
}

}  // namespace adaptrace
