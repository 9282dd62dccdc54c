#pragma once
// `adaptrace compare` and `adaptrace figures` as a library: running a planned comparison
// (compare_plan.h) against a converged reference with a progress display (RunComparison),
// and the report it leaves in a folder (WriteCompareReport):
//
//   DIR/index.html      one self-contained page (compare_page.h)
//   DIR/results.json    every number of the page (compare_results.h; docs/compare.md lists
//   DIR/results.csv     the keys), and the results table, one row per run
//   DIR/<letter>-<label>.png, DIR/<letter>-<label>-heatmap.png, DIR/reference.png/.exr
//
// The engine underneath (reference cache, renders, metrics) is method_comparison.h.

#include <adaptrace/report/compare_plan.h>
#include <adaptrace/report/compare_progress.h>
#include <adaptrace/report/feature_error.h>
#include <adaptrace/report/method_comparison.h>
#include <adaptrace/report/uniform_curve.h>
#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adaptrace {

struct CompareReference {
  std::string description;  // "stratified 1024 rays per pixel"
  RenderSettings settings;  // what it was rendered with
  int rays = 0;
  uint64_t seed = 0;
  double seconds = 0;  // to render it, or to load it from the cache
  bool cached = false;
  std::filesystem::path cache_file;  // empty: no cache
  Image image;
};

struct CompareReport {
  std::string scene;            // as given, e.g. "builtin:fig5"
  std::string name;             // short name for progress and file titles, e.g. "fig5"
  std::string title;            // page heading; empty: "compare SCENE: EFFECT"
  std::string caption;          // optional text under the renders (a paper's figure caption)
  std::string heatmap_caption;  // optional text under the heatmaps
  ComparePlan plan;
  CompareReference reference;
  std::vector<MethodResult> results;  // one per plan.runs, same order
  UniformCurve curve;                 // methods layout: the uniform curve (uniform_curve.h)
  FeatureReference feature;           // hard-case scenes: the feature (feature_error.h)
  int threads = 0;                    // per process
  int processes = 1;                  // that shared every render (under MPI)
  uint64_t seed = 0;
};

// One comparison to run: the scene (size already applied), its plan and where it goes.
struct CompareJob {
  std::string scene;  // as given on the command line
  std::string name;
  SceneDescription description;
  ComparePlan plan;
  ReferenceOptions reference;
  std::filesystem::path out;
  std::string title, caption, heatmap_caption;
  // The uniform curve (methods layout only): rendered unless off, up to curve_max rays per
  // point (0: the largest max_rays of the runs).
  bool uniform_curve = true;
  int curve_max = 0;
};

// The curve renders a job makes: the ladder of CurveSettings, less those that are one of
// the planned runs (whose result is reused). Empty for a combination or with the curve off.
std::vector<MethodRun> CurveRuns(const CompareJob& job);

// Renders the job's curve (CurveRuns, `begin(label)` before each) and measures it against
// `reference`, taking the points that are planned runs from `results`.
// With a present `feature`, each point also gets its in-feature relMSE. With `peers` every
// process renders the curve and the root measures it (the others' points have no errors).
UniformCurve MeasureUniformCurve(const CompareJob& job, const Scene& scene, const Image& reference,
                                 const std::vector<MethodResult>& results,
                                 const FeatureReference& feature, const RenderOptions& options,
                                 const std::function<void(const std::string&)>& begin,
                                 ComparisonPeers* peers = nullptr);

// Plans the job's renders (reference: cost 0 when cached) on `progress`.
void PlanProgress(const CompareJob& job, const RenderOptions& options, CompareProgress& progress);

// Loads or renders the reference, renders every run (threads, seed and show_progress from
// `options`), writes the report to job.out and returns it. With `peers` (under MPI) every
// process calls it and shares each render; the root alone measures and writes the report,
// and only its CompareReport is whole (the others' have no images nor errors).
CompareReport RunComparison(const CompareJob& job, const RenderOptions& options,
                            CompareProgress* progress, ComparisonPeers* peers = nullptr);

// Speedup of each result: the uniform run's seconds / its seconds (empty without a uniform run).
std::optional<double> Speedup(const CompareReport& report, size_t run);

// The run's equal-error cost on the report's uniform curve (kind kNone without a curve).
EqualError RunEqualError(const CompareReport& report, size_t run);
// The curve's time at the run's error / the run's time, and the same in rays; empty when
// the curve gives no number (kNone, kBeyond).
std::optional<double> EqualErrorSpeedup(const CompareReport& report, size_t run);
std::optional<double> EqualErrorRayRatio(const CompareReport& report, size_t run);
// "3.21x", "~3.21x" (extrapolated), "beyond the curve", "" (no curve), for text and pages.
std::string EqualErrorText(const CompareReport& report, size_t run, bool rays);

// The page heading: the report's title, else "compare SCENE: EFFECT".
std::string ReportTitle(const CompareReport& report);

// The report's file names: a run's render and heatmap, a combination's (d).
std::string RunImageFile(const PlannedRun& run);
std::string RunHeatmapFile(const PlannedRun& run);
inline constexpr const char* kCombinedHeatmapFile = "d-combined-heatmap.png";
// The combination's (d): the letter after the runs.
std::string CombinedLetter(const CompareReport& report);

// Writes every file of the report into a staging folder beside `dir` and moves them into
// `dir` at the end (StagedFolder): on any failure (InputError naming the file) nothing of
// the new report is left and an older report in `dir` is untouched. An older report's
// files are replaced, other files in `dir` left alone.
void WriteCompareReport(const std::filesystem::path& dir, const CompareReport& report);

// Where references are cached unless --cache says otherwise: $XDG_CACHE_HOME/adaptrace,
// else $HOME/.cache/adaptrace, else (no home) `out`/../.adaptrace-cache.
std::filesystem::path DefaultReferenceCache(const std::filesystem::path& out);

// Checks, before anything is rendered, that a report can be written to `dir`: creates its
// parent folders (not `dir` itself) and makes and removes a staging folder beside it;
// InputError otherwise.
void PrepareReportFolder(const std::filesystem::path& dir);

// What a finished comparison prints on stdout: where the reference came from, one line
// per run, and the files written.
std::string CompareSummaryText(const CompareReport& report, const std::filesystem::path& dir);

}  // namespace adaptrace
