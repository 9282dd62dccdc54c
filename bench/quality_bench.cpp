// Speed and quality of each method of an effect against its uniform 256-ray method, on
// the built-in scenes of the paper's figures: wall time, rays, Mrays/s and error (relMSE,
// PSNR) against a converged reference (cached on disk and reused).
//
//   build/adaptrace_quality_bench [--figures fig3,fig5,fig7,fig8] [--width 320 --height 240]
//                                 [--reference-rays 4096] [--threads 0] [--cache DIR]

#include <adaptrace/render/scene.h>
#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>

namespace adaptrace {
namespace {

struct FigureBench {
  std::string scene;
  Effect effect;
};

const FigureBench kBenches[] = {{"fig3", Effect::kAa},
                                {"fig5", Effect::kShadows},
                                {"fig7", Effect::kGlossy},
                                {"fig8", Effect::kMotion}};

std::vector<MethodRun> RunsFor(const RenderSettings& base, Effect effect, int max_rays) {
  std::vector<MethodRun> runs;
  for (std::string_view name : MethodNames(effect)) {
    const Method method = *ParseMethod(effect, name);
    if (method == Method::kStratified || method == Method::kJittered) continue;
    RenderSettings settings = base;
    settings[effect].method = method;
    settings[effect].rays = max_rays;
    // The scene's own eps for its effect is the paper's; keep it.
    runs.push_back(
        {fmt::format("{} {}", name, method == Method::kBaseline ? 1 : max_rays), settings});
  }
  return runs;
}

int Main(int argc, char** argv) {
  CLI::App app{"adaptrace quality benchmark: every method vs uniform 256 on the figure scenes"};
  std::vector<std::string> figures = {"fig3", "fig5", "fig7", "fig8"};
  int width = 320, height = 240, reference_rays = 4096, threads = 0, max_rays = 256;
  std::string cache = "build/reference-cache";
  app.add_option("--figures", figures, "Figure scenes to run")->delimiter(',');
  app.add_option("--width", width);
  app.add_option("--height", height);
  app.add_option("--reference-rays", reference_rays, "Rays of the converged reference");
  app.add_option("--max-rays", max_rays, "N of uniform, the maximum of adaptive methods");
  app.add_option("--threads", threads);
  app.add_option("--cache", cache, "Folder for cached references");
  CLI11_PARSE(app, argc, argv);

  for (const FigureBench& bench : kBenches) {
    if (std::find(figures.begin(), figures.end(), bench.scene) == figures.end()) continue;
    SceneDescription description = MakeBuiltinScene(bench.scene);
    description.image = {width, height};
    const Scene scene(description);
    RenderOptions options;
    options.settings = description.render;
    options.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    bool rendered = false;
    const Image reference =
        ReferenceImage(scene, bench.effect, {reference_rays, cache}, options, &rendered);
    const double reference_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print("\n{} ({}), {}x{}, reference: {} {} rays ({}, {:.1f} s)\n", bench.scene,
               EffectName(bench.effect), width, height,
               bench.effect == Effect::kAa ? "stratified" : "uniform", reference_rays,
               rendered ? "rendered" : "cached", reference_seconds);
    const std::vector<MethodResult> results = CompareMethods(
        scene, RunsFor(description.render, bench.effect, max_rays), reference, options);
    double uniform_seconds = 0;
    for (const MethodResult& r : results)
      if (r.run.settings[bench.effect].method == Method::kUniform) uniform_seconds = r.seconds;
    // "effect s": thread time inside the effect's estimator, per thread (the stats' time_s).
    fmt::print("{:<14} {:>9} {:>9} {:>8} {:>12} {:>9} {:>9} {:>10} {:>8} {:>8}\n", "method",
               "time s", "effect s", "speedup", "rays", "rays/px", "Mrays/s", "relMSE", "PSNR",
               "refined");
    for (const MethodResult& r : results) {
      const auto& effect = r.counts.effect(bench.effect);
      const double effect_seconds = r.effect_seconds.TotalPerThread(bench.effect, r.threads);
      fmt::print(
          "{:<14} {:>9.3f} {:>9.3f} {:>8.2f} {:>12} {:>9.1f} {:>9.2f} {:>10.2e} {:>8.2f} "
          "{:>7.1f}%\n",
          r.run.label, r.seconds, effect_seconds, uniform_seconds / r.seconds,
          r.counts.rays.total(), r.rays_per_pixel, r.counts.rays.total() / r.seconds / 1e6,
          r.errors.rel_mse, r.errors.psnr,
          effect.points ? 100.0 * effect.refined / effect.points : 0.0);
    }
  }
  return 0;
}

}  // namespace
}  // namespace adaptrace

int main(int argc, char** argv) { return adaptrace::Main(argc, argv); }
