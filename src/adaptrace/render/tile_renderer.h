#pragma once
// One tile of a one-pass render into a film: per pixel (PixelEstimator::Estimate), or, when
// every pixel is one camera ray, in packets along its rows. Shared by the one-pass renderer
// and the re-rendering passes of the nested auto effects (renderer.cpp, nested_passes.cpp).

#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/render/tile_loop.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace adaptrace {

class TileRenderer {
 public:
  // `only`, when set, names the pixels to render (1 per pixel, row by row): the others are
  // set black with zero counts, and every pixel is rendered on its own (no packets).
  TileRenderer(const Scene& scene, const RenderOptions& options,
               const std::vector<uint8_t>* only = nullptr);

  // Renders one tile into the film; returns its counts. Stops early when cancelled,
  // leaving the rest of the tile black.
  RenderCounts Render(const Tile& tile, Film& film, size_t& pixels_done) const;

  static void FillBlack(const Tile& region, Film& film);

 private:
  struct PacketBuffers;
  bool Cancelled() const {
    return options_.cancel && options_.cancel->load(std::memory_order_relaxed);
  }
  void RenderRowOneRayPerPixel(int x0, int x1, int y, PacketBuffers& b, Film& film,
                               RenderCounts& totals) const;

  const Scene& scene_;
  const RenderOptions& options_;
  PixelEstimator estimator_;
  const std::vector<uint8_t>* only_;
  PixelCounts one_ray_pixel_;      // the counts of a pixel's one camera ray, before shading
  bool samples_randomly_ = false;  // some effect's method draws random numbers
};

// What one sweep over tiles rendered (with an exchange, on the root: every process's).
struct TilePassTotals {
  RenderCounts counts;
  size_t pixels_done = 0;
  uint64_t tiles = 0;  // tiles this process rendered
};

// One sweep of `renderer` over `tiles` into `film` on `threads` threads, shared with the
// other processes when options.exchange is set; the progress bar says `label` and counts
// `pixels` pixels.
TilePassTotals RenderTiles(const TileRenderer& renderer, const std::vector<Tile>& tiles, Film& film,
                           const RenderOptions& options, int threads,
                           tbb::enumerable_thread_specific<EffectTicks>& ticks,
                           const std::string& label, uint64_t pixels);

// The end of a render of tiles: its wall time since `start`, the effect times summed over
// the threads, and (with an exchange) over the processes, the tiles each process rendered.
void FinishTileRender(RenderResult& result, const RenderOptions& options,
                      std::chrono::steady_clock::time_point start, const TickClock& clock,
                      tbb::enumerable_thread_specific<EffectTicks>& ticks,
                      uint64_t tiles_rendered);

}  // namespace adaptrace
