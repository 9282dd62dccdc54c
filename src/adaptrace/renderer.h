#pragma once
// Renders a scene into a film: square tiles spread over oneTBB worker threads. Every
// pixel's random numbers come from (seed, pixel), so the image is the same bit for bit
// for any thread count and tile order.

#include <adaptrace/film.h>
#include <adaptrace/scene.h>

#include <cstdint>

namespace adaptrace {

struct RenderOptions {
  int threads = 0;  // 0 = all hardware threads
  int tile_size = 16;
  uint64_t seed = 0;
  bool show_progress = false;
};

struct RenderResult {
  Film film;
  RayCounts rays;       // totals, summed from the film
  double seconds = 0;   // wall time of the render itself (not scene loading)
  int threads = 0;      // threads actually used
};

RenderResult Render(const Scene& scene, const RenderOptions& options);

}  // namespace adaptrace
