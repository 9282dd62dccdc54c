// The uniform curve of a comparison (uniform_curve.h) as compare_report.h runs and reads it.

#include <adaptrace/report/compare_report.h>
#include <fmt/format.h>

#include <algorithm>

namespace adaptrace {

namespace {

int CurveTop(const CompareJob& job) {
  if (job.curve_max > 0) return job.curve_max;
  int top = 1;
  for (const PlannedRun& run : job.plan.runs) top = std::max(top, run.max_rays);
  return top;
}

// The planned run with exactly the settings of `settings`, or -1.
int SameRun(const ComparePlan& plan, const RenderSettings& settings) {
  for (size_t i = 0; i < plan.runs.size(); ++i)
    if (plan.runs[i].run.settings == settings) return static_cast<int>(i);
  return -1;
}

std::vector<RenderSettings> CurveLadderSettings(const CompareJob& job) {
  std::vector<RenderSettings> ladder;
  if (job.plan.layout != CompareLayout::kMethods || !job.uniform_curve) return ladder;
  const Effect e = job.plan.effects[0];
  for (int n : CurveLadder(CurveTop(job)))
    ladder.push_back(CurveSettings(job.plan.reference_base, e, n));
  return ladder;
}

std::string CurveLabel(Effect e, int rays) {
  return fmt::format("curve {} {}", MethodName(e, CurveMethod(e)), rays);
}

}  // namespace

std::vector<MethodRun> CurveRuns(const CompareJob& job) {
  std::vector<MethodRun> runs;
  if (job.plan.effects.empty()) return runs;
  const Effect e = job.plan.effects[0];
  for (const RenderSettings& settings : CurveLadderSettings(job))
    if (SameRun(job.plan, settings) < 0)
      runs.push_back({CurveLabel(e, settings[e].rays), settings});
  return runs;
}

UniformCurve MeasureUniformCurve(const CompareJob& job, const Scene& scene, const Image& reference,
                                 const std::vector<MethodResult>& results,
                                 const FeatureReference& feature, const RenderOptions& options,
                                 const std::function<void(const std::string&)>& begin,
                                 ComparisonPeers* peers) {
  UniformCurve curve;
  const std::vector<RenderSettings> ladder = CurveLadderSettings(job);
  if (ladder.empty()) return curve;
  const Effect e = job.plan.effects[0];
  curve.effect = e;
  curve.method = CurveMethod(e);
  curve.base = ladder.front();
  const bool measure = IsRootOf(peers);
  const auto point = [&](const RenderSettings& settings, const MethodResult& r) {
    return CurvePoint{
        settings[e].rays, static_cast<double>(r.counts.rays.total()), r.seconds, r.errors.rel_mse,
        feature.present() && measure ? MeasureFeature(r.image, reference, feature).rel_mse : -1.0};
  };
  for (const RenderSettings& settings : ladder) {
    const int same = SameRun(job.plan, settings);
    if (same >= 0 && static_cast<size_t>(same) < results.size()) {
      curve.points.push_back(point(settings, results[same]));
      continue;
    }
    const MethodRun run{CurveLabel(e, settings[e].rays), settings};
    // One at a time: only the numbers are kept, not the images.
    const std::vector<MethodResult> measured = CompareMethods(
        scene, {run}, reference, options,
        [&](int, int, const std::string& label) {
          if (begin) begin(label);
        },
        peers);
    curve.points.push_back(point(settings, measured.front()));
  }
  return curve;
}

EqualError RunEqualError(const CompareReport& report, size_t run) {
  if (report.curve.points.empty() || run >= report.results.size()) return {};
  return EqualErrorCost(report.curve.points, report.results[run].errors.rel_mse);
}

std::optional<double> EqualErrorSpeedup(const CompareReport& report, size_t run) {
  const EqualError eq = RunEqualError(report, run);
  if (eq.kind != EqualErrorKind::kInterpolated && eq.kind != EqualErrorKind::kExtrapolated)
    return std::nullopt;
  const double seconds = report.results[run].seconds;
  if (!(seconds > 0)) return std::nullopt;
  return eq.seconds / seconds;
}

std::optional<double> EqualErrorRayRatio(const CompareReport& report, size_t run) {
  const EqualError eq = RunEqualError(report, run);
  if (eq.kind != EqualErrorKind::kInterpolated && eq.kind != EqualErrorKind::kExtrapolated)
    return std::nullopt;
  const double rays = static_cast<double>(report.results[run].counts.rays.total());
  if (!(rays > 0)) return std::nullopt;
  return eq.rays / rays;
}

std::string EqualErrorText(const CompareReport& report, size_t run, bool rays) {
  const EqualError eq = RunEqualError(report, run);
  if (eq.kind == EqualErrorKind::kNone) return "";
  if (eq.kind == EqualErrorKind::kBeyond) return "beyond the curve";
  const auto value = rays ? EqualErrorRayRatio(report, run) : EqualErrorSpeedup(report, run);
  if (!value) return "";
  return fmt::format("{}{:.2f}x", eq.kind == EqualErrorKind::kExtrapolated ? "~" : "", *value);
}

}  // namespace adaptrace
