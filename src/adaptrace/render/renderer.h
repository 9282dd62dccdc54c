#pragma once
// Renders a scene into a film: square tiles spread over oneTBB worker threads. Every
// pixel's random numbers come from (seed, pixel), so the image is the same bit for bit
// for any thread count and tile order.

#include <adaptrace/render/film.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/effect_timer.h>

#include <atomic>
#include <cstdint>

namespace adaptrace {

struct RenderOptions {
  RenderSettings settings;  // how each distributed effect is sampled
  int threads = 0;          // 0 = all hardware threads; more than TBB allows is clamped
  int tile_size = 16;
  uint64_t seed = 0;
  bool show_progress = false;
  // When set and it turns true, the render stops within about a pixel's work per thread;
  // pixels not rendered by then are black, with zero counts.
  const std::atomic<bool>* cancel = nullptr;
};

struct RenderResult {
  Film film;
  RenderCounts counts;  // totals: rays by kind, and per effect
  double seconds = 0;   // wall time of the render itself (not scene loading)
  int threads = 0;      // threads granted (GrantedThreads), as the per-effect times use
  bool cancelled = false;
  size_t pixels_done = 0;  // pixels actually rendered (all of them unless cancelled)
  // Thread time inside each effect's estimator (effect_timer.h), summed over threads.
  EffectSeconds effect_seconds;
  const RayCounts& rays() const { return counts.rays; }
};

RenderResult Render(const Scene& scene, const RenderOptions& options);

// The threads a render asking for `requested` (0 = all) gets: at most what oneTBB allows
// this process (tbb::global_control's max_allowed_parallelism, by default the cores in the
// affinity mask). Asking TBB for more only makes it print a warning and run that many.
int GrantedThreads(int requested);
// What GrantedThreads(0) gives: the threads TBB would use for a render.
int AvailableThreads();

}  // namespace adaptrace
