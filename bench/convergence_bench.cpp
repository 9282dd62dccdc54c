// How fast each sampler makes the uniform methods converge: relMSE against N for every
// sampler and light-sampling / glossy-MIS mode, the fitted slope, and the time each needs
// to reach relMSE 1e-4, 1e-5 and 1e-6 (issue 19). All runs of a scene are measured in one
// process against one converged reference (cached on disk and reused).
//
//   build/adaptrace_convergence_bench [--scenes fig3,fig5,fig7,fig8,glint] [--rays 4,16,...]
//                                     [--width 160 --height 120] [--reference-rays 4096]
//                                     [--threads 0] [--cache DIR]
//
// Times are wall seconds of the render alone. A target beyond the largest N is extrapolated
// along the last two points and marked "~"; one that the curve never reaches is "-".
// For glint, the error is also given inside the small light's highlight (where the
// reference differs from the featureless twin's by more than 5%) and on the rest of the
// floor.

#include <adaptrace/render/scene.h>
#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <optional>

namespace adaptrace {
namespace {

struct Mode {
  std::string label;
  SampleSequence sampler;
  LightSampling light_sampling;
  bool glossy_mis;
};

Effect EffectOf(const std::string& scene) {
  if (scene == "fig3") return Effect::kAa;
  if (scene == "fig5") return Effect::kShadows;
  if (scene == "fig8") return Effect::kMotion;
  return Effect::kGlossy;  // fig7, glint
}

// The modes worth comparing for an effect: each sampler, and for shadows and glossy the
// light-sampling or MIS choice too. The first is the old default (independent, area, lobe
// only), the last the new one.
std::vector<Mode> ModesFor(Effect effect) {
  std::vector<SampleSequence> samplers = {SampleSequence::kIndependent};
  for (const char* name : {"stratified", "sobol"})
    if (const auto s = ParseSampler(name)) samplers.push_back(*s);
  std::vector<Mode> modes;
  const auto add = [&](SampleSequence s, LightSampling l, bool mis, const std::string& extra) {
    modes.push_back(
        {fmt::format("{}{}", SamplerName(s), extra.empty() ? "" : " " + extra), s, l, mis});
  };
  for (SampleSequence s : samplers) {
    if (effect == Effect::kShadows) {
      add(s, LightSampling::kArea, false, "area");
      if (s != SampleSequence::kIndependent) add(s, LightSampling::kSolidAngle, false, "solid");
    } else if (effect == Effect::kGlossy) {
      add(s, LightSampling::kArea, false, "lobe");
      if (s != SampleSequence::kIndependent) add(s, LightSampling::kSolidAngle, true, "MIS");
    } else {
      add(s, LightSampling::kSolidAngle, true, "");
    }
  }
  return modes;
}

// relMSE over the pixels where mask(x, y) holds.
template <class Mask>
double MaskedRelativeMse(const Image& image, const Image& reference, const Mask& mask) {
  double sum = 0;
  int64_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (!mask(x, y)) continue;
      const Rgb a = image.at(x, y), r = reference.at(x, y);
      for (float d2r : {(a.x - r.x) * (a.x - r.x) / (r.x * r.x + 0.01f),
                        (a.y - r.y) * (a.y - r.y) / (r.y * r.y + 0.01f),
                        (a.z - r.z) * (a.z - r.z) / (r.z * r.z + 0.01f)})
        sum += d2r;
      n += 3;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// Least-squares slope of log(error) against log(N).
double FittedSlope(const std::vector<int>& rays, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const double x = std::log(rays[i]), y = std::log(errors[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The time at which the (time, error) curve reaches `target`, interpolated in log-log; past
// the last point, extrapolated along the last segment ("~").
std::string TimeTo(const std::vector<double>& seconds, const std::vector<double>& errors,
                   double target) {
  for (size_t i = 0; i < errors.size(); ++i) {
    if (errors[i] > target) continue;
    if (i == 0) return fmt::format("<{:.3g}", seconds[0]);
    const double f = std::log(target / errors[i - 1]) / std::log(errors[i] / errors[i - 1]);
    return fmt::format("{:.3g}", std::exp(std::log(seconds[i - 1]) +
                                          f * std::log(seconds[i] / seconds[i - 1])));
  }
  const size_t k = errors.size() - 1;
  if (k == 0 || !(errors[k] < errors[k - 1])) return "-";
  const double f = std::log(target / errors[k - 1]) / std::log(errors[k] / errors[k - 1]);
  return fmt::format("~{:.3g}",
                     std::exp(std::log(seconds[k - 1]) + f * std::log(seconds[k] / seconds[k - 1])));
}

int Main(int argc, char** argv) {
  CLI::App app{"adaptrace convergence benchmark: relMSE against N for each sampler"};
  std::vector<std::string> scenes = {"fig3", "fig5", "fig7", "fig8", "glint"};
  std::vector<int> rays = {4, 16, 64, 256, 1024};
  int width = 160, height = 120, reference_rays = 4096, threads = 0;
  std::string cache = "build/reference-cache";
  app.add_option("--scenes", scenes, "Built-in scenes")->delimiter(',');
  app.add_option("--rays", rays, "Ray counts per point of the uniform method")->delimiter(',');
  app.add_option("--width", width);
  app.add_option("--height", height);
  app.add_option("--reference-rays", reference_rays, "Rays of the converged reference");
  app.add_option("--threads", threads);
  app.add_option("--cache", cache, "Folder for cached references");
  CLI11_PARSE(app, argc, argv);

  for (const std::string& name : scenes) {
    const Effect effect = EffectOf(name);
    SceneDescription description = MakeBuiltinScene(name);
    description.image = {width, height};
    for (Effect e : kAllEffects) description.render[e].method = Method::kBaseline;
    description.render.sampler = SampleSequence::kSobol;
    description.render.light_sampling = LightSampling::kSolidAngle;
    description.render.glossy_mis = true;
    const Scene scene(description);
    RenderOptions options;
    options.settings = description.render;
    options.threads = threads;
    const Image reference = ReferenceImage(scene, effect, {reference_rays, cache}, options);
    // glint: where the small light's highlight is, from the featureless twin's reference.
    std::optional<Image> featureless;
    if (name == "glint") {
      SceneDescription twin = MakeBuiltinScene(name + "-featureless");
      twin.image = description.image;
      twin.render = description.render;
      featureless = ReferenceImage(Scene(twin), effect, {reference_rays, cache}, options);
    }
    const auto in_highlight = [&](int x, int y) {
      const Rgb a = reference.at(x, y), b = featureless->at(x, y);
      return std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z) >
             0.05f * (b.x + b.y + b.z);
    };
    fmt::print("\n{} ({}), {}x{}, uniform, reference {} rays (sobol, solid angle, MIS)\n", name,
               EffectName(effect), width, height, reference_rays);
    fmt::print("{:<22} {:>6} {:>10} {:>9} {:>11}", "mode", "N", "relMSE", "time s", "rays");
    if (featureless) fmt::print(" {:>11} {:>11}", "highlight", "rest");
    fmt::print("\n");
    struct Curve {
      std::string label;
      std::vector<double> errors, seconds;
    };
    std::vector<Curve> curves;
    for (const Mode& mode : ModesFor(effect)) {
      Curve curve{mode.label, {}, {}};
      for (int n : rays) {
        RenderSettings settings = description.render;
        settings.sampler = mode.sampler;
        settings.light_sampling = mode.light_sampling;
        settings.glossy_mis = mode.glossy_mis;
        settings[effect] = {Method::kUniform, n};
        const std::vector<MethodResult> results =
            CompareMethods(scene, {{mode.label, settings}}, reference, options);
        const MethodResult& r = results.front();
        curve.errors.push_back(r.errors.rel_mse);
        curve.seconds.push_back(r.seconds);
        fmt::print("{:<22} {:>6} {:>10.3e} {:>9.3f} {:>11}", mode.label, n, r.errors.rel_mse,
                   r.seconds, r.counts.rays.total());
        if (featureless) {
          const auto rest = [&](int x, int y) { return !in_highlight(x, y); };
          fmt::print(" {:>11.3e} {:>11.3e}", MaskedRelativeMse(r.image, reference, in_highlight),
                     MaskedRelativeMse(r.image, reference, rest));
        }
        fmt::print("\n");
      }
      curves.push_back(std::move(curve));
    }
    fmt::print("{:<22} {:>7} {:>10} {:>10} {:>10}\n", "mode", "slope", "t(1e-4)", "t(1e-5)",
               "t(1e-6)");
    for (const Curve& c : curves)
      fmt::print("{:<22} {:>7.2f} {:>10} {:>10} {:>10}\n", c.label, FittedSlope(rays, c.errors),
                 TimeTo(c.seconds, c.errors, 1e-4), TimeTo(c.seconds, c.errors, 1e-5),
                 TimeTo(c.seconds, c.errors, 1e-6));
  }
  return 0;
}

}  // namespace
}  // namespace adaptrace

int main(int argc, char** argv) { return adaptrace::Main(argc, argv); }
