#pragma once
// The colour of one pixel, by the pixel-domain method in force:
//
//   uniform / stratified (aa), uniform / jittered (motion), uniform (dof):
//       N = max(N_aa, N_motion, N_dof) camera samples, averaged (pixel_sampler.h)
//   FUM, TUM (adaptive/pixel_methods.h), SQM (adaptive/sqm.h), adaptive motion blur
//       (adaptive/adaptive_motion.h): the methods of adaptive/, over the pixel as their
//       domain (PixelDomain: the uniform pattern's camera samples, the centre, the shutter
//       test times)
//   auto (any of aa, motion, dof; adaptive/auto_method.h): camera sample j of the joint
//       sequence, the count doubling from a forced minimum until the pixel's estimated
//       relMSE meets the target; the renderer runs it pass by pass over the image
//       (render/auto_passes.h), so a pixel's state (AutoPixel) lives between the passes
// Camera rays are traced in packets of 8 where the method knows several at once.

#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/adaptive/surface_gate.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/pixel_sampler.h>
#include <adaptrace/render/ray_counts.h>
#include <adaptrace/render/scene.h>

namespace adaptrace {

// The forced minimum of the `auto` pixel: 16 samples, one per block of the error estimate
// (BlockedMean), and every 2D stratum of a 4x4 grid under the Sobol sampler.
inline constexpr int kAutoMinSamples = 16;

// One pixel's `auto` samples so far, kept between the renderer's passes.
struct AutoPixel {
  AutoPoint point;     // the samples' blocked mean and its estimated error
  SurfaceGate gate;    // what they hit
  PixelCounts counts;  // the rays of the shading (camera rays and pixel effects: AutoCounts)
};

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

  // Whether some pixel effect is auto: then the renderer runs passes of AutoStep.
  bool UsesAuto() const { return auto_; }
  const AutoSettings& auto_settings() const { return auto_settings_; }
  const StoppingSchedule& auto_schedule() const { return auto_schedule_; }
  // Draws pixel (x, y)'s first count of samples into a fresh state, or doubles its count.
  void AutoStep(int x, int y, AutoPixel& pixel) const;
  // The pixel's counts as the film keeps them: its camera rays, aa / motion / dof points
  // (refined: past the forced minimum), and its shading's rays.
  PixelCounts AutoCounts(const AutoPixel& pixel) const;
  const PixelSampler& sampler() const { return sampler_; }

 private:
  // Traces `count` camera samples in packets and shades them; path_ids name each one's
  // path stream. Writes one colour per sample, and what it hit when `keys` is given.
  void Trace(const CameraSample* samples, const uint64_t* path_ids, int count,
             const PixelStreams& pixel, PixelCounts& counts, Rgb* colours,
             SurfaceKey* keys = nullptr) const;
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
  bool auto_ = false;
  AutoSettings auto_settings_;
  StoppingSchedule auto_schedule_;
};

}  // namespace adaptrace
