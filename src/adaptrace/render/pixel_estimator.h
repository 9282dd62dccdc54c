#pragma once
// The colour of one pixel, by the pixel-domain method in force:
//
//   uniform / stratified (aa), uniform / jittered (motion), uniform (dof):
//       N = max(N_aa, N_motion, N_dof) camera samples, averaged (pixel_sampler.h)
//   FUM:  centre ray + 4 random rays; if their mean differs from the centre by > eps,
//         the full N random rays (the 4 test rays are the first 4 of them)
//   TUM:  the same test, then 8, 16, ... random rays until the mean moves by < eps, or N
//   SQM:  one random ray per pixel quadrant, recursing into quadrants whose colour differs
//         from the mean by > eps, to sqm_depth levels (sqm_reuse keeps parent samples)
//   adaptive motion blur: 5 rays at 0, 1/4, 1/2, 3/4 and 1 of the shutter; if any two
//         differ by > eps, the full N evenly spread times
// An unrefined FUM/TUM pixel is the mean of its 5 test rays; an unrefined motion pixel
// the mean of its 5 test times. Camera rays are traced in packets of 8 where the method
// knows several at once.

#include <adaptrace/render/integrator.h>
#include <adaptrace/render/pixel_sampler.h>
#include <adaptrace/render/ray_counts.h>
#include <adaptrace/render/scene.h>

namespace adaptrace {

class PixelEstimator {
 public:
  PixelEstimator(const Scene& scene, const RenderSettings& settings, uint64_t seed);

  Rgb Estimate(int x, int y, PixelCounts& counts) const;

  // Whether pixels must go one by one (adaptive or several samples per pixel); otherwise
  // one camera ray per pixel, which the renderer traces in packets across pixels.
  bool OneRayPerPixel() const { return one_ray_per_pixel_; }
  // Counts a pixel's camera rays, as aa, motion and dof points (refined only for the
  // adaptive ones).
  void CountPixel(PixelCounts& counts, uint32_t camera_rays, bool refined) const;
  // EffectTimer mask of the pixel effects (aa, motion, dof) that are on.
  uint32_t PixelTimerMask() const { return pixel_timer_mask_; }
  const Integrator& integrator() const { return integrator_; }
  const PixelSampler& sampler() const { return sampler_; }

 private:
  // Traces `count` camera samples in packets and shades them; path_ids name each one's
  // path stream. Writes one colour per sample.
  void Trace(const CameraSample* samples, const uint64_t* path_ids, int count,
             const PixelStreams& pixel, PixelCounts& counts, Rgb* colours) const;
  // Sum of the pixel sampler's samples [begin, end).
  Rgb UniformSum(int x, int y, const PixelStreams& pixel, int begin, int end,
                 PixelCounts& counts) const;
  Rgb Fum(int x, int y, const PixelStreams& pixel, PixelCounts& counts, bool thresholded) const;
  Rgb Sqm(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const;
  Rgb AdaptiveMotion(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const;

  const Scene& scene_;
  RenderSettings settings_;
  uint64_t seed_;
  Integrator integrator_;
  PixelSampler sampler_;
  bool one_ray_per_pixel_;
  uint32_t pixel_timer_mask_ = 0;
};

}  // namespace adaptrace
