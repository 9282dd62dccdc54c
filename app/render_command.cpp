// adaptrace render [SCENE] [-o out.png] [--exr out.exr] [--width W] [--height H]
//                  [--threads N] [--seed S] [--stats F]

#include <adaptrace/render/film.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/report/heatmaps.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/memory_budget.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "interrupts.h"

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
  std::optional<int> width, height;
  int threads = 0;
  uint64_t seed = 0;
  int tile_size = 16;
  bool quiet = false;
  std::array<EffectFlags, kEffectCount> effects;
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
    render
        ->add_option(
            fmt::format("{}-rays", names.prefix), flags.rays,
            "Rays per point: N for uniform methods, the maximum for adaptive ones (SQM: see "
            "the depth)")
        ->group(group);
    if (e == Effect::kDof) continue;
    render
        ->add_option(fmt::format("{}-eps", names.prefix), flags.eps,
                     "Adaptive threshold: max channel difference in linear RGB")
        ->group(group);
    if (e == Effect::kAa || e == Effect::kShadows) {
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

// "out.png" + "-aa" -> "out-aa.png"
std::string WithSuffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

// --heatmap FILE: for each effect that is on, FILE-<effect>.png and FILE-<effect>-overlay.png,
// plus FILE-combined.png; with --heatmap-effect E, just FILE.png and FILE-overlay.png for E.
std::vector<std::string> WriteHeatmaps(const RenderArguments& args, const RenderOptions& options,
                                       const RenderResult& result) {
  std::vector<std::string> written;
  const auto write = [&](const std::string& path, const Image& image) {
    WritePng(path, image);
    written.push_back(path);
  };
  for (Effect e : kAllEffects) {
    if (!args.heatmap_effect.empty() && EffectName(e) != args.heatmap_effect) continue;
    if (!result.film.tracks(e)) {
      if (!args.heatmap_effect.empty())
        throw InputError(fmt::format("--heatmap-effect {}: that effect is off in this render",
                                     args.heatmap_effect));
      continue;
    }
    const std::string base = args.heatmap_effect.empty()
                                 ? WithSuffix(args.heatmap, fmt::format("-{}", EffectName(e)))
                                 : args.heatmap;
    write(base, EffectHeatmap(result.film, e, options.settings[e]));
    write(WithSuffix(base, "-overlay"), EffectHeatmapOverlay(result.film, e, options.settings[e]));
  }
  if (args.heatmap_effect.empty())
    write(WithSuffix(args.heatmap, "-combined"), CombinedHeatmap(result.film, options.settings));
  return written;
}

void RunRender(const RenderArguments& args) {
  SceneDescription description = LoadSceneSource(args.scene);
  if (args.width) description.image.width = *args.width;
  if (args.height) description.image.height = *args.height;
  ApplyEffectFlags(args, description.render);
  CheckImageSize(description.image.width, description.image.height, description.name);
  CheckMemory(
      EstimateRender(
          description, description.render,
          {.png = !args.png.empty(), .exr = !args.exr.empty(), .heatmaps = !args.heatmap.empty()}),
      description.name);

  // Refuse unwritable outputs before spending minutes on the render.
  if (!args.png.empty()) CheckWritable(args.png);
  if (!args.exr.empty()) CheckWritable(args.exr);
  if (!args.stats.empty()) CheckWritable(args.stats);
  if (!args.heatmap.empty()) CheckWritable(args.heatmap);
  if (!args.heatmap_effect.empty()) {
    if (args.heatmap.empty()) throw InputError("--heatmap-effect needs --heatmap FILE to write to");
    const Effect chosen = *FindEffect(args.heatmap_effect);
    if (description.render[chosen].method == Method::kBaseline)
      throw InputError(fmt::format("--heatmap-effect {}: that effect is off in this render",
                                   args.heatmap_effect));
  }

  const std::atomic<bool>& interrupted = InstallInterruptHandlers();
  const Scene scene(std::move(description));
  if (interrupted) throw Interrupted("adaptrace: interrupted before rendering; nothing written");
  RenderOptions options;
  options.settings = scene.description().render;
  options.threads = args.threads;
  options.seed = args.seed;
  options.tile_size = args.tile_size;
  options.show_progress = !args.quiet;
  options.cancel = &interrupted;
  const RenderResult result = Render(scene, options);

  const Image image = result.film.ToImage();
  if (!args.png.empty()) WritePng(args.png, image);
  if (!args.exr.empty()) WriteExr(args.exr, image);
  std::vector<std::string> heatmaps;
  if (!args.heatmap.empty()) heatmaps = WriteHeatmaps(args, options, result);
  if (!args.stats.empty())
    WriteFileAtomically(args.stats,
                        RenderStatsJson(scene.description(), options, result).dump(2) + "\n");

  if (result.cancelled) {
    const size_t total = static_cast<size_t>(result.film.width()) * result.film.height();
    std::vector<std::string> written;
    for (const std::string& path : {args.png, args.exr, args.stats})
      if (!path.empty()) written.push_back(path);
    written.insert(written.end(), heatmaps.begin(), heatmaps.end());
    throw Interrupted(
        fmt::format("adaptrace: interrupted: {} of {} pixels rendered (the rest black); wrote {}",
                    result.pixels_done, total, fmt::join(written, ", ")));
  }
  if (!args.quiet) {
    fmt::print(stderr, "adaptrace: {}\n", RenderSummary(options, result));
    for (const std::string& path : {args.png, args.exr, args.stats})
      if (!path.empty()) fmt::print("adaptrace: wrote {}\n", path);
    for (const std::string& path : heatmaps) fmt::print("adaptrace: wrote {}\n", path);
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
      "SCENE is a scene file (see docs/scene-format.md) or builtin:NAME (adaptrace scene list).");
  render->add_option("scene", args->scene, "Scene file or builtin:NAME")->capture_default_str();
  render->add_option("-o,--output", args->png, "PNG output (8-bit sRGB); empty to skip")
      ->capture_default_str();
  render->add_option("--exr", args->exr, "Also write linear float OpenEXR with ray-count layers");
  render->add_option("--width", args->width, "Image width in pixels (overrides the scene)");
  render->add_option("--height", args->height, "Image height in pixels (overrides the scene)");
  render->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  render->add_option("--seed", args->seed, "Random seed: same seed, same image")
      ->capture_default_str();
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
  AddEffectOptions(render, *args);
  return {render, [args] { RunRender(*args); }};
}

}  // namespace adaptrace::cli
