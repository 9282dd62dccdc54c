#pragma once
// `adaptrace compare` and `adaptrace figures` as a library: which renders a comparison
// makes (PlanComparison), running them against a converged reference with a progress
// display (RunComparison), and the report they leave in a folder (WriteCompareReport):
//
//   DIR/index.html      one self-contained page: captioned image grid, heatmaps, results
//                       table, SVG plots of error vs time and vs rays, a wipe/toggle/zoom
//                       view of any two images
//   DIR/results.json    every number of the page (docs/compare.md lists the keys)
//   DIR/results.csv     the results table, one row per run
//   DIR/<letter>-<label>.png, DIR/<letter>-<label>-heatmap.png, DIR/reference.png/.exr
//
// The engine underneath (reference cache, renders, metrics) is method_comparison.h.

#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/scene_description.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace adaptrace {

enum class CompareLayout {
  kMethods,      // the methods of one effect, adaptive ones across an eps sweep (figs. 3-10)
  kCombination,  // two effects: (a) only the first, (b) only the second, (c) both, (d) the
                 // combined heatmap of (c) (figs. 11 and 12)
};

// What the user asked for; empty fields take the scene's values.
struct CompareRequest {
  std::vector<Effect> effects;       // one (methods layout) or two (combination)
  std::vector<std::string> methods;  // methods layout: names from MethodNames(effect), empty =
                                     // all but stratified/jittered; combination: one per effect
  std::vector<float> eps;            // methods layout: eps sweep of the adaptive methods
  std::optional<int> max_rays;       // N of uniform methods, the maximum of adaptive ones
};

// "aa" -> {aa}; "aa+glossy" -> {aa, glossy}. Throws InputError naming the valid effects.
std::vector<Effect> ParseCompareEffects(const std::string& text);

struct PlannedRun {
  MethodRun run;       // label ("tum eps 0.05") and the full settings
  std::string letter;  // the paper's caption letter: "a", "b", ...
  std::string method;  // the compared effect's method name; combination: "aa tum + glossy adaptive"
  std::optional<float> eps;  // adaptive runs of the methods layout
  int max_rays = 0;          // the compared effect's rays (combination: the first effect's)
  std::string family;        // curve of the plots: the method name (combination: the label)
  std::string caption;    // the paper's style: "TUM", "256 rays per pixel", "Only antialiasing TUM"
  std::string file_stem;  // "e-tum-eps-0.05": the run's PNG names
};

struct ComparePlan {
  CompareLayout layout = CompareLayout::kMethods;
  std::vector<Effect> effects;    // the compared effect(s)
  Effect reference_effect{};      // the effect the reference samples with its --reference-rays
  RenderSettings reference_base;  // settings the reference starts from (see ReferenceSettings)
  std::vector<PlannedRun> runs;   // in caption order: off, uniform, then adaptive methods
};

// Rays per point of the second effect of a combination's reference: it is sampled inside
// each of the pixel effect's reference rays, so a pixel averages reference_rays x this many.
inline constexpr int kCombinationReferenceInnerRays = 4;

// The runs for `request` on a scene whose settings are `scene_settings`. Throws InputError
// (starting with the flag at fault and listing the valid names) for unknown or repeated
// methods, bad eps or ray counts, and runs whose settings are invalid together.
ComparePlan PlanComparison(const RenderSettings& scene_settings, const CompareRequest& request);

// Relative cost of a render with these settings, for the ETA: the product over effects of
// 1 (off), N (uniform) or 1 + N/20 (adaptive).
double EstimatedCost(const RenderSettings& settings);

// "[3/7] fig5: tpm eps 0.05 ... ETA 1 min 20 s" lines on stderr, one per render; the ETA is
// the finished renders' seconds per unit of EstimatedCost times the cost still to come.
class CompareProgress {
 public:
  explicit CompareProgress(bool enabled) : enabled_(enabled) {}
  void Plan(double cost) { planned_.push_back(cost); }  // every render, in order, first
  void Begin(const std::string& what);                  // the next planned render starts
  void End();                                           // it finished
  int planned() const { return static_cast<int>(planned_.size()); }
  double elapsed() const;

 private:
  bool enabled_;
  std::vector<double> planned_;
  int next_ = 0;
  bool running_ = false;
  double done_cost_ = 0, done_seconds_ = 0;
  std::chrono::steady_clock::time_point started_, first_ = std::chrono::steady_clock::now();
};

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
  int threads = 0;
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
};

// Plans the job's renders (reference: cost 0 when cached) on `progress`.
void PlanProgress(const CompareJob& job, const RenderOptions& options, CompareProgress& progress);

// Loads or renders the reference, renders every run (threads, seed and show_progress from
// `options`), writes the report to job.out and returns it.
CompareReport RunComparison(const CompareJob& job, const RenderOptions& options,
                            CompareProgress* progress);

// Speedup of each result: the uniform run's seconds / its seconds (empty without a uniform run).
std::optional<double> Speedup(const CompareReport& report, size_t run);

nlohmann::ordered_json CompareResultsJson(const CompareReport& report);
std::string CompareResultsCsv(const CompareReport& report);
std::string CompareReportHtml(const CompareReport& report);

// Writes every file of the report into `dir` (created if missing). Files are written
// atomically; an existing report there is overwritten.
void WriteCompareReport(const std::filesystem::path& dir, const CompareReport& report);

// The gallery of `adaptrace figures`: one card per figure linking DIR/<fig>/index.html.
struct GalleryEntry {
  std::string name;       // "fig3": also the folder under the gallery
  std::string title;      // "Figures 3 and 4: antialiasing"
  std::string caption;    // the paper's caption
  std::string thumbnail;  // relative to the gallery, e.g. "fig3/e-tum-eps-0.05.png"
  int width = 0, height = 0;
  nlohmann::ordered_json summary;  // the report's results.json
};
std::string GalleryHtml(const std::vector<GalleryEntry>& entries, double seconds);
void WriteGallery(const std::filesystem::path& dir, const std::vector<GalleryEntry>& entries,
                  double seconds);

// Where references are cached unless --cache says otherwise: $XDG_CACHE_HOME/adaptrace,
// else $HOME/.cache/adaptrace, else (no home) `out`/../.adaptrace-cache.
std::filesystem::path DefaultReferenceCache(const std::filesystem::path& out);

// Creates the report folder and checks a file can be written there; InputError otherwise.
void PrepareReportFolder(const std::filesystem::path& dir);

// What a finished comparison prints on stdout: where the reference came from, one line
// per run, and the files written.
std::string CompareSummaryText(const CompareReport& report, const std::filesystem::path& dir);

// "20.89 s", "0.044 s": a caption's time.
std::string FormatSeconds(double seconds);

}  // namespace adaptrace
