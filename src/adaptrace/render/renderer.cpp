#include <adaptrace/render/auto_passes.h>
#include <adaptrace/render/nested_passes.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/render/tile_loop.h>
#include <adaptrace/render/tile_renderer.h>
#include <tbb/global_control.h>

#include <array>
#include <chrono>

namespace adaptrace {

namespace {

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
  if (UsesNestedAuto(options.settings) && options.settings.target_scope == TargetScope::kImage)
    return RenderNestedAutoPasses(scene, options);
  const int width = scene.camera().width(), height = scene.camera().height();
  RenderResult result{
      Film(width, height, TrackedEffects(options.settings)), {}, 0, 0, false, 0, {}, {}};
  const std::vector<Tile> tiles = MakeTiles(width, height, std::max(1, options.tile_size));
  const TileRenderer renderer(scene, options);
  const int threads = GrantedThreads(options.threads);
  result.threads = threads;
  tbb::enumerable_thread_specific<EffectTicks> effect_ticks;

  const TickClock tick_clock;
  const auto start = std::chrono::steady_clock::now();
  const TilePassTotals pass =
      RenderTiles(renderer, tiles, result.film, options, threads, effect_ticks, "render",
                  static_cast<uint64_t>(width) * height);
  result.counts = pass.counts;
  result.pixels_done = pass.pixels_done;
  FinishTileRender(result, options, start, tick_clock, effect_ticks, pass.tiles);
  result.cancelled = result.pixels_done < static_cast<size_t>(width) * height;
  if (UsesNestedAuto(options.settings)) result.film.EstimateFromNestedErrors();
  return result;
}

}  // namespace adaptrace
