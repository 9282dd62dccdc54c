#pragma once
// The renderer's parallel loop: square tiles over oneTBB worker threads in an arena of the
// granted size, each thread's effect timers collected. Shared by the one-pass renderer and
// the `auto` passes (renderer.cpp, auto_passes.cpp); a tile's pixels depend only on
// (seed, pixel), so the order the tiles run in changes nothing.

#include <adaptrace/util/effect_timer.h>
#include <adaptrace/util/thread_sanitizer.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <vector>

namespace adaptrace {

struct Tile {
  int x0, y0, x1, y1;
};

inline std::vector<Tile> MakeTiles(int width, int height, int size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += size)
    for (int x = 0; x < width; x += size)
      tiles.push_back({x, y, std::min(x + size, width), std::min(y + size, height)});
  return tiles;
}

// Runs body(tile) for every tile on `threads` threads; the time each spends in an effect's
// estimator goes to that thread's entry of `ticks`.
template <class Body>
void ForEachTile(const std::vector<Tile>& tiles, int threads,
                 tbb::enumerable_thread_specific<EffectTicks>& ticks, Body&& body) {
  tbb::task_arena arena(threads);
  // TBB's hand-overs are invisible to TSan (thread_sanitizer.h): state them, with one
  // address per direction so that the tiles stay unordered among themselves.
  TsanRelease(&tiles);  // what the caller made (film, scene), to the workers
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const auto& range) {
      TsanAcquire(&tiles);
      for (size_t i = range.begin(); i != range.end(); ++i) {
        SetThreadEffectTicks(&ticks.local());
        body(tiles[i]);
        SetThreadEffectTicks(nullptr);
      }
      TsanRelease(&ticks);  // the tiles' pixels, to the caller below
    });
  });
  TsanAcquire(&ticks);
}

// The same with the tiles handed out by `next` (an index into `tiles`, -1 when none is left):
// `threads` lanes each take tiles until it says none is left (a TileExchange's NextTile).
template <class Next, class Body>
void ForEachTileFrom(const std::vector<Tile>& tiles, Next&& next, int threads,
                     tbb::enumerable_thread_specific<EffectTicks>& ticks, Body&& body) {
  tbb::task_arena arena(threads);
  TsanRelease(&tiles);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, threads, 1),
        [&](const auto& lanes) {
          TsanAcquire(&tiles);
          for (int lane = lanes.begin(); lane != lanes.end(); ++lane)
            for (int i = next(); i >= 0; i = next()) {
              SetThreadEffectTicks(&ticks.local());
              body(i, tiles[static_cast<size_t>(i)]);
              SetThreadEffectTicks(nullptr);
            }
          TsanRelease(&ticks);
        },
        tbb::simple_partitioner());
  });
  TsanAcquire(&ticks);
}

}  // namespace adaptrace
