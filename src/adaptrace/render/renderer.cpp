#include <adaptrace/render/auto_passes.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/tile_loop.h>
#include <adaptrace/util/progress.h>
#include <tbb/global_control.h>

#include <array>
#include <chrono>
#include <mutex>

namespace adaptrace {

namespace {

constexpr int kPacket = Accelerator::kPacketSize;

class TileRenderer {
 public:
  TileRenderer(const Scene& scene, const RenderOptions& options)
      : scene_(scene), options_(options), estimator_(scene, options.settings, options.seed) {
    estimator_.CountPixel(one_ray_pixel_, 1, false);
    for (Effect e : kAllEffects)
      samples_randomly_ |= options.settings[e].method != Method::kBaseline;
  }

  // Renders one tile into the film; returns its counts. Stops early when cancelled,
  // leaving the rest of the tile black.
  RenderCounts Render(const Tile& tile, Film& film, size_t& pixels_done) const {
    RenderCounts totals;
    PacketBuffers buffers;
    for (int y = tile.y0; y < tile.y1; ++y) {
      if (Cancelled()) {
        FillBlack({tile.x0, y, tile.x1, tile.y1}, film);
        return totals;
      }
      if (estimator_.OneRayPerPixel()) {
        RenderRowOneRayPerPixel(tile.x0, tile.x1, y, buffers, film, totals);
        pixels_done += tile.x1 - tile.x0;
        continue;
      }
      for (int x = tile.x0; x < tile.x1; ++x) {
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

  static void FillBlack(const Tile& region, Film& film) {
    for (int y = region.y0; y < region.y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) film.Set(x, y, Rgb(0.0f), PixelCounts{});
  }

 private:
  bool Cancelled() const {
    return options_.cancel && options_.cancel->load(std::memory_order_relaxed);
  }

 private:
  // A packet's rays, hits and per-pixel state, made once per tile (not per row or pixel:
  // their initialisation showed in profiles).
  struct PacketBuffers {
    std::array<Ray, kPacket> rays;
    HitPacket hits;
    std::array<RandomStream, kPacket> paths;
    std::array<PixelCounts, kPacket> counts;
  };

  // One camera ray per pixel: packets run along the row, across pixels.
  void RenderRowOneRayPerPixel(int x0, int x1, int y, PacketBuffers& b, Film& film,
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
        scene_.camera().GenerateRay(estimator_.sampler().Sample(x_start + i, y, 0, pixel),
                                    b.rays[i]);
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

  const Scene& scene_;
  const RenderOptions& options_;
  PixelEstimator estimator_;
  PixelCounts one_ray_pixel_;      // the counts of a pixel's one camera ray, before shading
  bool samples_randomly_ = false;  // some effect's method draws random numbers
};

std::array<bool, kEffectCount> TrackedEffects(const RenderSettings& settings) {
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : kAllEffects)
    tracked[static_cast<int>(e)] = settings[e].method != Method::kBaseline;
  return tracked;
}

}  // namespace

int AvailableThreads() {
  const int allowed = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  return std::max(1, allowed);
}

int GrantedThreads(int requested) {
  const int available = AvailableThreads();
  return requested > 0 ? std::min(requested, available) : available;
}

RenderResult Render(const Scene& scene, const RenderOptions& options) {
  if (UsesPixelAuto(options.settings)) return RenderAutoPasses(scene, options);
  const int width = scene.camera().width(), height = scene.camera().height();
  RenderResult result{
      Film(width, height, TrackedEffects(options.settings)), {}, 0, 0, false, 0, {}, {}};
  const std::vector<Tile> tiles = MakeTiles(width, height, std::max(1, options.tile_size));
  const TileRenderer renderer(scene, options);
  const int threads = GrantedThreads(options.threads);
  result.threads = threads;
  std::mutex totals_mutex;
  tbb::enumerable_thread_specific<EffectTicks> effect_ticks;

  const TickClock tick_clock;
  const auto start = std::chrono::steady_clock::now();
  {
    ProgressReporter progress("render", static_cast<uint64_t>(width) * height,
                              options.show_progress);
    const auto render_tile = [&](const Tile& tile) {
      size_t pixels_done = 0;
      const RenderCounts counts = renderer.Render(tile, result.film, pixels_done);
      progress.Add(pixels_done, counts.rays.total());
      // Integer sums: the order tiles finish in cannot change the totals.
      std::lock_guard lock(totals_mutex);
      result.counts += counts;
      result.pixels_done += pixels_done;
      return std::pair(counts, pixels_done);
    };
    if (TileExchange* exchange = options.exchange) {
      exchange->BeginPass(tiles, &result.film, progress);
      ForEachTileFrom(
          tiles, [&] { return exchange->NextTile(); }, threads, effect_ticks,
          [&](int index, const Tile& tile) {
            const auto [counts, pixels_done] = render_tile(tile);
            exchange->TileDone(index, &result.film, counts, pixels_done);
          });
      exchange->EndPass(result.counts, result.pixels_done);
    } else {
      ForEachTile(tiles, threads, effect_ticks, render_tile);
      result.tiles_per_process = {tiles.size()};
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.effect_seconds = tick_clock.ToSeconds(effect_ticks.combine(
      [](EffectTicks sum, const EffectTicks& thread) { return sum += thread; }));
  if (options.exchange) options.exchange->Finish(result);
  result.cancelled = result.pixels_done < static_cast<size_t>(width) * height;
  if (UsesNestedAuto(options.settings)) result.film.EstimateFromNestedErrors();
  return result;
}

}  // namespace adaptrace
