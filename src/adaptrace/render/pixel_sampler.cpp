#include <adaptrace/render/pixel_sampler.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/sampling.h>

#include <algorithm>

namespace adaptrace {

namespace {
// j mod n for the slot of an effect with n samples: usually j < n (the effect with the most
// samples, or the first n), and then no integer division.
int Slot(int j, int n) { return j < n ? j : j % n; }
}  // namespace

PixelSampler::PixelSampler(const RenderSettings& settings)
    : settings_(settings),
      samples_(std::max({Count(settings.aa), Count(settings.motion), Count(settings.dof)})) {}

PixelStreams PixelSampler::Streams(const RandomStream& pixel) const {
  PixelStreams out{pixel, RandomStream(), RandomStream(), RandomStream()};
  if (settings_.aa.method != Method::kBaseline) out.film = pixel.Child(streams::kFilm);
  // Under the Sobol sampler the film position, lens and time of camera sample j are
  // dimensions 0-1, 2-3 and 4 of one sequence's point j: stratified together.
  if (settings_.motion.method == Method::kJittered || settings_.motion.method == Method::kAuto)
    out.time = pixel.Child(streams::kTime).WithDimensions(4);
  if (settings_.dof.method == Method::kUniform || settings_.dof.method == Method::kAuto)
    out.lens = pixel.Child(streams::kLens).WithDimensions(2);
  return out;
}

Vec2 PixelSampler::FilmOffset(int j, const PixelStreams& pixel) const {
  const EffectSettings& aa = settings_.aa;
  switch (aa.method) {
    case Method::kUniform:
      return pixel.film.Uniform2D(Slot(j, aa.rays));
    case Method::kFum:
    case Method::kTum:
    case Method::kAuto:  // one sequence that the count may double into
      return pixel.film.Uniform2D(j);
    case Method::kStratified: {
      const int slot = Slot(j, aa.rays);
      return StratifiedSample(slot, aa.rays, pixel.film.Uniform2D(slot));
    }
    default:
      return {0.5f, 0.5f};
  }
}

CameraSample PixelSampler::SampleAt(int x, int y, int j, const PixelStreams& pixel,
                                    Vec2 offset) const {
  CameraSample sample;
  sample.film = {static_cast<float>(x) + offset.x, static_cast<float>(y) + offset.y};
  const EffectSettings& motion = settings_.motion;
  // Stratified film cells follow j row by row, and so would the shutter slices: paired as
  // they come, position and time would move together (the top of the pixel seen early in
  // the shutter), which biases moving edges. The slices are shuffled per pixel instead.
  const auto time_slot = [&] {
    const int slot = Slot(j, motion.rays);
    if (settings_.aa.method != Method::kStratified) return slot;
    return PermutedIndex(slot, motion.rays, HashCombine(pixel.pixel.key(), streams::kTime));
  };
  if (motion.method == Method::kUniform || motion.method == Method::kAdaptive) {
    sample.time = EvenTime(time_slot(), motion.rays);
  } else if (motion.method == Method::kJittered) {
    const int slot = time_slot();
    sample.time = JitteredTime(slot, motion.rays, pixel.time.Uniform(slot));
  } else if (motion.method == Method::kAuto) {
    sample.time = pixel.time.Uniform(j);
  }
  if (settings_.dof.method == Method::kUniform)
    sample.lens = pixel.lens.Uniform2D(Slot(j, settings_.dof.rays));
  else if (settings_.dof.method == Method::kAuto)
    sample.lens = pixel.lens.Uniform2D(j);
  return sample;
}

}  // namespace adaptrace
