#pragma once
// The camera samples of one pixel. Antialiasing, motion blur and depth of field are all
// domains of the camera ray, so they nest the way Cook et al. nest them: camera sample j
// carries film position j, time j and lens point j together. A pixel shoots
//     N = max(N_aa, N_motion, N_dof)
// camera rays (an effect that is off counts 1); an effect with fewer samples than N
// reuses its pattern cyclically (sample j uses that effect's slot j mod N_effect).
// Effects that are `auto` take sample j of their sequence itself (film, lens and time are
// dimensions 0-1, 2-3 and 4 of one Sobol point), so a count that doubles continues them.

#include <adaptrace/render/camera.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/random.h>

namespace adaptrace {

// A pixel's random stream and the camera-sample streams derived from it, each derived once
// per pixel rather than once per sample (and only when an effect that is on draws from it).
struct PixelStreams {
  RandomStream pixel;
  RandomStream film, time, lens;  // streams::kFilm, kTime, kLens
  RandomStream Child(uint64_t tag) const { return pixel.Child(tag); }
};

class PixelSampler {
 public:
  explicit PixelSampler(const RenderSettings& settings);

  // Camera rays per pixel for uniform methods.
  int samples_per_pixel() const { return samples_; }

  // The streams of the pixel whose random stream is `pixel`.
  PixelStreams Streams(const RandomStream& pixel) const;
  // Camera sample j of pixel (x, y).
  CameraSample Sample(int x, int y, int j, const PixelStreams& pixel) const {
    return SampleAt(x, y, j, pixel, FilmOffset(j, pixel));
  }
  // The same with the position inside the pixel given (offset in [0,1)^2), e.g. by SQM.
  CameraSample SampleAt(int x, int y, int j, const PixelStreams& pixel, Vec2 offset) const;
  // Where in the pixel sample j lands: the centre without antialiasing, uniformly random
  // for uniform, FUM, TUM and auto (their samples continue one sequence), jittered for
  // stratified.
  Vec2 FilmOffset(int j, const PixelStreams& pixel) const;

 private:
  static int Count(const EffectSettings& e) { return e.method == Method::kBaseline ? 1 : e.rays; }
  RenderSettings settings_;
  int samples_;
};

}  // namespace adaptrace
