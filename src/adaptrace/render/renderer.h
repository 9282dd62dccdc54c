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
#include <vector>

namespace adaptrace {

class ProgressReporter;
struct AutoPixel;
struct Tile;
class TileExchange;

struct RenderOptions {
  RenderSettings settings;  // how each distributed effect is sampled
  int threads = 0;          // 0 = all hardware threads; more than TBB allows is clamped
  int tile_size = 16;
  uint64_t seed = 0;
  bool show_progress = false;
  // When set and it turns true, the render stops within about a pixel's work per thread;
  // pixels not rendered by then are black, with zero counts.
  const std::atomic<bool>* cancel = nullptr;
  // When set, the render is shared with other processes (distributed/): this process
  // renders the tiles the exchange hands it, and the exchange gathers the others' tiles.
  TileExchange* exchange = nullptr;
  // --time-budget: seconds the auto passes may take (0: no limit). A pass starts only when
  // the time so far plus its predicted time (the last pass's time per sample times its
  // samples) fits; the first pass always runs. Ignored with an exchange (the processes
  // would disagree on when to stop).
  double time_budget_s = 0;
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
  // Tiles rendered by each process (one entry without an exchange), over all passes.
  std::vector<uint64_t> tiles_per_process;
  const RayCounts& rays() const { return counts.rays; }
};

// Hands a render's tiles to several processes and gathers their results on one, the root,
// which then holds the whole film and the totals (src/adaptrace/distributed/ implements it
// over MPI). A pass is one sweep over the tiles: one for a render, several for the `auto`
// methods. The calls of one pass: BeginPass, then NextTile / TileDone from the render's
// threads, then EndPass.
class TileExchange {
 public:
  virtual ~TileExchange() = default;
  // A pass over `tiles` begins. On the root the other processes' tiles go into `film`
  // (null when their pixels travel as states instead: ShareAutoPixels) and their pixels
  // into `progress`.
  virtual void BeginPass(const std::vector<Tile>& tiles, Film* film,
                         ProgressReporter& progress) = 0;
  // The index of the next tile this process renders, or -1 when this pass has no more for
  // it. Thread-safe; may wait for the root.
  virtual int NextTile() = 0;
  // This process rendered tile `index`: `pixels_done` pixels with `counts`, into `film`
  // (null when the pixels travel otherwise: ShareAutoPixels). Thread-safe.
  virtual void TileDone(int index, const Film* film, const RenderCounts& counts,
                        size_t pixels_done) = 0;
  // This process renders nothing more in this pass; returns once the pass is over. On the
  // root, `counts` and `pixels_done` then include every process's tiles.
  virtual void EndPass(RenderCounts& counts, size_t& pixels_done) = 0;
  // Set when the render is to stop: this process was interrupted, or the root said so.
  virtual const std::atomic<bool>* cancel() const = 0;

  // The `auto` passes, after EndPass: every process's new states of the pixels that were
  // `active` in the tiles it rendered reach every process, so that all take the same
  // decisions for the next pass. Returns the indices that came from other processes.
  struct SharedPixels {
    std::vector<size_t> from_others;
    bool cancelled = false;  // some process was interrupted
  };
  virtual SharedPixels ShareAutoPixels(std::vector<AutoPixel>& pixels,
                                       const std::vector<uint8_t>& active) = 0;

  // The nested auto passes (nested_passes.h), between passes: the root's `bytes` (which
  // pixels are rendered again, at what target) replace every other process's. Returns
  // whether some process was interrupted.
  virtual bool ShareFromRoot(std::vector<uint8_t>& bytes) = 0;

  // At the end of the render: sums the effect times and the threads over the processes,
  // and fills result.tiles_per_process (on the root).
  virtual void Finish(RenderResult& result) = 0;
};

RenderResult Render(const Scene& scene, const RenderOptions& options);

// The threads a render asking for `requested` (0 = all) gets: at most what oneTBB allows
// this process (tbb::global_control's max_allowed_parallelism, by default the cores in the
// affinity mask). Asking TBB for more only makes it print a warning and run that many.
int GrantedThreads(int requested);
// What GrantedThreads(0) gives: the threads TBB would use for a render.
int AvailableThreads();

}  // namespace adaptrace
