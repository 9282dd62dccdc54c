#include <adaptrace/report/captions.h>
#include <adaptrace/report/compare_results.h>
#include <adaptrace/report/report_format.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

namespace adaptrace {

namespace {
using Json = nlohmann::ordered_json;
}  // namespace

nlohmann::ordered_json CompareRunJson(const CompareReport& report, size_t i) {
  const PlannedRun& run = report.plan.runs[i];
  const MethodResult& r = report.results[i];
  const auto& effect = r.counts.effect(report.plan.effects[0]);
  const auto speedup = Speedup(report, i);
  Json row;
  row["letter"] = run.letter;
  row["label"] = run.run.label;
  row["caption"] = run.caption;
  row["method"] = run.method;
  // eps as written (0.05, not the float's 0.05000000074505806).
  row["eps"] = run.eps ? Json(std::stod(fmt::format("{}", *run.eps))) : Json(nullptr);
  row["max_rays"] = run.max_rays > 0 ? Json(run.max_rays) : Json(nullptr);
  row["settings"] = SettingsSummary(run.run.settings);
  row["time_s"] = r.seconds;
  // Time inside the compared effect's estimator, per thread (as the stats' effects.<e>.time_s).
  row["effect_time_s"] = r.effect_seconds.TotalPerThread(report.plan.effects[0], r.threads);
  row["rays"] = r.counts.rays.total();
  row["camera_rays"] = r.counts.rays.camera;
  row["shadow_rays"] = r.counts.rays.shadow;
  row["reflection_rays"] = r.counts.rays.reflection;
  row["refraction_rays"] = r.counts.rays.refraction;
  row["rays_per_pixel"] = r.rays_per_pixel;
  row["mrays_per_s"] = JsonNumber(r.seconds > 0 ? r.counts.rays.total() / r.seconds / 1e6 : NAN);
  row["points"] = effect.points;
  row["refined"] = effect.refined;
  row["refined_fraction"] =
      effect.points ? static_cast<double>(effect.refined) / effect.points : 0.0;
  row["relmse"] = JsonNumber(r.errors.rel_mse);
  row["rmse"] = JsonNumber(r.errors.rmse);
  row["psnr"] = JsonNumber(r.errors.psnr);
  row["ssim"] = JsonNumber(r.errors.ssim);
  row["speedup"] = speedup ? JsonNumber(*speedup) : Json(nullptr);
  row["image"] = RunImageFile(run);
  row["heatmap"] = RunHeatmapFile(run);
  // After the keys that were there before the curve, so CSV columns keep their places.
  row["target_error"] =
      run.target_error ? Json(std::stod(fmt::format("{}", *run.target_error))) : Json(nullptr);
  // The auto methods' own estimate of the image's relMSE (the stats' estimated_relmse).
  row["estimated_relmse"] =
      r.film.tracks_error_estimate() ? JsonNumber(r.film.MeanErrorEstimate()) : Json(nullptr);
  const EqualError eq = RunEqualError(report, i);
  const bool has_cost =
      eq.kind == EqualErrorKind::kInterpolated || eq.kind == EqualErrorKind::kExtrapolated;
  const auto eq_speedup = EqualErrorSpeedup(report, i);
  const auto eq_rays = EqualErrorRayRatio(report, i);
  row["equal_error"] =
      eq.kind == EqualErrorKind::kNone ? Json(nullptr) : Json(EqualErrorKindName(eq.kind));
  row["equal_error_time_s"] = has_cost ? JsonNumber(eq.seconds) : Json(nullptr);
  row["equal_error_rays"] = has_cost ? JsonNumber(eq.rays) : Json(nullptr);
  row["equal_error_speedup"] = eq_speedup ? JsonNumber(*eq_speedup) : Json(nullptr);
  row["equal_error_ray_ratio"] = eq_rays ? JsonNumber(*eq_rays) : Json(nullptr);
  // Hard-case scenes: the error inside the feature and how much of it the run kept.
  const bool feature = report.feature.present() && report.feature.pixels > 0;
  const FeatureErrors f =
      feature ? MeasureFeature(r.image, report.reference.image, report.feature) : FeatureErrors{};
  row["feature_relmse"] = feature ? JsonNumber(f.rel_mse) : Json(nullptr);
  row["feature_amplitude"] = feature ? JsonNumber(f.amplitude) : Json(nullptr);
  row["feature_bias"] = feature ? JsonNumber(f.bias) : Json(nullptr);
  return row;
}

nlohmann::ordered_json CompareResultsJson(const CompareReport& report) {
  Json json;
  json["scene"] = report.scene;
  if (!report.name.empty()) json["name"] = report.name;
  json["title"] = ReportTitle(report);
  json["layout"] = report.plan.layout == CompareLayout::kMethods ? "methods" : "combination";
  json["effect"] = EffectsName(report.plan);
  Json effects = Json::array();
  for (Effect e : report.plan.effects) effects.push_back(std::string(EffectName(e)));
  json["effects"] = effects;
  const Image& image = report.reference.image;
  json["width"] = image.width;
  json["height"] = image.height;
  json["threads"] = report.threads;
  json["processes"] = report.processes;
  json["seed"] = report.seed;
  const CompareReference& ref = report.reference;
  Json reference;
  reference["description"] = ref.description;
  reference["effect"] = std::string(EffectName(report.plan.reference_effect));
  reference["method"] = std::string(
      MethodName(report.plan.reference_effect, ref.settings[report.plan.reference_effect].method));
  reference["rays"] = ref.rays;
  reference["settings"] = SettingsSummary(ref.settings);
  reference["seed"] = ref.seed;
  reference["time_s"] = ref.seconds;
  reference["cached"] = ref.cached;
  reference["cache_file"] = ref.cache_file.string();
  reference["image"] = "reference.png";
  reference["exr"] = "reference.exr";
  json["reference"] = reference;
  std::optional<std::string> uniform;
  for (size_t i = 0; i < report.results.size() && !uniform; ++i)
    if (report.plan.layout == CompareLayout::kMethods &&
        report.plan.runs[i].run.settings[report.plan.effects[0]].method == Method::kUniform)
      uniform = report.plan.runs[i].run.label;
  json["speedup_baseline"] = uniform ? Json(*uniform) : Json(nullptr);
  Json runs = Json::array();
  for (size_t i = 0; i < report.results.size(); ++i) runs.push_back(CompareRunJson(report, i));
  json["runs"] = runs;
  if (report.feature.present())
    json["feature"] = {{"featureless", report.feature.twin},
                       {"pixels", report.feature.pixels},
                       {"threshold", kFeatureThreshold},
                       {"time_s", report.feature.seconds},
                       {"cached", report.feature.cached}};
  else
    json["feature"] = nullptr;
  if (report.curve.points.empty()) {
    json["uniform_curve"] = nullptr;
  } else {
    const UniformCurve& curve = report.curve;
    Json points = Json::array();
    for (const CurvePoint& p : curve.points)
      points.push_back({{"rays_per_point", p.rays_per_point},
                        {"rays", p.rays},
                        {"time_s", p.seconds},
                        {"relmse", JsonNumber(p.rel_mse)},
                        {"feature_relmse",
                         p.feature_rel_mse >= 0 ? JsonNumber(p.feature_rel_mse) : Json(nullptr)}});
    json["uniform_curve"] = {{"effect", std::string(EffectName(curve.effect))},
                             {"method", std::string(MethodName(curve.effect, curve.method))},
                             {"settings", SettingsSummary(curve.base)},
                             {"points", points}};
  }
  if (report.plan.layout == CompareLayout::kCombination) {
    json["combined_heatmap"] = kCombinedHeatmapFile;
    json["combined_heatmap_caption"] =
        CombinedMapCaption(report.plan.effects[0], report.plan.effects[1]);
  }
  return json;
}

std::string CompareResultsCsv(const CompareReport& report) {
  const auto field = [](const Json& value) -> std::string {
    if (value.is_null()) return "";
    if (value.is_string()) {
      const std::string text = value.get<std::string>();
      if (text.find_first_of(",\"\n") == std::string::npos) return text;
      std::string quoted = "\"";
      for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      return quoted + "\"";
    }
    if (value.is_number_float()) return ExactNumber(value.get<double>());
    return value.dump();
  };
  std::string csv;
  for (size_t i = 0; i < report.results.size(); ++i) {
    Json row = CompareRunJson(report, i);
    // PSNR is infinite (JSON null) when a run equals the reference: "inf" in the CSV.
    if (!std::isfinite(report.results[i].errors.psnr))
      row["psnr"] = ExactNumber(report.results[i].errors.psnr);
    if (i == 0) {
      std::vector<std::string> keys;
      for (const auto& item : row.items()) keys.push_back(item.key());
      csv += fmt::format("{}\n", fmt::join(keys, ","));
    }
    std::vector<std::string> values;
    for (const auto& item : row.items()) values.push_back(field(item.value()));
    csv += fmt::format("{}\n", fmt::join(values, ","));
  }
  if (report.results.empty()) csv = "letter,label\n";
  return csv;
}

}  // namespace adaptrace
