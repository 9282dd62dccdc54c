// adaptrace render [SCENE] [-o out.png] [--exr out.exr] [--width W] [--height H]
//                  [--threads N] [--seed S] [--stats F] [--heatmap F] [--frame] ...

#include <adaptrace/distributed/session.h>
#include <adaptrace/render/film.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/report/heatmaps.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/framing.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/memory_budget.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>

#include "commands.h"
#include "common_options.h"
#include "interrupts.h"
#include "render_outputs.h"

namespace adaptrace::cli {

namespace {

// The flags of one effect; unset ones leave the scene file's value alone.
struct EffectFlags {
  std::optional<std::string> method;
  std::optional<int> rays;
  std::optional<float> eps;
  std::optional<int> sqm_depth;
  std::optional<bool> sqm_reuse;
};

struct RenderArguments {
  std::string scene = std::string(kBuiltinPrefix) + kDefaultBuiltinScene;
  std::string png = "render.png";
  std::string exr;
  std::string stats;
  std::string heatmap;
  std::string heatmap_effect;
  std::string heatmap_scale = "auto";
  std::optional<int> width, height;
  int threads = 0;
  std::string seed;  // parsed by ParseSeed
  std::string memory_limit;
  int tile_size = 16;
  bool quiet = false;
  bool frame = false;
  std::string camera;  // a glTF scene's camera by name
  std::array<EffectFlags, kEffectCount> effects;
  SamplingFlags sampling;  // --sampler, --light-sampling, --glossy-mis (common_options.h)
  std::optional<float> target_error;
  std::optional<double> time_budget;
};

void ApplyEffectFlags(const RenderArguments& args, RenderSettings& settings) {
  for (Effect e : kAllEffects) {
    const EffectFlags& flags = args.effects[static_cast<int>(e)];
    EffectSettings& s = settings[e];
    if (flags.method) s.method = *ParseMethod(e, *flags.method);  // CLI11 checked the name
    if (flags.rays) s.rays = *flags.rays;
    if (flags.eps) s.eps = *flags.eps;
    if (flags.sqm_depth) s.sqm_depth = *flags.sqm_depth;
    if (flags.sqm_reuse) s.sqm_reuse = *flags.sqm_reuse;
  }
  ApplySamplingFlags(args.sampling, settings);
  if (args.target_error) {
    ValidateTargetError(*args.target_error, fmt::format("--target-error {}", *args.target_error));
    settings.target_error = *args.target_error;
  }
  ValidateRenderSettings(settings, "command line");
}

// Flag spellings per effect: --shadows picks the method, --shadow-rays its count.
struct EffectFlagNames {
  const char* method;
  const char* prefix;
};
constexpr EffectFlagNames kFlagNames[kEffectCount] = {{"--aa", "--aa"},
                                                      {"--shadows", "--shadow"},
                                                      {"--glossy", "--glossy"},
                                                      {"--motion", "--motion"},
                                                      {"--dof", "--dof"}};

void AddEffectOptions(CLI::App* render, RenderArguments& args) {
  render
      ->add_option("--sampler", args.sampling.sampler,
                   "Where every domain's samples come from: independent (a hash per sample), "
                   "stratified (jittered strata, progressive: a jittered 2^j x 2^j grid in "
                   "each prefix of 4^j) or sobol (Owen-scrambled Sobol: every elementary "
                   "interval stratified in power-of-two prefixes); overrides the scene's "
                   "render.sampler")
      ->check(CLI::IsMember({"independent", "stratified", "sobol"}));
  render
      ->add_option("--light-sampling", args.sampling.light_sampling,
                   "Where shadow rays aim on a quad light: area (uniform over its area) or "
                   "solid-angle (uniform over the solid angle of its part above the point's "
                   "horizon: exactly N rays, less noise near it and in highlights); overrides the "
                   "scene's render.light_sampling")
      ->check(CLI::IsMember({"area", "solid-angle"}));
  render
      ->add_option("--glossy-mis", args.sampling.glossy_mis,
                   "on: glossy points sample the lights too, combined with their lobe by "
                   "multiple importance sampling (half the rays each); off: the lobe alone; "
                   "overrides the scene's render.glossy_mis")
      ->check(CLI::IsMember({"on", "off"}));
  render
      ->add_option("--target-error", args.target_error,
                   fmt::format("auto methods: the relMSE to sample to, the image's mean or "
                               "each pixel's (--target-scope) (default {:g}); overrides the "
                               "scene's render.target_error",
                               kDefaultTargetError))
      ->type_name("RELMSE");
  AddTargetScopeOption(render, args.sampling);
  render
      ->add_option("--time-budget", args.time_budget,
                   "auto pixel methods: render in progressive passes until this many seconds "
                   "are up (a pass starts only if it is predicted to fit); without "
                   "--target-error the passes go on until the time or every pixel's maximum "
                   "is reached. The image is always the last finished pass's")
      ->type_name("SECONDS");
  for (Effect e : kAllEffects) {
    EffectFlags& flags = args.effects[static_cast<int>(e)];
    const EffectFlagNames names = kFlagNames[static_cast<int>(e)];
    const std::string group = fmt::format("Effect: {}", EffectName(e));
    std::vector<std::string> methods;
    for (std::string_view m : MethodNames(e)) methods.emplace_back(m);
    render
        ->add_option(names.method, flags.method,
                     fmt::format("{} method: {}", EffectName(e), fmt::join(methods, "|")))
        ->check(CLI::IsMember(methods))
        ->group(group);
    const bool has_sqm = e == Effect::kAa || e == Effect::kShadows;
    render
        ->add_option(fmt::format("{}-rays", names.prefix), flags.rays,
                     has_sqm ? "Rays per point: N for uniform methods, the maximum for adaptive "
                               "ones (SQM: see the depth)"
                             : "Rays per point: N for uniform methods, the maximum for adaptive "
                               "ones")
        ->group(group);
    if (e == Effect::kDof) continue;
    render
        ->add_option(fmt::format("{}-eps", names.prefix), flags.eps,
                     "Adaptive threshold: max channel difference in linear RGB")
        ->group(group);
    if (has_sqm) {
      render
          ->add_option(fmt::format("{}-sqm-depth", names.prefix), flags.sqm_depth,
                       "SQM: quadrant recursion levels below the first 4 samples")
          ->group(group);
      render
          ->add_option(fmt::format("{}-sqm-reuse", names.prefix), flags.sqm_reuse,
                       "SQM: keep parent samples (true) or discard them as the paper (false)")
          ->group(group);
    }
  }
}

void Warn(const std::string& message) { fmt::print(stderr, "adaptrace: warning: {}\n", message); }

// --time-budget stops the auto pixel passes: it needs one, a finite number of seconds > 0,
// and one process (ranks would disagree on when the time is up). Without --target-error the
// passes sample on until the time (or the maximum) is reached.
void CheckTimeBudget(double budget, const RenderArguments& args, RenderSettings& settings) {
  const std::string where = fmt::format("--time-budget {}", budget);
  if (!(budget > 0) || !std::isfinite(budget))
    throw InputError(where + ": the time budget must be a finite number of seconds > 0");
  if (!UsesPixelAuto(settings))
    throw InputError(where +
                     ": a time budget stops the passes of --aa, --motion or --dof auto; use "
                     "one of them (e.g. --aa auto)");
  if (distributed::Processes() > 1)
    throw InputError(where +
                     ": not available under MPI yet (the processes would disagree on "
                     "when the time is up)");
  if (!args.target_error) settings.target_error = kUnreachableTargetError;
}

// Warnings about settings that run but waste the time they take.
void WarnAboutSettings(const RenderArguments& args, const SceneDescription& description) {
  const EffectSettings& dof = description.render.dof;
  if (dof.method != Method::kBaseline && description.camera.aperture_radius == 0)
    Warn(fmt::format(
        "--dof {} with the camera's aperture 0 ({}): a pinhole has no depth of field, so the {} "
        "lens rays per pixel all see the same; set the camera's \"aperture\" (a lens radius, "
        "e.g. 0.05) or use --dof none",
        MethodName(Effect::kDof, dof.method), description.name, dof.rays));
  if (args.target_error && !UsesPixelAuto(description.render) &&
      !UsesNestedAuto(description.render))
    Warn(fmt::format("--target-error {} with no auto method: only the auto methods use it",
                     *args.target_error));
}

std::vector<OutputFile> Outputs(const RenderArguments& args,
                                const std::vector<HeatmapFile>& heatmaps) {
  std::vector<OutputFile> outputs;
  if (!args.png.empty()) outputs.push_back({"-o", args.png});
  if (!args.exr.empty()) outputs.push_back({"--exr", args.exr});
  if (!args.stats.empty()) outputs.push_back({"--stats", args.stats});
  for (const HeatmapFile& file : heatmaps) outputs.push_back({"--heatmap", file.path});
  return outputs;
}

// Writes the planned heatmaps; returns "FILE (what its colours mean)" for each.
std::vector<std::string> WriteHeatmaps(const std::vector<HeatmapFile>& files, HeatmapScale scale,
                                       const RenderOptions& options, const RenderResult& result) {
  std::vector<std::string> written;
  for (const HeatmapFile& file : files) {
    const ReadableHeatmap map =
        file.error    ? ReadableErrorHeatmap(result.film)
        : file.effect ? ReadableEffectHeatmap(result.film, *file.effect, scale, file.overlay)
                      : ReadableCombinedHeatmap(result.film, options.settings, scale);
    WritePng(file.path, map.image);
    written.push_back(fmt::format("{} ({} {})", file.path, map.range.Describe(),
                                  file.error    ? "digits, -log10 of the estimated relMSE"
                                  : file.effect ? "rays per point"
                                                : "rays per pixel"));
  }
  return written;
}

void RunRender(const RenderArguments& args) {
  const uint64_t seed = ParseSeed(args.seed);
  if (!args.memory_limit.empty()) {
    const std::optional<uint64_t> limit = ParseByteCount(args.memory_limit);
    if (!limit)
      throw InputError(
          fmt::format("--memory-limit {}: expected a byte count such as 8G, 512M or 1000000",
                      args.memory_limit));
    SetMemoryLimit(limit);
  }
  CheckSizeFlag("--width", args.width);
  CheckSizeFlag("--height", args.height);
  const HeatmapScale heatmap_scale = *ParseHeatmapScale(args.heatmap_scale);  // CLI11 checked it

  SceneDescription description = [&] {
    const LoadingGuard loading;
    const StatusLine status("adaptrace: loading " + args.scene, !args.quiet);
    return LoadSceneSource(args.scene, args.camera);
  }();
  if (args.width) description.image.width = *args.width;
  if (args.height) description.image.height = *args.height;
  // A camera the glTF import placed is placed again for the image's own proportions.
  if (description.auto_framed && (args.width || args.height))
    FrameBounds(SceneBounds(description), description.image.width, description.image.height,
                description.camera);
  ApplyEffectFlags(args, description.render);
  if (args.time_budget) CheckTimeBudget(*args.time_budget, args, description.render);
  CheckImageSize(description.image.width, description.image.height,
                 args.width || args.height ? "--width/--height" : description.name);
  CheckMemory(
      EstimateRender(
          description, description.render,
          {.png = !args.png.empty(), .exr = !args.exr.empty(), .heatmaps = !args.heatmap.empty()}),
      description.name);
  const Bounds bounds = SceneBounds(description);
  if (args.frame)
    FrameBounds(bounds, description.image.width, description.image.height, description.camera);

  // Refuse unwritable or clashing outputs before spending minutes on the render.
  if (!args.heatmap_effect.empty()) {
    if (args.heatmap.empty()) throw InputError("--heatmap-effect needs --heatmap FILE to write to");
    const Effect chosen = *FindEffect(args.heatmap_effect);
    if (description.render[chosen].method == Method::kBaseline)
      throw InputError(fmt::format("--heatmap-effect {}: that effect is off in this render",
                                   args.heatmap_effect));
  }
  const std::vector<HeatmapFile> heatmap_files =
      PlanHeatmaps(args.heatmap, args.heatmap_effect, description.render);
  const std::vector<OutputFile> outputs = Outputs(args, heatmap_files);
  CheckDistinctOutputs(outputs);
  // Under MPI only the root writes.
  if (distributed::IsRoot())
    for (const OutputFile& output : outputs) CheckWritable(output.path);
  WarnAboutSettings(args, description);
  const int threads = ThreadsToUse(args.threads);

  const std::atomic<bool>& interrupted = InstallInterruptHandlers();
  const Scene scene = [&] {  // the acceleration structure: seconds for a big mesh
    const LoadingGuard loading;
    const StatusLine status("adaptrace: building the acceleration structure", !args.quiet);
    return Scene(std::move(description));
  }();
  if (interrupted) throw Interrupted("adaptrace: interrupted before rendering; nothing written");
  // Under MPI: every rank got this far (or the root reports the first one's error).
  distributed::AgreeToStart();
  const std::unique_ptr<TileExchange> exchange =
      distributed::MakeTileExchange(&interrupted, threads);
  RenderOptions options;
  options.settings = scene.description().render;
  options.threads = threads;
  options.seed = seed;
  options.tile_size = args.tile_size;
  options.show_progress = !args.quiet;
  options.cancel = exchange ? exchange->cancel() : &interrupted;
  options.exchange = exchange.get();
  if (args.time_budget) options.time_budget_s = *args.time_budget;
  const RenderResult result = Render(scene, options);
  if (!distributed::IsRoot()) return;  // the root has the image

  const Image image = result.film.ToImage();
  if (!args.png.empty()) WritePng(args.png, image);
  if (!args.exr.empty()) WriteExr(args.exr, image);
  const std::vector<std::string> heatmaps =
      WriteHeatmaps(heatmap_files, heatmap_scale, options, result);
  if (!args.stats.empty()) {
    nlohmann::json stats = RenderStatsJson(scene.description(), options, result);
    stats["processes"] = distributed::Processes();
    stats["tiles_per_process"] = result.tiles_per_process;
    if (exchange) {  // what the root received (docs/distributed.md)
      const distributed::GatherStats gathered = distributed::Gathered(exchange.get());
      stats["gather"] = {{"messages", gathered.messages},
                         {"bytes", gathered.bytes},
                         {"seconds", gathered.seconds}};
    }
    if (!bounds.Empty())
      stats["bounds"] = {{"min", {bounds.min.x, bounds.min.y, bounds.min.z}},
                         {"max", {bounds.max.x, bounds.max.y, bounds.max.z}}};
    WriteFileAtomically(args.stats, stats.dump(2) + "\n");
  }

  if (result.cancelled) {
    const size_t total = static_cast<size_t>(result.film.width()) * result.film.height();
    std::vector<std::string> written;
    for (const OutputFile& output : outputs) written.push_back(output.path);
    throw Interrupted(
        fmt::format("adaptrace: interrupted: {} of {} pixels rendered (the rest black); wrote {}",
                    result.pixels_done, total, fmt::join(written, ", ")));
  }
  if (!args.quiet) {
    std::string summary = RenderSummary(options, result);
    if (distributed::Processes() > 1)  // "... on 4 threads in 2 processes: ..."
      summary.insert(std::min(summary.find(':'), summary.size()),
                     fmt::format(" in {} processes", distributed::Processes()));
    fmt::print(stderr, "adaptrace: {}\n", summary);
    fmt::print(stderr, "  bounds  {}\n", FormatBounds(bounds));
    for (const std::string& note : scene.description().import_notes)
      fmt::print(stderr, "  import  {}\n", note);
    if (args.frame) {
      const CameraDescription& c = scene.description().camera;
      fmt::print(stderr,
                 "  framed  eye [{:.4g}, {:.4g}, {:.4g}], target [{:.4g}, {:.4g}, {:.4g}]\n",
                 c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z);
    }
    for (const std::string& path : {args.png, args.exr, args.stats})
      if (!path.empty()) cli::ReportWritten(path);
    for (const std::string& heatmap : heatmaps) cli::ReportWritten(heatmap);
  }
}

}  // namespace

Command AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* render = app.add_subcommand("render", "Render a scene file or a built-in scene");
  render->footer(
      "Examples:\n"
      "  adaptrace render                           built-in default scene -> render.png\n"
      "  adaptrace render builtin:default --width 1280 --height 960 -o big.png\n"
      "  adaptrace render scene.json -o out.png --exr out.exr --stats stats.json\n"
      "  adaptrace render scene.json --threads 1 --seed 7\n"
      "  adaptrace render --aa stratified --aa-rays 16 --shadows uniform --shadow-rays 64\n"
      "  adaptrace render --aa tum --aa-eps 0.05 --shadows tpm --shadow-rays 256\n"
      "  adaptrace render --aa tum --heatmap heat.png      heat-aa.png, heat-combined.png, ...\n"
      "  adaptrace render --aa auto --target-error 1e-4    sample each pixel to relMSE 1e-4\n"
      "  adaptrace render mesh-scene.json --frame          camera moved to see the whole scene\n"
      "  adaptrace render model.glb --camera Main      a glTF scene with its camera named Main\n"
      "SCENE is a scene file (see docs/scene-format.md), a glTF 2.0 file (.gltf, .glb) or\n"
      "builtin:NAME (adaptrace scene list).");
  render->add_option("scene", args->scene, "Scene file or builtin:NAME")->capture_default_str();
  render->add_option("-o,--output", args->png, "PNG output (8-bit sRGB); empty to skip")
      ->capture_default_str();
  render->add_option("--exr", args->exr, "Also write linear float OpenEXR with ray-count layers");
  render->add_option("--width", args->width, "Image width in pixels (overrides the scene)");
  render->add_option("--height", args->height, "Image height in pixels (overrides the scene)");
  render->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddSeedOption(render, args->seed, "Random seed (same seed, same image)");
  render
      ->add_option("--memory-limit", args->memory_limit,
                   "Memory budget, e.g. 8G (default: half of MemAvailable, or "
                   "ADAPTRACE_MEMORY_LIMIT)")
      ->type_name("SIZE");
  render->add_option("--camera", args->camera,
                     "A glTF scene's camera by name (default: its first camera)");
  render->add_flag("--frame", args->frame,
                   "Move the camera (same direction) so the scene's bounds fill the view");
  render->add_option("--tile-size", args->tile_size, "Tile side in pixels")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  render->add_option("--stats", args->stats, "Write render statistics as JSON");
  render->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary");
  render->add_option("--heatmap", args->heatmap,
                     "Write where the rays went: FILE-<effect>.png, FILE-<effect>-overlay.png "
                     "per effect that is on, and FILE-combined.png");
  std::vector<std::string> effect_names;
  for (Effect e : kAllEffects) effect_names.emplace_back(EffectName(e));
  render
      ->add_option("--heatmap-effect", args->heatmap_effect,
                   "Only this effect's heatmap, as FILE.png and FILE-overlay.png")
      ->check(CLI::IsMember(effect_names));
  render
      ->add_option("--heatmap-scale", args->heatmap_scale,
                   "Heatmap colours over the counts' own range: linear, log, or auto (log when "
                   "the counts span 10x or more)")
      ->check(CLI::IsMember({"linear", "log", "auto"}))
      ->capture_default_str();
  AddEffectOptions(render, *args);
  return {render, [args] { RunRender(*args); }};
}

}  // namespace adaptrace::cli
