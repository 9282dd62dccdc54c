// adaptrace figures --out DIR [--only fig3,fig5] [--width W] [--height H] [--target-error LIST]
//                   [--sampler S] [--light-sampling L] [--glossy-mis on|off]
//                   [--reference-rays R] [--cache DIR | --no-cache] [--threads N] [--seed S] [-q]
//
// Every paper figure's comparison into DIR/<fig>/ and a gallery DIR/index.html linking them.

#include <adaptrace/distributed/session.h>
#include <adaptrace/distributed/shared_comparison.h>
#include <adaptrace/render/film.h>
#include <adaptrace/report/compare_report.h>
#include <adaptrace/report/compare_results.h>
#include <adaptrace/report/figures_gallery.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/paper_figures.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/memory_budget.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "common_options.h"
#include "interrupts.h"

namespace adaptrace::cli {

namespace {

constexpr int kDefaultReferenceRays = 1024;  // as compare: see docs/compare.md

// One figure of the paper: the built-in scene that recreates it, what is compared, and the
// paper's captions.
struct FigureSpec {
  const char* name;    // built-in scene and folder
  const char* effect;  // as --effect: "aa", or "aa+glossy" for the combination layout
  std::vector<std::string> methods;
  std::vector<float> eps;  // empty: the scene's
  const char* title;
  const char* caption;          // the paper's caption of the renders
  const char* heatmap_caption;  // the paper's caption of the heatmaps ("" when none)
};

const std::vector<FigureSpec>& FigureSpecs() {
  static const std::vector<FigureSpec> specs = {
      {"fig1",
       "aa",
       {"none", "uniform", "fum", "tum"},
       {0.01f, 0.02f, 0.05f, 0.1f},
       "Figure 1: FUM with \u03b5 = 0.01, and the importance of \u03b5",
       "Figure 1: FUM with \u03b5 = 0.01. Way, way more pixels need to have the maximum number "
       "of rays sent through them than in figure 4d, where \u03b5 = 0.05 (section 3.5). Figure "
       "3's scene, with FUM and TUM each run across an \u03b5 sweep: one curve per method in "
       "the plots.",
       "Compare FUM at \u03b5 = 0.01 with FUM at \u03b5 = 0.05 (figure 4d)."},
      {"fig2",
       "shadows",
       {},
       {},
       "Figure 2: a bigger light source, soft shadows SQM with \u03b5 = 0.01",
       "Figure 2: A bigger light source causes more banding when using the soft shadows SQM "
       "with \u03b5 = 0.01.",
       ""},
      {"fig3",
       "aa",
       {},
       {},
       "Figures 3 and 4: antialiasing",
       "Figure 3: Comparison of antialiasing methods. There are also four soft shadow samples "
       "per pixel (to give it something to antialias). \u03b5 = 0.05. All of them have the "
       "maximum number of rays per pixel set at 256 so as to stay consistent with the "
       "non-adaptive method.",
       "Figure 4: The same as the previous figure, except the pixels affected by each "
       "antialiasing method are in red\u2014the brighter the red, the more rays were used for "
       "that pixel."},
      {"fig5",
       "shadows",
       {},
       {},
       "Figures 5 and 6: soft shadows",
       "Figure 5: Comparison of soft shadowing methods. \u03b5 = 0.01. The last three all have "
       "256 as the maximum number of rays per point so as to stay consistent with the "
       "non-adaptive method.",
       "Figure 6: The same as the previous figure, except the points affected by each soft "
       "shadowing method are in green\u2014the brighter the green, the more shadow rays were "
       "used at that point."},
      {"fig7",
       "glossy",
       {},
       {},
       "Figures 7 and 9: glossy reflection",
       "Figure 7: Comparison of glossy reflection methods. \u03b5 = 0.05. 256 is the maximum "
       "number of reflected rays per point so as to stay consistent with the non-adaptive "
       "method.",
       "Figure 9: The same as in figure 7, except the points affected by each glossy "
       "reflection method are in yellow."},
      {"fig8",
       "motion",
       {},
       {},
       "Figures 8 and 10: motion blur",
       "Figure 8: Comparison of motion blur methods. 256 is the maximum number of temporal "
       "rays per pixel so as to stay consistent with the non-adaptive method.",
       "Figure 10: The same as in figure 8, except the points affected by each motion blur "
       "method are in cyan."},
      {"fig11",
       "aa+glossy",
       {},
       {},
       "Figure 11: antialiasing TUM and adaptive glossiness",
       "Figure 11: A combination of antialiasing and glossiness (with a 4 constant "
       "non-adaptive soft shadow samples per point).",
       ""},
      {"fig12",
       "aa+shadows",
       {},
       {},
       "Figure 12: antialiasing FUM and soft shadows FPM",
       "Figure 12: A combination of antialiasing and soft shadows.",
       ""},
  };
  return specs;
}

struct FiguresArguments {
  std::string out;
  std::vector<std::string> only;
  std::optional<int> width, height;
  int reference_rays = kDefaultReferenceRays;
  std::string cache;
  bool no_cache = false;
  int threads = 0;
  std::string seed;  // parsed by ParseSeed
  bool quiet = false;
  std::vector<float> target_errors;
  SamplingFlags sampling;
  bool no_uniform_curve = false;
  std::optional<int> curve_max;  // none: the runs' maximum
};

// The run the gallery shows: the figure's own method at its own eps (methods layout), or
// (c), both effects (combination).
size_t ThumbnailRun(const ComparePlan& plan, const RenderSettings& scene) {
  if (plan.layout == CompareLayout::kCombination || plan.runs.empty()) return plan.runs.size() - 1;
  const Effect e = plan.effects[0];
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    const EffectSettings& s = plan.runs[i].run.settings[e];
    if (s.method == scene[e].method && (!IsAdaptive(s.method) || s.eps == scene[e].eps)) return i;
  }
  return plan.runs.size() - 1;
}

void RunFigures(const FiguresArguments& args) {
  const uint64_t seed = ParseSeed(args.seed);
  CheckSizeFlag("--width", args.width);
  CheckSizeFlag("--height", args.height);
  std::vector<std::string> known;
  for (const FigureSpec& spec : FigureSpecs()) known.emplace_back(spec.name);
  for (const std::string& name : args.only)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(fmt::format("--only: no paper figure \"{}\"; the figures are: {}", name,
                                   fmt::join(known, ", ")));
  if (args.reference_rays < 1 || args.reference_rays > kMaxRaysPerPoint)
    throw InputError(fmt::format("--reference-rays: must be 1 to {}, got {}", kMaxRaysPerPoint,
                                 args.reference_rays));
  if (args.no_cache && !args.cache.empty())
    throw InputError("--cache and --no-cache: give one of them");

  const std::filesystem::path out = args.out;
  std::vector<CompareJob> jobs;
  std::vector<size_t> thumbnails;
  for (const FigureSpec& spec : FigureSpecs()) {
    if (!args.only.empty() &&
        std::find(args.only.begin(), args.only.end(), spec.name) == args.only.end())
      continue;
    CompareJob job;
    job.scene = std::string(kBuiltinPrefix) + spec.name;
    job.name = spec.name;
    job.description = MakeBuiltinScene(spec.name);
    ApplySamplingFlags(args.sampling, job.description.render);
    if (args.width) job.description.image.width = *args.width;
    if (args.height) job.description.image.height = *args.height;
    CheckImageSize(job.description.image.width, job.description.image.height,
                   args.width || args.height ? "--width/--height" : job.scene);
    CompareRequest request;
    request.effects = ParseCompareEffects(spec.effect);
    request.methods = spec.methods;
    // auto beside the paper's methods wherever the effect has one (the default methods
    // include it already; a figure that lists its methods gets it added).
    const bool methods_layout = request.effects.size() == 1;
    if (methods_layout && !request.methods.empty() && HasAutoMethod(request.effects[0]))
      request.methods.push_back("auto");
    request.eps = spec.eps;
    if (methods_layout && HasAutoMethod(request.effects[0]))
      request.target_errors = args.target_errors;
    job.plan = PlanComparison(job.description.render, request);
    CheckComparedEffectsHavePoints(job.description, job.plan);
    // The figures run one after the other: each must fit on its own.
    CheckMemory(EstimateComparison(job.description, job.description.render,
                                   static_cast<int>(job.plan.runs.size())),
                job.scene);
    thumbnails.push_back(ThumbnailRun(job.plan, job.description.render));
    job.out = out / spec.name;
    job.reference.rays = args.reference_rays;
    job.uniform_curve = !args.no_uniform_curve;
    job.curve_max = CheckCurveMax(args.no_uniform_curve, args.curve_max);
    if (!args.no_cache)
      job.reference.cache_dir =
          args.cache.empty() ? DefaultReferenceCache(out) : std::filesystem::path(args.cache);
    job.title = spec.title;
    job.caption = spec.caption;
    job.heatmap_caption = spec.heatmap_caption;
    jobs.push_back(std::move(job));
  }
  const bool root = distributed::IsRoot();
  if (root) {  // under MPI only the root writes
    PrepareGalleryFolder(out);
    for (const CompareJob& job : jobs) PrepareReportFolder(job.out);
  }

  RenderOptions options;
  options.threads = ThreadsToUse(args.threads);
  options.seed = seed;
  options.show_progress = !args.quiet;
  options.cancel = &InstallInterruptHandlers();
  // Under MPI: every rank got this far (or the root reports the first one's error); then
  // every rank shares every render of every figure (docs/distributed.md).
  distributed::AgreeToStart();
  const std::unique_ptr<ComparisonPeers> peers =
      distributed::MakeComparisonPeers(options.cancel, options.threads);
  CompareProgress progress(!args.quiet && root);
  size_t done = 0;  // figures finished
  try {
    if (root)
      for (const CompareJob& job : jobs) PlanProgress(job, options, progress);
    std::vector<GalleryEntry> gallery;
    for (; done < jobs.size(); ++done) {
      const CompareJob& job = jobs[done];
      const CompareReport report =
          RunComparison(job, options, root ? &progress : nullptr, peers.get());
      if (!root) continue;
      const nlohmann::ordered_json results = CompareResultsJson(report);
      GalleryEntry entry;
      entry.name = job.name;
      entry.title = job.title;
      entry.caption = job.caption;
      entry.thumbnail =
          job.name + "/" + results["runs"][thumbnails[done]]["image"].get<std::string>();
      entry.width = report.reference.image.width;
      entry.height = report.reference.image.height;
      entry.summary = results;
      gallery.push_back(std::move(entry));
      if (!args.quiet) fmt::print("{}:\n{}", job.name, CompareSummaryText(report, job.out));
    }
    const auto write_gallery = [&] { WriteGallery(out, gallery, progress.elapsed()); };
    if (peers) {
      peers->RootStep(write_gallery);
      peers->Finish();
    } else {
      write_gallery();
    }
  } catch (const ComparisonCancelled& e) {
    // Figures finished before keep their folders; the gallery is written only at the end.
    throw Interrupted(
        fmt::format("adaptrace: interrupted in {}: {}; {} of {} figures done, no gallery written",
                    jobs[done].name, e.what(), done, jobs.size()));
  } catch (const distributed::PeerFailed&) {
    throw;
  } catch (const std::exception& e) {
    if (peers) peers->Abandon(e.what());  // the other ranks wait for the root's word
    throw;
  }
  if (!root) return;
  if (!args.quiet) {
    fmt::print(
        stderr, "adaptrace: {} figures, {} renders{} in {}\n", jobs.size(), progress.planned(),
        distributed::Processes() > 1 ? fmt::format(" by {} processes", distributed::Processes())
                                     : std::string(),
        FormatDuration(progress.elapsed()));
    fmt::print("adaptrace: wrote {}\n", (out / "index.html").string());
  }
}

}  // namespace

namespace {

// Which effects have auto comes from their method tables, so the note follows them.
std::string AutoNote() {
  std::vector<std::string_view> with_auto;
  for (Effect e : kAllEffects)
    if (HasAutoMethod(e)) with_auto.push_back(EffectName(e));
  return fmt::format(
      "Every figure of one effect that has an auto method ({}) runs auto beside the paper's\n"
      "methods, at --target-error's values; every figure of one effect gets the uniform\n"
      "curve and equal-error speedups (docs/compare.md).\n",
      fmt::join(with_auto, ", "));
}

}  // namespace

Command AddFiguresCommand(CLI::App& app) {
  auto args = std::make_shared<FiguresArguments>();
  CLI::App* figures = app.add_subcommand(
      "figures", "Regenerate every figure of the paper as a comparison, with a gallery page");
  std::string list;
  for (const FigureSpec& spec : FigureSpecs()) {
    list += fmt::format("  {:<6} --effect {:<11} {}\n", spec.name, spec.effect, spec.title);
    if (!spec.methods.empty())
      list += fmt::format("         --methods {} --eps {}\n", fmt::join(spec.methods, ","),
                          fmt::join(spec.eps, ","));
  }
  figures->footer(
      "Figures (each: DIR/<fig>/index.html, as `adaptrace compare builtin:<fig>` writes it):\n" +
      list + AutoNote() +
      "Examples:\n"
      "  adaptrace figures --out figures          then open figures/index.html\n"
      "  adaptrace figures --out quick --only fig3,fig5 --width 160 --height 120\n"
      "See docs/paper-figures.md.");
  figures->add_option("--out", args->out, "Folder for the gallery and one folder per figure")
      ->required();
  figures->add_option("--only", args->only, "Only these figures, comma separated")->delimiter(',');
  figures->add_option("--width", args->width, "Image width in pixels (default: the scenes', 320)");
  figures->add_option("--height", args->height, "Image height in pixels (default: 240)");
  figures
      ->add_option("--reference-rays", args->reference_rays,
                   "Rays per point of each converged reference")
      ->capture_default_str();
  figures->add_option("--cache", args->cache,
                      "Folder of cached references (default: $XDG_CACHE_HOME/adaptrace or "
                      "~/.cache/adaptrace)");
  figures->add_flag("--no-cache", args->no_cache, "Render the references and do not cache them");
  AddTargetErrorsOption(figures, args->target_errors);
  AddSamplingOptions(figures, args->sampling);
  AddUniformCurveOptions(figures, args->no_uniform_curve, args->curve_max);
  figures->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddSeedOption(figures, args->seed, "Random seed of the runs");
  figures->add_flag("-q,--quiet", args->quiet, "No progress and no summary");
  return {figures, [args] { RunFigures(*args); }};
}

}  // namespace adaptrace::cli
