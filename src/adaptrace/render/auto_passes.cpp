#include <adaptrace/adaptive/error_budget.h>
#include <adaptrace/adaptive/neighbour_dilation.h>
#include <adaptrace/render/auto_passes.h>
#include <adaptrace/render/motion_footprint.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/tile_loop.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>

namespace adaptrace {

namespace {

// Which pixels ask for more after a pass (before dilation): `candidate(i)` says whether
// pixel i may sample on, `above(i)` whether its estimate asks for it.
template <class Candidate, class Above>
std::vector<uint8_t> Asks(const std::vector<AutoPixel>& pixels, const std::vector<uint8_t>& moving,
                          int width, int height, const AutoSettings& settings,
                          Candidate&& candidate, Above&& above) {
  std::vector<uint8_t> asks(pixels.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      const AutoPixel& p = pixels[i];
      const int count = p.point.count();
      if (!candidate(i) || count >= settings.max_samples) continue;
      const bool gated = p.gate.Differs() || moving[i] ||
                         AnyNeighbour(width, height, x, y, [&](size_t a, size_t b) {
                           return !pixels[b].gate.Empty() &&
                                  !SameSurface(pixels[a].gate.first(), pixels[b].gate.first());
                         });
      asks[i] = (gated && count < settings.gated_samples) || above(i) ? 1 : 0;
    }
  return asks;
}

// --target-scope image: every pixel below its maximum is a candidate, ranked by what a
// doubling gains per sample, its estimate over its count (error_budget.h): a pixel that
// stopped in an earlier pass samples on again when it becomes the best buy.
std::vector<float> GainPerSample(const std::vector<AutoPixel>& pixels) {
  std::vector<float> gain(pixels.size(), 0.0f);
  for (size_t i = 0; i < pixels.size(); ++i)
    if (pixels[i].point.count() > 0)
      gain[i] = pixels[i].point.error() / static_cast<float>(pixels[i].point.count());
  return gain;
}

// How fast the image's pixels converge, measured over all of them (ConvergenceRatio); the
// assumed exponent for independent samples, which converge as 1/n by construction.
ConvergenceRatio MeasuredConvergence(const std::vector<AutoPixel>& pixels,
                                     const AutoSettings& settings) {
  ConvergenceRatio ratio;
  if (settings.variance_exponent == 1) return ratio;
  for (const AutoPixel& p : pixels) ratio.Add(p.point.mean(), RelativeSquaredError);
  return ratio;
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
  const bool image_scope = options.settings.target_scope == TargetScope::kImage;
  for (int pass = 0;; ++pass) {
    // The pixels this pass steps, the samples they draw (the first count, or doubling their
    // own), and the largest count they reach.
    size_t work = 0;
    double pass_samples = 0;
    int count = 0;
    for (size_t i = 0; i < size; ++i) {
      if (!active[i]) continue;
      const int had = pixels[i].point.count();
      const int next = had == 0 ? schedule.first() : schedule.Next(had);
      ++work;
      pass_samples += next - had;
      count = std::max(count, next);
    }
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
    // Every pixel's estimate at the convergence the image shows (the same on every process:
    // they hold the same states).
    const ConvergenceRatio convergence = MeasuredConvergence(pixels, settings);
    const float prior =
        std::pow(static_cast<float>(BlockedMean::kBlocks), 1 - settings.variance_exponent);
    const float faster = convergence.Faster(prior);
    for (size_t i = 0; i < size; ++i) {
      if (pixels[i].point.count() == 0) continue;
      pixels[i].point.Rescore(faster);
      result.film.SetErrorEstimate(static_cast<int>(i % width), static_cast<int>(i / width),
                                   pixels[i].point.error());
    }
    // Who samples on: any pixel below its maximum (one that stopped in an earlier pass too,
    // when the image's measured convergence raised its estimate) whose estimate is above the
    // target (pixel scope), or whose gain per sample is above the threshold that brings the
    // image's estimate to the target (image scope).
    std::vector<uint8_t> asks;
    if (image_scope) {
      std::vector<float> errors(size);
      std::vector<int> counts(size);
      std::vector<uint8_t> candidates(size);
      for (size_t i = 0; i < size; ++i) {
        errors[i] = pixels[i].point.error();
        counts[i] = pixels[i].point.count();
        candidates[i] = counts[i] > 0 && counts[i] < schedule.max();
      }
      const std::vector<float> gain = GainPerSample(pixels);
      const float threshold =
          DoublingThreshold(errors, counts, candidates, settings.target_error,
                            convergence.Exponent(settings.variance_exponent), schedule.max());
      asks = Asks(
          pixels, moving, width, height, settings, [&](size_t i) { return candidates[i] != 0; },
          [&](size_t i) { return gain[i] > threshold; });
    } else {
      asks = Asks(
          pixels, moving, width, height, settings,
          [&](size_t i) { return pixels[i].point.count() > 0; },
          [&](size_t i) { return pixels[i].point.error() > settings.target_error; });
    }
    const std::vector<uint8_t> dilated = DilateOverNeighbours(width, height, asks);
    bool any = false;
    for (size_t i = 0; i < size; ++i) {
      const int had = pixels[i].point.count();
      active[i] = dilated[i] && had < schedule.max();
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
