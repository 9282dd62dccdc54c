#pragma once
// The colour of one pixel, by the pixel-domain method in force:
//
//   uniform / stratified (aa), uniform / jittered (motion), uniform (dof):
//       N = max(N_aa, N_motion, N_dof) camera samples, averaged (pixel_sampler.h)
//   FUM, TUM (adaptive/pixel_methods.h), SQM (adaptive/sqm.h), adaptive motion blur
//       (adaptive/adaptive_motion.h): the methods of adaptive/, over the pixel as their
//       domain (PixelDomain: the uniform pattern's camera samples, the centre, the shutter
//       test times)
// Camera rays are traced in packets of 8 where the method knows several at once.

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
  // The pixel methods of adaptive/ over the pixel's domain: FUM or TUM
  // (adaptive/pixel_methods.h), SQM (adaptive/sqm.h), adaptive motion
  // (adaptive/adaptive_motion.h).
  class PixelDomain;
  Rgb CentreTested(int x, int y, const PixelStreams& pixel, PixelCounts& counts,
                   Method method) const;
  Rgb Quadrants(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const;
  Rgb MotionTested(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const;

  const Scene& scene_;
  RenderSettings settings_;
  uint64_t seed_;
  Integrator integrator_;
  PixelSampler sampler_;
  bool one_ray_per_pixel_;
  uint32_t pixel_timer_mask_ = 0;
};

}  // namespace adaptrace
