#include <adaptrace/adaptive/neighbour_dilation.h>
#include <adaptrace/render/auto_passes.h>
#include <adaptrace/render/motion_footprint.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/tile_loop.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <atomic>
#include <chrono>

namespace adaptrace {

namespace {

// Which pixels ask for more after a pass at `count` samples (before dilation).
std::vector<uint8_t> Asks(const std::vector<AutoPixel>& pixels, const std::vector<uint8_t>& moving,
                          int width, int height, int count, const AutoSettings& settings) {
  std::vector<uint8_t> asks(pixels.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      const AutoPixel& p = pixels[i];
      if (p.point.count() != count) continue;  // stopped before this pass (or never drawn)
      const bool gated = p.gate.Differs() || moving[i] ||
                         AnyNeighbour(width, height, x, y, [&](size_t a, size_t b) {
                           return !pixels[b].gate.Empty() &&
                                  !SameSurface(pixels[a].gate.first(), pixels[b].gate.first());
                         });
      asks[i] = AutoWantsMore(count, p.point.error(), gated, settings) ? 1 : 0;
    }
  return asks;
}

}  // namespace

RenderResult RenderAutoPasses(const Scene& scene, const RenderOptions& options) {
  const int width = scene.camera().width(), height = scene.camera().height();
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : kAllEffects)
    tracked[static_cast<int>(e)] = options.settings[e].method != Method::kBaseline;
  RenderResult result{Film(width, height, tracked), {}, 0, 0, false, 0, {}, {}};
  result.film.TrackErrorEstimate();
  const std::vector<Tile> tiles = MakeTiles(width, height, std::max(1, options.tile_size));
  const PixelEstimator estimator(scene, options.settings, options.seed);
  const AutoSettings& settings = estimator.auto_settings();
  const StoppingSchedule& schedule = estimator.auto_schedule();
  const int threads = GrantedThreads(options.threads);
  result.threads = threads;
  tbb::enumerable_thread_specific<EffectTicks> effect_ticks;
  const auto cancelled = [&] {
    return options.cancel && options.cancel->load(std::memory_order_relaxed);
  };

  const TickClock tick_clock;
  const auto start = std::chrono::steady_clock::now();
  const size_t size = static_cast<size_t>(width) * height;
  std::vector<AutoPixel> pixels(size);
  const std::vector<uint8_t> moving =
      options.settings.motion.method == Method::kAuto
          ? MovingObjectFootprint(scene.description(), width, height)
          : std::vector<uint8_t>(size, 0);
  std::vector<uint8_t> active(size, 1);
  std::atomic<size_t> pixels_done{0};
  bool stopped = false;
  uint64_t tiles_rendered = 0;
  double last_pass_seconds = 0, last_pass_samples = 0;
  for (int count = schedule.first(), pass = 0;; count = schedule.Next(count), ++pass) {
    size_t work = 0;
    for (uint8_t a : active) work += a;
    // The samples this pass draws: the first count, then as many again (doubling).
    const double pass_samples = static_cast<double>(work) * (pass == 0 ? count : count / 2);
    const auto pass_start = std::chrono::steady_clock::now();
    if (pass > 0 && options.time_budget_s > 0 && !options.exchange) {
      const double elapsed = std::chrono::duration<double>(pass_start - start).count();
      const double predicted =
          last_pass_samples > 0 ? last_pass_seconds * pass_samples / last_pass_samples : 0;
      if (elapsed + predicted > options.time_budget_s) break;
    }
    ProgressReporter progress(
        pass == 0 ? std::string("render") : fmt::format("pass {} ({} samples)", pass, count), work,
        options.show_progress);
    const auto render_tile = [&](const Tile& tile) {
      size_t done = 0;
      for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
          const size_t i = static_cast<size_t>(y) * width + x;
          if (!active[i]) continue;
          if (cancelled()) {
            // The first pass leaves the film black there; later ones keep the last pass.
            if (pass == 0) result.film.Set(x, y, Rgb(0.0f), PixelCounts{});
            continue;
          }
          estimator.AutoStep(x, y, pixels[i]);
          result.film.Set(x, y, pixels[i].point.Mean(), estimator.AutoCounts(pixels[i]));
          result.film.SetErrorEstimate(x, y, pixels[i].point.error());
          ++done;
        }
      progress.Add(done, 0);
      if (pass == 0) pixels_done += done;
      return done;
    };
    bool others_cancelled = false;
    if (TileExchange* exchange = options.exchange) {
      // The pixels travel as states after the pass (ShareAutoPixels), not with the tiles.
      exchange->BeginPass(tiles, nullptr, progress);
      ForEachTileFrom(
          tiles, [&] { return exchange->NextTile(); }, threads, effect_ticks,
          [&](int index, const Tile& tile) {
            exchange->TileDone(index, nullptr, {}, render_tile(tile));
          });
      RenderCounts unused;
      size_t done_elsewhere = 0;
      exchange->EndPass(unused, done_elsewhere);
      const TileExchange::SharedPixels shared = exchange->ShareAutoPixels(pixels, active);
      for (size_t i : shared.from_others) {
        const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
        result.film.Set(x, y, pixels[i].point.Mean(), estimator.AutoCounts(pixels[i]));
        result.film.SetErrorEstimate(x, y, pixels[i].point.error());
      }
      others_cancelled = shared.cancelled;
    } else {
      ForEachTile(tiles, threads, effect_ticks, render_tile);
      tiles_rendered += tiles.size();
    }
    if (cancelled() || others_cancelled) {
      stopped = true;
      break;
    }
    last_pass_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start).count();
    last_pass_samples = pass_samples;
    if (count >= schedule.max()) break;
    const std::vector<uint8_t> dilated =
        DilateOverNeighbours(width, height, Asks(pixels, moving, width, height, count, settings));
    bool any = false;
    for (size_t i = 0; i < size; ++i) {
      active[i] = dilated[i] && pixels[i].point.count() == count;
      any |= active[i] != 0;
    }
    if (!any) break;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.effect_seconds = tick_clock.ToSeconds(effect_ticks.combine(
      [](EffectTicks sum, const EffectTicks& thread) { return sum += thread; }));
  for (const AutoPixel& p : pixels)
    if (p.point.count() > 0) result.counts += estimator.AutoCounts(p);
  result.pixels_done = pixels_done;
  if (options.exchange) {
    // Pixels that no process reached before a cancel are black, as without an exchange.
    result.pixels_done = 0;
    for (size_t i = 0; i < size; ++i) {
      if (pixels[i].point.count() > 0) {
        ++result.pixels_done;
        continue;
      }
      result.film.Set(static_cast<int>(i % width), static_cast<int>(i / width), Rgb(0.0f),
                      PixelCounts{});
    }
    options.exchange->Finish(result);
  } else {
    result.tiles_per_process = {tiles_rendered};
  }
  result.cancelled = stopped || result.pixels_done < size;
  return result;
}

}  // namespace adaptrace
