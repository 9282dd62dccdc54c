#include <adaptrace/render/scene.h>
#include <adaptrace/report/compare_page.h>
#include <adaptrace/report/compare_report.h>
#include <adaptrace/report/compare_results.h>
#include <adaptrace/report/heatmaps.h>
#include <adaptrace/report/report_format.h>
#include <adaptrace/report/staged_folder.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace adaptrace {

std::filesystem::path DefaultReferenceCache(const std::filesystem::path& out) {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && *xdg) return std::filesystem::path(xdg) / "adaptrace";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::filesystem::path(home) / ".cache" / "adaptrace";
  std::filesystem::path folder = std::filesystem::absolute(out).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();
  return folder.parent_path() / ".adaptrace-cache";
}

void PrepareReportFolder(const std::filesystem::path& dir) {
  // A staging folder made and removed again: the parent folders exist, the report can be
  // written beside its place and moved there.
  try {
    const StagedFolder probe(dir);
    CheckWritable(probe.path() / "index.html");
    std::error_code error;
    if (std::filesystem::is_directory(dir, error)) CheckWritable(dir / "index.html");
  } catch (const InputError& e) {
    throw InputError(fmt::format("adaptrace: error: --out: {}", e.what()));
  }
}

std::string CompareSummaryText(const CompareReport& report, const std::filesystem::path& dir) {
  const CompareReference& ref = report.reference;
  std::string text;
  if (ref.cached)
    text += fmt::format("adaptrace: reference: cached, loaded from {} ({})\n",
                        ref.cache_file.string(), ref.description);
  else
    text += fmt::format(
        "adaptrace: reference: rendered in {} ({}){}\n", FormatSeconds(ref.seconds),
        ref.description,
        ref.cache_file.empty() ? ", no cache" : ", saved to " + ref.cache_file.string());
  size_t label_width = 0;
  for (const PlannedRun& run : report.plan.runs)
    label_width = std::max(label_width, run.run.label.size());
  for (size_t i = 0; i < report.results.size(); ++i) {
    const MethodResult& r = report.results[i];
    const auto speedup = Speedup(report, i);
    text += fmt::format(
        "  ({}) {:<{}} {:>10} {:>9} {:>16} {:>12} rays {:>8.1f}/px  relMSE {:<10} PSNR {:<6} "
        "SSIM {:.4f}\n",
        report.plan.runs[i].letter, report.plan.runs[i].run.label, label_width,
        FormatSeconds(r.seconds), speedup ? fmt::format("{:.2f}x", *speedup) : std::string(),
        report.curve.points.empty() ? std::string() : "eq " + EqualErrorText(report, i, false),
        r.counts.rays.total(), r.rays_per_pixel, SciNumber(r.errors.rel_mse),
        std::isfinite(r.errors.psnr) ? fmt::format("{:.2f}", r.errors.psnr) : std::string("inf"),
        r.errors.ssim);
  }
  if (report.feature.present())
    text += fmt::format("  in-feature (against {}, {} pixels):{}\n", report.feature.twin,
                        report.feature.pixels, [&] {
                          std::string runs;
                          for (size_t i = 0; i < report.results.size(); ++i) {
                            const FeatureErrors f =
                                MeasureFeature(report.results[i].image, ref.image, report.feature);
                            runs += fmt::format(" ({}) relMSE {} kept {:.1f}%",
                                                report.plan.runs[i].letter, SciNumber(f.rel_mse),
                                                100 * f.amplitude);
                          }
                          return runs;
                        }());
  if (!report.curve.points.empty()) {
    const CurvePoint& best = report.curve.points.back();
    text += fmt::format(
        "  equal-error speedup (eq): against {} {} at {} points, 1 to {} rays per point (best "
        "relMSE {}); ~ = extrapolated\n",
        EffectName(report.curve.effect), MethodName(report.curve.effect, report.curve.method),
        report.curve.points.size(), best.rays_per_point, SciNumber(best.rel_mse));
  }
  const size_t images =
      2 * report.results.size() + 1 + (report.plan.layout == CompareLayout::kCombination ? 1 : 0);
  text += fmt::format(
      "adaptrace: wrote {} (and results.json, results.csv, reference.exr, {} PNG images)\n",
      (dir / "index.html").string(), images);
  return text;
}

void PlanProgress(const CompareJob& job, const RenderOptions& options, CompareProgress& progress) {
  const Scene scene(job.description);
  RenderOptions reference_options = options;
  reference_options.settings = job.plan.reference_base;
  const auto cached =
      ReferenceCachePath(scene, job.plan.reference_effect, job.reference, reference_options);
  progress.Plan(!cached.empty() && std::filesystem::exists(cached)
                    ? 0
                    : EstimatedCost(ReferenceSettings(
                          job.plan.reference_base, job.plan.reference_effect, job.reference.rays)));
  if (FeaturelessTwin(job.scene, job.description)) {
    const Scene twin(*FeaturelessTwin(job.scene, job.description));
    const auto twin_cached =
        ReferenceCachePath(twin, job.plan.reference_effect, job.reference, reference_options);
    progress.Plan(
        !twin_cached.empty() && std::filesystem::exists(twin_cached)
            ? 0
            : EstimatedCost(ReferenceSettings(job.plan.reference_base, job.plan.reference_effect,
                                              job.reference.rays)));
  }
  for (const PlannedRun& run : job.plan.runs) progress.Plan(EstimatedCost(run.run.settings));
  for (const MethodRun& run : CurveRuns(job)) progress.Plan(EstimatedCost(run.settings));
}

namespace {

// A hard-case scene's feature: its twin's reference (cached like the scene's) and the mask.
FeatureReference FeatureOf(const CompareJob& job, const RenderOptions& reference_options,
                           const Image& reference, CompareProgress* progress,
                           const std::string& prefix, ComparisonPeers* peers) {
  FeatureReference feature;
  const auto twin = FeaturelessTwin(job.scene, job.description);
  if (!twin) return feature;
  const Scene twin_scene(*twin);
  const auto cached =
      ReferenceCachePath(twin_scene, job.plan.reference_effect, job.reference, reference_options);
  if (progress)
    progress->Begin(
        fmt::format("{}featureless reference, {}{}", prefix, twin->name,
                    !cached.empty() && std::filesystem::exists(cached) ? " (cached)" : ""));
  const auto start = std::chrono::steady_clock::now();
  bool rendered = false;
  feature.featureless = ReferenceImage(twin_scene, job.plan.reference_effect, job.reference,
                                       reference_options, &rendered, peers);
  feature.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  feature.cached = !rendered;
  feature.twin = twin->name;
  if (!IsRootOf(peers)) return feature;  // the root measures
  feature.mask = FeatureMask(reference, feature.featureless);
  for (uint8_t m : feature.mask) feature.pixels += m;
  if (progress) progress->End();
  return feature;
}

}  // namespace

CompareReport RunComparison(const CompareJob& job, const RenderOptions& options,
                            CompareProgress* progress, ComparisonPeers* peers) {
  const Scene scene(job.description);
  CompareReport report;
  report.scene = job.scene;
  report.name = job.name;
  report.title = job.title;
  report.caption = job.caption;
  report.heatmap_caption = job.heatmap_caption;
  report.plan = job.plan;
  report.threads = options.threads;
  if (peers) report.processes = peers->processes();
  report.seed = options.seed;

  RenderOptions reference_options = options;
  reference_options.settings = job.plan.reference_base;
  CompareReference& reference = report.reference;
  reference.rays = job.reference.rays;
  reference.description = ReferenceDescription(job.plan, job.reference.rays);
  reference.settings =
      ReferenceSettings(job.plan.reference_base, job.plan.reference_effect, job.reference.rays);
  reference.seed = ReferenceSeed(options.seed);
  reference.cache_file =
      ReferenceCachePath(scene, job.plan.reference_effect, job.reference, reference_options);
  const std::string prefix = job.name.empty() ? "" : job.name + ": ";
  if (progress)
    progress->Begin(fmt::format(
        "{}reference, {}{}", prefix, reference.description,
        !reference.cache_file.empty() && std::filesystem::exists(reference.cache_file) ? " (cached)"
                                                                                       : ""));
  const auto start = std::chrono::steady_clock::now();
  bool rendered = false;
  reference.image = ReferenceImage(scene, job.plan.reference_effect, job.reference,
                                   reference_options, &rendered, peers);
  reference.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reference.cached = !rendered;
  if (progress) progress->End();
  report.feature = FeatureOf(job, reference_options, reference.image, progress, prefix, peers);

  std::vector<MethodRun> runs;
  for (const PlannedRun& run : job.plan.runs) runs.push_back(run.run);
  const auto begin = [&](const std::string& label) {
    if (progress) progress->Begin(prefix + label);
  };
  report.results = CompareMethods(
      scene, runs, reference.image, options,
      [&](int, int, const std::string& label) { begin(label); }, peers);
  report.curve = MeasureUniformCurve(job, scene, reference.image, report.results, report.feature,
                                     options, begin, peers);
  if (progress) progress->End();
  // Only the root writes; the others learn whether it could (and exit non-zero if not).
  if (peers)
    peers->RootStep([&] { WriteCompareReport(job.out, report); });
  else
    WriteCompareReport(job.out, report);
  return report;
}

std::optional<double> Speedup(const CompareReport& report, size_t run) {
  if (report.plan.layout != CompareLayout::kMethods) return std::nullopt;
  const Effect effect = report.plan.effects[0];
  for (size_t i = 0; i < report.results.size(); ++i)
    if (report.plan.runs[i].run.settings[effect].method == Method::kUniform)
      return report.results[i].seconds / report.results[run].seconds;
  return std::nullopt;
}

std::string ReportTitle(const CompareReport& report) {
  return report.title.empty()
             ? fmt::format("compare {}: {}", report.scene, EffectsTitle(report.plan))
             : report.title;
}

std::string RunImageFile(const PlannedRun& run) { return run.file_stem + ".png"; }
std::string RunHeatmapFile(const PlannedRun& run) { return run.file_stem + "-heatmap.png"; }

std::string CombinedLetter(const CompareReport& report) {
  return CaptionLetter(report.plan.runs.size());
}

namespace {

// The film with the per-pixel counts of `effects` only: the combined map of a combination
// shows the compared effects, not the scene's constant ones (figure 11's 4 shadow samples
// per point would paint every lit pixel green).
Film OnlyEffects(const Film& film, const std::vector<Effect>& effects) {
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : effects) tracked[static_cast<int>(e)] = film.tracks(e);
  Film only(film.width(), film.height(), tracked);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      PixelCounts counts;
      counts.rays = film.rays(x, y);
      for (Effect e : effects)
        if (film.tracks(e)) counts.effect(e) = film.effect(e, x, y);
      only.Set(x, y, film.colour(x, y), counts);
    }
  return only;
}

Image CompareHeatmap(const CompareReport& report, size_t run) {
  const MethodResult& r = report.results[run];
  const RenderSettings& settings = report.plan.runs[run].run.settings;
  const Effect first = report.plan.effects[0];
  if (report.plan.layout == CompareLayout::kMethods)
    return EffectHeatmapOverlay(r.film, first, settings[first]);
  return CombinedHeatmap(OnlyEffects(r.film, report.plan.effects), settings);
}

}  // namespace

void WriteCompareReport(const std::filesystem::path& dir, const CompareReport& report) {
  if (report.results.size() != report.plan.runs.size())
    throw std::logic_error("WriteCompareReport: one result per planned run expected");
  StagedFolder staged(dir);
  const std::filesystem::path& to = staged.path();
  try {
    for (size_t i = 0; i < report.results.size(); ++i) {
      const PlannedRun& run = report.plan.runs[i];
      WritePng(to / RunImageFile(run), report.results[i].image);
      WritePng(to / RunHeatmapFile(run), CompareHeatmap(report, i));
    }
    if (report.plan.layout == CompareLayout::kCombination && !report.results.empty())
      WritePng(to / kCombinedHeatmapFile, CompareHeatmap(report, report.results.size() - 1));
    WritePng(to / "reference.png", report.reference.image);
    WriteExr(to / "reference.exr", report.reference.image);
    WriteFileAtomically(to / "results.json", CompareResultsJson(report).dump(2) + "\n");
    WriteFileAtomically(to / "results.csv", CompareResultsCsv(report));
    WriteFileAtomically(to / "index.html", CompareReportHtml(report));
  } catch (const InputError& e) {
    // The file as the user knows it (DIR/reference.exr), not its staging folder's name.
    std::string why = e.what();
    const std::string staging = to.string(),
                      target = (dir.has_filename() ? dir : dir.parent_path()).string();
    for (size_t at = why.find(staging); at != std::string::npos;
         at = why.find(staging, at + target.size()))
      why.replace(at, staging.size(), target);
    throw InputError(fmt::format(
        "adaptrace: error: {}; no report was written to {} (an older report there is left as "
        "it was)",
        why, target));
  }
  staged.Commit();
}

}  // namespace adaptrace
