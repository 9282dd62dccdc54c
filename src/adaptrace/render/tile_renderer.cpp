#include <adaptrace/render/integrator.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/tile_renderer.h>
#include <adaptrace/util/progress.h>

#include <array>
#include <mutex>

namespace adaptrace {

namespace {
constexpr int kPacket = Accelerator::kPacketSize;
}  // namespace

// A packet's rays, hits and per-pixel state, made once per tile (not per row or pixel:
// their initialisation showed in profiles).
struct TileRenderer::PacketBuffers {
  std::array<Ray, kPacket> rays;
  HitPacket hits;
  std::array<RandomStream, kPacket> paths;
  std::array<PixelCounts, kPacket> counts;
};

TileRenderer::TileRenderer(const Scene& scene, const RenderOptions& options,
                           const std::vector<uint8_t>* only)
    : scene_(scene),
      options_(options),
      estimator_(scene, options.settings, options.seed),
      only_(only) {
  estimator_.CountPixel(one_ray_pixel_, 1, false);
  for (Effect e : kAllEffects) samples_randomly_ |= options.settings[e].method != Method::kBaseline;
}

RenderCounts TileRenderer::Render(const Tile& tile, Film& film, size_t& pixels_done) const {
  RenderCounts totals;
  PacketBuffers buffers;
  const int width = film.width();
  for (int y = tile.y0; y < tile.y1; ++y) {
    if (Cancelled()) {
      FillBlack({tile.x0, y, tile.x1, tile.y1}, film);
      return totals;
    }
    if (!only_ && estimator_.OneRayPerPixel()) {
      RenderRowOneRayPerPixel(tile.x0, tile.x1, y, buffers, film, totals);
      pixels_done += tile.x1 - tile.x0;
      continue;
    }
    for (int x = tile.x0; x < tile.x1; ++x) {
      if (only_ && !(*only_)[static_cast<size_t>(y) * width + x]) {
        film.Set(x, y, Rgb(0.0f), PixelCounts{});
        continue;
      }
      if (Cancelled()) {
        FillBlack({x, y, tile.x1, y + 1}, film);
        FillBlack({tile.x0, y + 1, tile.x1, tile.y1}, film);
        return totals;
      }
      PixelCounts counts;
      const Rgb colour = estimator_.Estimate(x, y, counts);
      film.Set(x, y, colour, counts);
      totals += counts;
      ++pixels_done;
    }
  }
  return totals;
}

void TileRenderer::FillBlack(const Tile& region, Film& film) {
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) film.Set(x, y, Rgb(0.0f), PixelCounts{});
}

// One camera ray per pixel: packets run along the row, across pixels.
void TileRenderer::RenderRowOneRayPerPixel(int x0, int x1, int y, PacketBuffers& b, Film& film,
                                           RenderCounts& totals) const {
  for (int x_start = x0; x_start < x1; x_start += kPacket) {
    const int count = std::min(kPacket, x1 - x_start);
    const EffectTimer timer(estimator_.PixelTimerMask());
    for (int i = 0; i < count; ++i) {
      // Without a sampling method nothing draws from the streams: not worth hashing.
      const PixelStreams pixel =
          samples_randomly_ ? estimator_.sampler().Streams(PixelStream(
                                  options_.seed, x_start + i, y, options_.settings.sampler))
                            : PixelStreams{};
      scene_.camera().GenerateRay(estimator_.sampler().Sample(x_start + i, y, 0, pixel), b.rays[i]);
      b.paths[i] = estimator_.integrator().Branch(pixel.pixel, streams::kPath);
    }
    scene_.accelerator().IntersectPacket(b.rays.data(), count, &b.hits);
    PixelCounts* counts[kPacket];
    for (int i = 0; i < count; ++i) {
      b.counts[i] = one_ray_pixel_;
      counts[i] = &b.counts[i];
    }
    Rgb colours[kPacket];
    estimator_.integrator().ShadePacket(b.rays.data(), b.hits, count, b.paths.data(), counts,
                                        colours);
    // The packet's counts summed in 32 bits (a few rays per pixel), then into the totals.
    PixelCountsSum packet_counts;
    for (int i = 0; i < count; ++i) {
      film.Set(x_start + i, y, colours[i], b.counts[i]);
      packet_counts.Add(b.counts[i]);
    }
    totals += packet_counts.Sum();
  }
}

TilePassTotals RenderTiles(const TileRenderer& renderer, const std::vector<Tile>& tiles, Film& film,
                           const RenderOptions& options, int threads,
                           tbb::enumerable_thread_specific<EffectTicks>& ticks,
                           const std::string& label, uint64_t pixels) {
  TilePassTotals totals;
  std::mutex totals_mutex;
  ProgressReporter progress(label, pixels, options.show_progress);
  const auto render_tile = [&](const Tile& tile) {
    size_t pixels_done = 0;
    const RenderCounts counts = renderer.Render(tile, film, pixels_done);
    progress.Add(pixels_done, counts.rays.total());
    // Integer sums: the order tiles finish in cannot change the totals.
    std::lock_guard lock(totals_mutex);
    totals.counts += counts;
    totals.pixels_done += pixels_done;
    ++totals.tiles;
    return std::pair(counts, pixels_done);
  };
  if (TileExchange* exchange = options.exchange) {
    exchange->BeginPass(tiles, &film, progress);
    ForEachTileFrom(
        tiles, [&] { return exchange->NextTile(); }, threads, ticks,
        [&](int index, const Tile& tile) {
          const auto [counts, pixels_done] = render_tile(tile);
          exchange->TileDone(index, &film, counts, pixels_done);
        });
    exchange->EndPass(totals.counts, totals.pixels_done);
  } else {
    ForEachTile(tiles, threads, ticks, render_tile);
  }
  return totals;
}

void FinishTileRender(RenderResult& result, const RenderOptions& options,
                      std::chrono::steady_clock::time_point start, const TickClock& clock,
                      tbb::enumerable_thread_specific<EffectTicks>& ticks,
                      uint64_t tiles_rendered) {
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.effect_seconds = clock.ToSeconds(
      ticks.combine([](EffectTicks sum, const EffectTicks& thread) { return sum += thread; }));
  if (options.exchange)
    options.exchange->Finish(result);
  else
    result.tiles_per_process = {tiles_rendered};
}

}  // namespace adaptrace
