#include <adaptrace/integrator.h>
#include <adaptrace/progress.h>
#include <adaptrace/renderer.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <array>
#include <chrono>

namespace adaptrace {

namespace {

struct Tile {
  int x0, y0, x1, y1;
};

std::vector<Tile> MakeTiles(int width, int height, int size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += size)
    for (int x = 0; x < width; x += size)
      tiles.push_back({x, y, std::min(x + size, width), std::min(y + size, height)});
  return tiles;
}

// One tile: camera rays through pixel centres, traced 8 at a time as an Embree packet
// (they are coherent), then each hit shaded on its own.
void RenderTile(const Scene& scene, const Integrator& integrator, const RenderOptions& options,
                const Tile& tile, Film& film, ProgressReporter& progress) {
  constexpr int kPacket = Accelerator::kPacketSize;
  std::array<Ray, kPacket> rays;
  std::array<SurfaceHit, kPacket> hits;
  bool found[kPacket];
  uint64_t tile_rays = 0;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x_start = tile.x0; x_start < tile.x1; x_start += kPacket) {
      const int count = std::min(kPacket, tile.x1 - x_start);
      for (int i = 0; i < count; ++i) {
        CameraSample sample;
        sample.film = {static_cast<float>(x_start + i) + 0.5f, static_cast<float>(y) + 0.5f};
        rays[i] = scene.camera().GenerateRay(sample);
      }
      scene.accelerator().IntersectPacket(rays.data(), count, hits.data(), found);
      for (int i = 0; i < count; ++i) {
        const int x = x_start + i;
        RayCounts counts;
        counts.camera = 1;
        const Rgb colour = integrator.Shade(rays[i], found[i] ? &hits[i] : nullptr, 0,
                                            PixelStream(options.seed, x, y), counts);
        film.Set(x, y, colour, counts);
        tile_rays += counts.total();
      }
    }
  }
  progress.Add(static_cast<uint64_t>(tile.x1 - tile.x0) * (tile.y1 - tile.y0), tile_rays);
}

}  // namespace

RenderResult Render(const Scene& scene, const RenderOptions& options) {
  const int width = scene.camera().width(), height = scene.camera().height();
  RenderResult result{Film(width, height), {}, 0, 0};
  const std::vector<Tile> tiles = MakeTiles(width, height, std::max(1, options.tile_size));
  const Integrator integrator(scene);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  result.threads = threads;

  const auto start = std::chrono::steady_clock::now();
  {
    ProgressReporter progress("render", static_cast<uint64_t>(width) * height, options.show_progress);
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const auto& range) {
        for (size_t i = range.begin(); i != range.end(); ++i)
          RenderTile(scene, integrator, options, tiles[i], result.film, progress);
      });
    });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.rays = result.film.TotalRays();
  return result;
}

}  // namespace adaptrace
