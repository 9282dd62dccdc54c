#include <adaptrace/adaptive/error_budget.h>
#include <adaptrace/render/nested_passes.h>
#include <adaptrace/render/tile_renderer.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace adaptrace {

namespace {

// A target no point reaches: the pilot's points stop at the forced minimum (or a gate's floor).
constexpr float kNoTarget = 1e30f;
// Where a point's doubling stops, as a share of its target: between 2^-1.5 and 1 of it,
// about 0.6 on average for a log-uniform landing.
constexpr float kLanding = 0.6f;
constexpr int kMaxPasses = 4;  // pilot, image, two corrections (or image, three)

// The next pass, as the processes share it: the threshold (a float, 0 = none), then one
// byte per pixel (1: render again).
struct NextPass {
  float threshold = 0;
  std::vector<uint8_t> again;
  size_t count = 0;
};

std::vector<uint8_t> Encode(const NextPass& next) {
  const size_t pixels = next.threshold > 0 ? next.again.size() : 0;
  std::vector<uint8_t> bytes(sizeof(float) + pixels);
  std::memcpy(bytes.data(), &next.threshold, sizeof(float));
  if (pixels) std::memcpy(bytes.data() + sizeof(float), next.again.data(), pixels);
  return bytes;
}

NextPass Decode(const std::vector<uint8_t>& bytes) {
  NextPass next;
  std::memcpy(&next.threshold, bytes.data(), sizeof(float));
  if (next.threshold > 0) next.again.assign(bytes.begin() + sizeof(float), bytes.end());
  for (uint8_t a : next.again) next.count += a;
  return next;
}

// Which pixels of `film` to render again so that the image's estimate meets `target`.
NextPass Plan(const Film& film, float target) {
  const size_t size = static_cast<size_t>(film.width()) * film.height();
  std::vector<float> errors(size);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      errors[static_cast<size_t>(y) * film.width() + x] = film.error_estimate(x, y);
  const std::vector<uint8_t> everyone(size, 1);
  NextPass next;
  const float threshold = RerenderThreshold(errors, everyone, target, kLanding);
  if (!std::isfinite(threshold)) return next;
  next.threshold = threshold;
  next.again.assign(size, 0);
  for (size_t i = 0; i < size; ++i)
    if (errors[i] > threshold) next.again[i] = 1, ++next.count;
  if (next.count == 0) next.threshold = 0;
  return next;
}

// The pilot's pixels: one in each s x s block (its centre), s chosen so that the pilot has
// about 1024 pixels or more, at most one in 16 of the image.
std::vector<uint8_t> PilotPixels(int width, int height) {
  const double pixels = static_cast<double>(width) * height;
  const int stride = std::clamp(static_cast<int>(std::sqrt(pixels / 1024)), 1, 4);
  std::vector<uint8_t> pilot(static_cast<size_t>(width) * height, 0);
  for (int y = stride / 2; y < height; y += stride)
    for (int x = stride / 2; x < width; x += stride) pilot[static_cast<size_t>(y) * width + x] = 1;
  return pilot;
}

// The threshold at which the image, as its pilot pixels predict it, meets `target`: the
// forced minimum itself (kNoTarget) when the pilot meets it already.
float PilotThreshold(const Film& scratch, const std::vector<uint8_t>& pilot, float target) {
  // Only the pilot's pixels: the rest of the film was never written.
  std::vector<float> errors;
  for (int y = 0; y < scratch.height(); ++y)
    for (int x = 0; x < scratch.width(); ++x)
      if (pilot[static_cast<size_t>(y) * scratch.width() + x])
        errors.push_back(scratch.NestedErrorEstimate(Effect::kShadows, x, y) +
                         scratch.NestedErrorEstimate(Effect::kGlossy, x, y));
  const float threshold =
      RerenderThreshold(errors, std::vector<uint8_t>(errors.size(), 1), target, kLanding);
  return std::isfinite(threshold) ? threshold : kNoTarget;
}

// The tiles that hold a pixel to render again.
std::vector<Tile> TilesWith(const std::vector<Tile>& tiles, const std::vector<uint8_t>& again,
                            int width) {
  std::vector<Tile> with;
  for (const Tile& t : tiles) {
    bool any = false;
    for (int y = t.y0; y < t.y1 && !any; ++y)
      for (int x = t.x0; x < t.x1 && !any; ++x)
        any = again[static_cast<size_t>(y) * width + x] != 0;
    if (any) with.push_back(t);
  }
  return with;
}

}  // namespace

RenderResult RenderNestedAutoPasses(const Scene& scene, const RenderOptions& options) {
  const int width = scene.camera().width(), height = scene.camera().height();
  const size_t size = static_cast<size_t>(width) * height;
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : kAllEffects)
    tracked[static_cast<int>(e)] = options.settings[e].method != Method::kBaseline;
  RenderResult result{Film(width, height, tracked), {}, 0, 0, false, 0, {}, {}};
  const std::vector<Tile> tiles = MakeTiles(width, height, std::max(1, options.tile_size));
  const int threads = GrantedThreads(options.threads);
  result.threads = threads;
  tbb::enumerable_thread_specific<EffectTicks> effect_ticks;
  const TickClock tick_clock;
  const auto start = std::chrono::steady_clock::now();
  const float target = options.settings.target_error;
  const auto cancelled = [&] {
    return options.cancel && options.cancel->load(std::memory_order_relaxed);
  };

  uint64_t tiles_rendered = 0;
  bool stopped = false;
  // Counts of pixels that a later pass rendered again (the pilot's, replaced ones): they
  // go back into the film at the end, so that its counts show every ray spent.
  std::vector<std::pair<size_t, PixelCounts>> spent_before;
  // Pass 1, the pilot: a grid of pixels at the forced minimum (and the gates' floors), whose
  // estimates give the threshold at which the whole image, rendered once, meets the target.
  // On a small image the pilot is every pixel: it is then the image, and the corrections
  // below render again only what misses the target.
  const std::vector<uint8_t> pilot = PilotPixels(width, height);
  const size_t pilot_pixels = static_cast<size_t>(std::count(pilot.begin(), pilot.end(), 1));
  const bool pilot_is_image = pilot_pixels == size;
  RenderOptions loose = options;
  loose.settings.target_error = kNoTarget;
  // Every pixel into the film at the settings `at`.
  const auto render_image = [&](const RenderOptions& at) {
    const TileRenderer renderer(scene, at);
    const TilePassTotals pass =
        RenderTiles(renderer, tiles, result.film, at, threads, effect_ticks, "render", size);
    result.counts += pass.counts;
    result.pixels_done = pass.pixels_done;
    tiles_rendered += pass.tiles;
  };
  if (pilot_is_image) {
    render_image(loose);
  } else {
    float threshold = 0;
    Film scratch(width, height, tracked);
    const TileRenderer pilot_renderer(scene, loose, &pilot);
    const TilePassTotals pilot_pass =
        RenderTiles(pilot_renderer, TilesWith(tiles, pilot, width), scratch, loose, threads,
                    effect_ticks, "pilot", pilot_pixels);
    result.counts += pilot_pass.counts;
    tiles_rendered += pilot_pass.tiles;
    stopped = cancelled() || pilot_pass.pixels_done < pilot_pixels;  // (on the root)
    if (!stopped) threshold = PilotThreshold(scratch, pilot, target);
    for (size_t i = 0; i < size; ++i)
      if (pilot[i])
        spent_before.emplace_back(
            i, scratch.Counts(static_cast<int>(i % width), static_cast<int>(i / width)));
    if (options.exchange) {
      std::vector<uint8_t> bytes(sizeof(float));
      std::memcpy(bytes.data(), &threshold, sizeof(float));
      stopped = options.exchange->ShareFromRoot(bytes);
      std::memcpy(&threshold, bytes.data(), sizeof(float));
    }
    stopped = stopped || threshold == 0;
    // Pass 2: every pixel at that threshold.
    if (!stopped) {
      RenderOptions full = options;
      full.settings.target_error = threshold;
      render_image(full);
    }
  }
  // Then corrections, where the estimates of the whole image still miss the target. Every
  // process takes part in every decision, the root's, whatever it rendered itself: only the
  // root (or a single process) sees the whole film and whether a pass finished.
  for (int pass_number = pilot_is_image ? 2 : 3; !stopped && pass_number <= kMaxPasses;
       ++pass_number) {
    result.film.EstimateFromNestedErrors();
    NextPass next = !stopped && result.pixels_done == size && !cancelled()
                        ? Plan(result.film, target)
                        : NextPass{};
    if (options.exchange) {
      std::vector<uint8_t> bytes = Encode(next);
      // An interrupt anywhere: every process learns it here, and all stop together.
      if (options.exchange->ShareFromRoot(bytes)) {
        stopped = true;
        break;
      }
      next = Decode(bytes);
    }
    if (next.count == 0) break;
    RenderOptions again = options;
    again.settings.target_error = next.threshold;
    Film scratch(width, height, tracked);
    const TileRenderer renderer(scene, again, &next.again);
    const TilePassTotals pass = RenderTiles(
        renderer, TilesWith(tiles, next.again, width), scratch, again, threads, effect_ticks,
        fmt::format("pass {} ({} pixels)", pass_number, next.count), next.count);
    result.counts += pass.counts;
    tiles_rendered += pass.tiles;
    // An interrupted pass is dropped: the film keeps the last finished one. Under an
    // exchange only the root counts every process's pixels: its verdict is everyone's.
    bool complete = !cancelled() && pass.pixels_done >= next.count;
    if (options.exchange) {
      std::vector<uint8_t> verdict{static_cast<uint8_t>(complete ? 1 : 0)};
      complete = !options.exchange->ShareFromRoot(verdict) && verdict[0] != 0;
    }
    if (!complete) {
      stopped = true;
      break;
    }
    for (size_t i = 0; i < size; ++i) {
      if (!next.again[i]) continue;
      const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
      spent_before.emplace_back(i, result.film.Counts(x, y));
      result.film.CopyPixel(scratch, x, y);
    }
  }
  result.film.EstimateFromNestedErrors();
  for (const auto& [i, counts] : spent_before)
    result.film.AddCounts(static_cast<int>(i % width), static_cast<int>(i / width), counts);
  FinishTileRender(result, options, start, tick_clock, effect_ticks, tiles_rendered);
  result.cancelled = stopped || result.pixels_done < size;
  return result;
}

}  // namespace adaptrace
