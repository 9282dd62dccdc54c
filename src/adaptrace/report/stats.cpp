#include <adaptrace/report/stats.h>
#include <fmt/format.h>

namespace adaptrace {

namespace {
double MraysPerSecond(const RenderResult& result) {
  return result.seconds > 0 ? static_cast<double>(result.rays().total()) / result.seconds / 1e6 : 0;
}

nlohmann::json EffectJson(Effect effect, const EffectSettings& settings,
                          const BasicEffectCounts<uint64_t>& counts, const RenderResult& result) {
  nlohmann::json json;
  json["method"] = std::string(MethodName(effect, settings.method));
  json["points"] = counts.points;
  json["refined"] = counts.refined;
  json["rays"] = counts.rays;
  json["max_rays_per_point"] = counts.max_rays_per_point;
  json["mean_rays_per_point"] =
      counts.points ? static_cast<double>(counts.rays) / static_cast<double>(counts.points) : 0.0;
  json["time_s"] = result.effect_seconds.TotalPerThread(effect, result.threads);
  json["self_time_s"] = result.effect_seconds.SelfPerThread(effect, result.threads);
  // eps as the decimal the user wrote (0.05), not the float widened to double.
  json["settings"] = {{"rays", settings.rays}, {"eps", std::stod(fmt::format("{}", settings.eps))}};
  if (settings.method == Method::kSqm)
    json["settings"].update({{"sqm_depth", settings.sqm_depth}, {"sqm_reuse", settings.sqm_reuse}});
  // The auto pixel effects share one estimate: the pixel's, over position, time and lens.
  // The nested ones (shadows, glossy) estimate their own share of it.
  if (settings.method == Method::kAuto && (effect == Effect::kShadows || effect == Effect::kGlossy))
    json["estimated_relmse"] = result.film.MeanNestedErrorEstimate(effect);
  else if (settings.method == Method::kAuto && result.film.tracks_error_estimate())
    json["estimated_relmse"] = result.film.MeanErrorEstimate();
  return json;
}
}  // namespace

nlohmann::json RenderStatsJson(const SceneDescription& scene, const RenderOptions& options,
                               const RenderResult& result) {
  const RayCounts& rays = result.rays();
  nlohmann::json stats;
  stats["scene"] = scene.name;
  stats["image"] = {{"width", result.film.width()}, {"height", result.film.height()}};
  stats["seed"] = options.seed;
  stats["threads"] = result.threads;
  stats["time_s"] = result.seconds;
  stats["interrupted"] = result.cancelled;
  stats["pixels_rendered"] = result.pixels_done;
  stats["rays"] = {{"camera", rays.camera},
                   {"shadow", rays.shadow},
                   {"reflection", rays.reflection},
                   {"refraction", rays.refraction},
                   {"total", rays.total()}};
  stats["mrays_per_s"] = MraysPerSecond(result);
  stats["nonfinite_samples"] = result.counts.nonfinite;
  // The auto methods' estimate of the image's relMSE (the mean of the per-pixel estimates,
  // the "estimated_relmse" EXR layer); null when no auto method estimated it.
  stats["estimated_relmse"] = result.film.tracks_error_estimate()
                                  ? nlohmann::json(result.film.MeanErrorEstimate())
                                  : nlohmann::json(nullptr);
  stats["settings"] = {
      {"max_depth", scene.max_depth},
      {"tile_size", options.tile_size},
      {"width", scene.image.width},
      {"height", scene.image.height},
      {"seed", options.seed},
      {"sampler", SamplerName(options.settings.sampler)},
      {"light_sampling", LightSamplingName(options.settings.light_sampling)},
      {"glossy_mis", options.settings.glossy_mis},
      {"target_error", std::stod(fmt::format("{}", options.settings.target_error))},
      {"target_scope", TargetScopeName(options.settings.target_scope)},
      // --time-budget (seconds), null without one.
      {"time_budget_s", options.time_budget_s > 0 ? nlohmann::json(options.time_budget_s)
                                                  : nlohmann::json(nullptr)}};
  for (Effect e : kAllEffects)
    stats["effects"][std::string(EffectName(e))] =
        EffectJson(e, options.settings[e], result.counts.effect(e), result);
  // A glossy point's rays: along its lobe, or at the lights (MIS).
  const uint64_t glossy_rays = result.counts.effect(Effect::kGlossy).rays;
  stats["effects"]["glossy"]["light_rays"] = result.counts.glossy_light_rays;
  stats["effects"]["glossy"]["lobe_rays"] = glossy_rays - result.counts.glossy_light_rays;
  return stats;
}

std::string RenderSummary(const RenderOptions& options, const RenderResult& result) {
  const RayCounts& r = result.rays();
  std::string kinds = fmt::format("{} camera + {} shadow", r.camera, r.shadow);
  if (r.reflection) kinds += fmt::format(" + {} reflection", r.reflection);
  if (r.refraction) kinds += fmt::format(" + {} refraction", r.refraction);
  std::string summary = fmt::format("{}x{} in {:.3f} s on {} threads: {} = {} rays, {:.2f} Mrays/s",
                                    result.film.width(), result.film.height(), result.seconds,
                                    result.threads, kinds, r.total(), MraysPerSecond(result));
  if (result.film.tracks_error_estimate())
    summary += fmt::format(
        "\n  estimated relMSE {:.3g} (target {:g} {})", result.film.MeanErrorEstimate(),
        options.settings.target_error,
        options.settings.target_scope == TargetScope::kPixel ? "per pixel" : "for the image");
  for (Effect e : kAllEffects) {
    const EffectSettings& settings = options.settings[e];
    const auto& c = result.counts.effect(e);
    if (settings.method == Method::kBaseline || c.points == 0) continue;
    summary += fmt::format(
        "\n  {:<7} {:<10} {} points, {} refined, {} rays (mean {:.2f}, max {} per point), "
        "{:.3f} s ({:.3f} s self)",
        EffectName(e), MethodName(e, settings.method), c.points, c.refined, c.rays,
        static_cast<double>(c.rays) / static_cast<double>(c.points), c.max_rays_per_point,
        result.effect_seconds.TotalPerThread(e, result.threads),
        result.effect_seconds.SelfPerThread(e, result.threads));
  }
  return summary;
}

}  // namespace adaptrace
