// adaptrace compare SCENE --effect EFFECT [--methods a,b,c] [--eps LIST] [--target-error LIST]
//                   [--max N] --out DIR [--reference-rays R] [--cache DIR | --no-cache]
//                   [--width W] [--height H] [--sampler S] [--light-sampling L]
//                   [--glossy-mis on|off] [--threads N] [--seed S] [-q]

#include <adaptrace/distributed/session.h>
#include <adaptrace/distributed/shared_comparison.h>
#include <adaptrace/render/film.h>
#include <adaptrace/report/compare_report.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/memory_budget.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "common_options.h"
#include "interrupts.h"

namespace adaptrace::cli {

namespace {

// A converged enough reference at the default 320 x 240 in a minute or two on 2 cores
// (4096 takes about 6 minutes for figure 3's scene): see docs/compare.md.
constexpr int kDefaultReferenceRays = 1024;

struct CompareArguments {
  std::string scene;
  std::string effect;
  std::vector<std::string> methods;
  std::vector<float> eps;
  std::vector<float> target_errors;
  std::optional<int> max_rays;
  std::string out;
  int reference_rays = kDefaultReferenceRays;
  std::string cache;
  bool no_cache = false;
  std::optional<int> width, height;
  int threads = 0;
  std::string seed;  // parsed by ParseSeed
  bool quiet = false;
  SamplingFlags sampling;
  bool no_uniform_curve = false;
  std::optional<int> curve_max;  // none: the runs' maximum
};

void RunCompare(const CompareArguments& args) {
  // Everything is checked before the output folder is created or anything rendered.
  const uint64_t seed = ParseSeed(args.seed);
  CheckSizeFlag("--width", args.width);
  CheckSizeFlag("--height", args.height);
  CompareRequest request;
  request.effects = ParseCompareEffects(args.effect);
  request.methods = args.methods;
  request.eps = args.eps;
  request.target_errors = args.target_errors;
  request.max_rays = args.max_rays;
  if (args.reference_rays < 1 || args.reference_rays > kMaxRaysPerPoint)
    throw InputError(fmt::format("--reference-rays: must be 1 to {}, got {}", kMaxRaysPerPoint,
                                 args.reference_rays));
  if (args.no_cache && !args.cache.empty())
    throw InputError("--cache and --no-cache: give one of them");
  SceneDescription description = [&] {
    const LoadingGuard loading;
    const StatusLine status("adaptrace: loading " + args.scene, !args.quiet);
    return LoadSceneSource(args.scene);
  }();
  ApplySamplingFlags(args.sampling, description.render);
  if (args.width) description.image.width = *args.width;
  if (args.height) description.image.height = *args.height;
  CheckImageSize(description.image.width, description.image.height,
                 args.width || args.height ? "--width/--height" : description.name);

  CompareJob job;
  job.scene = args.scene;
  job.plan = PlanComparison(description.render, request);
  // A scene with nothing for the effect to sample would give a report of identical images.
  CheckComparedEffectsHavePoints(description, job.plan);
  CheckMemory(
      EstimateComparison(description, description.render, static_cast<int>(job.plan.runs.size())),
      description.name);
  job.description = std::move(description);
  job.out = args.out;
  job.reference.rays = args.reference_rays;
  job.uniform_curve = !args.no_uniform_curve;
  job.curve_max = CheckCurveMax(args.no_uniform_curve, args.curve_max);
  if (!args.no_cache)
    job.reference.cache_dir =
        args.cache.empty() ? DefaultReferenceCache(job.out) : std::filesystem::path(args.cache);
  const bool root = distributed::IsRoot();
  if (root) PrepareReportFolder(job.out);  // under MPI only the root writes

  RenderOptions options;
  options.threads = ThreadsToUse(args.threads);
  options.seed = seed;
  options.show_progress = !args.quiet;
  options.cancel = &InstallInterruptHandlers();
  // Under MPI: every rank got this far (or the root reports the first one's error); then
  // every rank shares every render of the plan (docs/distributed.md).
  distributed::AgreeToStart();
  const std::unique_ptr<ComparisonPeers> peers =
      distributed::MakeComparisonPeers(options.cancel, options.threads);
  CompareProgress progress(!args.quiet && root);
  const CompareReport report = [&] {
    try {
      if (root) PlanProgress(job, options, progress);
      CompareReport made = RunComparison(job, options, root ? &progress : nullptr, peers.get());
      if (peers) peers->Finish();
      return made;
    } catch (const ComparisonCancelled& e) {
      // The report is written only once every run is done: nothing half-made is left.
      throw Interrupted(fmt::format("adaptrace: interrupted: {}; no report written to {}", e.what(),
                                    job.out.string()));
    } catch (const distributed::PeerFailed&) {
      throw;
    } catch (const std::exception& e) {
      if (peers) peers->Abandon(e.what());  // the other ranks wait for the root's word
      throw;
    }
  }();
  if (!root) return;
  if (!args.quiet) {
    fmt::print(stderr, "adaptrace: {} renders{} in {}\n", progress.planned(),
               distributed::Processes() > 1
                   ? fmt::format(" by {} processes", distributed::Processes())
                   : std::string(),
               FormatDuration(progress.elapsed()));
    fmt::print("{}", CompareSummaryText(report, job.out));
  }
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArguments>();
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Render the methods of an effect against a converged reference; write an HTML report");
  compare->footer(
      "Examples:\n"
      "  adaptrace compare builtin:fig3 --effect aa --out report\n"
      "  adaptrace compare builtin:fig5 --effect shadows --methods hard,uniform,tpm \\\n"
      "      --eps 0.005,0.01,0.02,0.05 --out shadows-sweep\n"
      "  adaptrace compare builtin:fig11 --effect aa+glossy --out fig11   (a) aa only,\n"
      "      (b) glossy only, (c) both, (d) their combined heatmap\n"
      "  adaptrace compare scene.json --effect glossy --max 64 --reference-rays 512 --out g\n"
      "  adaptrace compare builtin:fig3 --effect aa --target-error 1e-3,1e-4,1e-5 --out a\n"
      "      (auto at three target errors beside the paper's methods)\n"
      "Then open report/index.html in a browser (it works from file://).\n"
      "Writes DIR/index.html, DIR/results.json, DIR/results.csv, a PNG and a heatmap PNG per\n"
      "run, DIR/reference.png and DIR/reference.exr. See docs/compare.md.");
  compare->add_option("scene", args->scene, "Scene file or builtin:NAME")->required();
  compare
      ->add_option("--effect", args->effect,
                   "Effect to compare: aa, shadows, glossy, motion, dof; or two joined by + "
                   "(e.g. aa+glossy) for the (a) only one, (b) only the other, (c) both layout")
      ->required();
  compare
      ->add_option("--methods", args->methods,
                   "Methods to compare, comma separated (default: all but stratified and "
                   "jittered, auto included where the effect has it); a combination: one method "
                   "per effect")
      ->delimiter(',');
  compare
      ->add_option("--eps", args->eps,
                   "Comma-separated eps values each adaptive method is run with (default: the "
                   "scene's)")
      ->delimiter(',');
  AddTargetErrorsOption(compare, args->target_errors);
  compare->add_option("--max", args->max_rays,
                      "N of the uniform method and the maximum of adaptive ones (default: the "
                      "scene's rays for the effect)");
  compare->add_option("--out", args->out, "Folder for the report (created)")->required();
  compare
      ->add_option("--reference-rays", args->reference_rays,
                   "Rays per point of the converged reference (stratified for aa)")
      ->capture_default_str();
  compare->add_option("--cache", args->cache,
                      "Folder of cached references (default: $XDG_CACHE_HOME/adaptrace or "
                      "~/.cache/adaptrace)");
  compare->add_flag("--no-cache", args->no_cache, "Render the reference and do not cache it");
  compare->add_option("--width", args->width, "Image width in pixels (overrides the scene)");
  compare->add_option("--height", args->height, "Image height in pixels (overrides the scene)");
  AddSamplingOptions(compare, args->sampling);
  AddUniformCurveOptions(compare, args->no_uniform_curve, args->curve_max);
  compare->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddSeedOption(compare, args->seed, "Random seed of the runs");
  compare->add_flag("-q,--quiet", args->quiet, "No progress and no summary");
  return {compare, [args] { RunCompare(*args); }};
}

}  // namespace adaptrace::cli
