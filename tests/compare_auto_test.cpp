// `compare` and `figures` with auto runs, target-error sweeps, the uniform curve's
// equal-error speedups in the JSON, CSV and page, and the sampling flags they share with
// `render`: planned right, written right, bad values refused with nothing written.

#include <adaptrace/report/captions.h>
#include <adaptrace/report/compare_plan.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

CompareRequest Request(Effect effect, std::vector<std::string> methods,
                       std::vector<float> target_errors, std::vector<float> eps = {}) {
  CompareRequest request;
  request.effects = {effect};
  request.methods = std::move(methods);
  request.eps = std::move(eps);
  request.target_errors = std::move(target_errors);
  return request;
}

TEST(CompareAutoPlan, TargetErrorsSweepAutoAsEpsSweepsTheAdaptiveMethods) {
  RenderSettings scene;
  scene.aa = {Method::kTum, 64, 0.05f};
  const ComparePlan plan = PlanComparison(scene, Request(Effect::kAa, {"auto", "tum", "uniform"},
                                                         {1e-5f, 1e-3f, 1e-4f}, {0.05f, 0.01f}));
  ASSERT_EQ(plan.runs.size(), 6u);
  const char* const labels[] = {"uniform 64",        "tum eps 0.01",       "tum eps 0.05",
                                "auto target 1e-05", "auto target 0.0001", "auto target 0.001"};
  for (size_t i = 0; i < plan.runs.size(); ++i) EXPECT_EQ(plan.runs[i].run.label, labels[i]);
  for (size_t i = 3; i < 6; ++i) {
    const PlannedRun& run = plan.runs[i];
    EXPECT_EQ(run.run.settings.aa.method, Method::kAuto);
    EXPECT_EQ(run.run.settings.aa.rays, 64);
    ASSERT_TRUE(run.target_error.has_value());
    EXPECT_EQ(run.run.settings.target_error, *run.target_error);
    EXPECT_FALSE(run.eps.has_value());
    EXPECT_EQ(run.family, "auto");
  }
  EXPECT_EQ(plan.runs[4].caption, "Auto, target relMSE 0.0001");
  EXPECT_EQ(plan.runs[4].file_stem, "e-auto-target-0.0001");
  // The paper's runs keep the scene's target error.
  EXPECT_EQ(plan.runs[1].run.settings.target_error, scene.target_error);
  // A combination's captions say it as the paper's words do.
  EXPECT_EQ(EffectMethodPhrase(Effect::kAa, Method::kAuto), "auto antialiasing");
  EXPECT_EQ(MethodCaption(Effect::kMotion, Method::kAuto, 64), "Auto");
}

TEST(CompareAutoPlan, DefaultRunsHaveAutoWhereTheEffectHasIt) {
  for (Effect e : kAllEffects) {
    RenderSettings scene;
    scene[e] = {Method::kUniform, 16, 0.05f};
    const ComparePlan plan = PlanComparison(scene, Request(e, {}, {}));
    const bool has_auto = std::any_of(plan.runs.begin(), plan.runs.end(), [&](const PlannedRun& r) {
      return r.run.settings[e].method == Method::kAuto;
    });
    EXPECT_EQ(has_auto, HasAutoMethod(e)) << EffectName(e);
    if (has_auto) {
      EXPECT_EQ(plan.runs.back().method, "auto") << EffectName(e);
    }
  }
  EXPECT_TRUE(HasAutoMethod(Effect::kAa));
  EXPECT_TRUE(HasAutoMethod(Effect::kMotion));
  // dof auto cannot be combined with the scene's TUM antialiasing: left out of the default
  // runs, refused when asked for by name.
  RenderSettings scene;
  scene.aa = {Method::kTum, 16, 0.05f};
  scene.dof = {Method::kUniform, 8, 0.05f};
  const ComparePlan plan = PlanComparison(scene, Request(Effect::kDof, {}, {}));
  ASSERT_EQ(plan.runs.size(), 2u);
  EXPECT_EQ(plan.runs[1].run.label, "uniform 8");
  EXPECT_THROW(PlanComparison(scene, Request(Effect::kDof, {"auto"}, {})), InputError);
}

std::string PlanError(const RenderSettings& scene, const CompareRequest& request) {
  try {
    PlanComparison(scene, request);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CompareAutoPlan, BadTargetErrorsAreRefusedNamingTheFlag) {
  RenderSettings scene;
  scene.aa = {Method::kTum, 16, 0.05f};
  EXPECT_NE(
      PlanError(scene, Request(Effect::kAa, {}, {0}))
          .find("--target-error: a target error (a relMSE such as 1e-4) must be a number > 0"),
      std::string::npos);
  EXPECT_NE(PlanError(scene, Request(Effect::kAa, {}, {-1e-3f})).find("--target-error"),
            std::string::npos);
  EXPECT_NE(PlanError(scene, Request(Effect::kAa, {}, {1e-3f, 1e-3f})).find("listed twice"),
            std::string::npos);
  EXPECT_NE(PlanError(scene, Request(Effect::kAa, {"none", "uniform"}, {1e-3f}))
                .find("--target-error: none of the methods (none, uniform) is auto"),
            std::string::npos);
  for (Effect e : kAllEffects)
    if (!HasAutoMethod(e)) {
      RenderSettings other;
      other[e] = {Method::kUniform, 16, 0.05f};
      EXPECT_NE(PlanError(other, Request(e, {}, {1e-3f})).find("has no auto method"),
                std::string::npos)
          << EffectName(e);
    }
  CompareRequest combination;
  combination.effects = {Effect::kAa, Effect::kGlossy};
  combination.target_errors = {1e-3f};
  EXPECT_NE(PlanError(scene, combination).find("--target-error: a combination"), std::string::npos);
}

// Every new key of a run, after the older ones.
const char* const kEqualErrorKeys[] = {
    "target_error",     "estimated_relmse",    "equal_error",          "equal_error_time_s",
    "equal_error_rays", "equal_error_speedup", "equal_error_ray_ratio"};

TEST(CompareAutoCli, TinyCompareWithAutoATargetSweepAndTheUniformCurve) {
  const auto folder = FreshFolder("compare_auto_tiny");
  const auto out = folder / "report", cache = folder / "cache";
  const auto run = RunCli(
      "compare builtin:fig3 --effect aa --methods uniform,tum,auto --target-error 1e-2,1e-3 "
      "--width 24 --height 16 --max 16 --reference-rays 32 --threads 2 --out '" +
          out.string() + "' --cache '" + cache.string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // 4 runs, then stratified at 1, 2, 4, 8, 16 (no run is stratified: none reused).
  EXPECT_NE(run.err.find("[10/10] curve stratified 16"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("equal-error speedup (eq): against aa stratified"), std::string::npos)
      << run.out;

  const auto json = nlohmann::json::parse(ReadText(out / "results.json"));
  const auto& curve = json["uniform_curve"];
  ASSERT_TRUE(curve.is_object());
  EXPECT_EQ(curve["method"], "stratified");
  ASSERT_EQ(curve["points"].size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(curve["points"][i]["rays_per_point"], 1 << i);
    EXPECT_GT(curve["points"][i]["time_s"].get<double>(), 0);
    EXPECT_GT(curve["points"][i]["relmse"].get<double>(), 0);
  }
  // More rays, less error, along the curve's ends.
  EXPECT_LT(curve["points"][4]["relmse"].get<double>(), curve["points"][0]["relmse"].get<double>());

  const auto& runs = json["runs"];
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[2]["label"], "auto target 0.001");
  EXPECT_EQ(runs[3]["label"], "auto target 0.01");
  EXPECT_NEAR(runs[2]["target_error"].get<double>(), 1e-3, 1e-12);
  EXPECT_TRUE(runs[0]["target_error"].is_null());
  EXPECT_TRUE(runs[0]["estimated_relmse"].is_null());
  EXPECT_GT(runs[2]["estimated_relmse"].get<double>(), 0);
  for (const auto& r : runs) {
    for (const char* key : kEqualErrorKeys) EXPECT_TRUE(r.contains(key)) << key;
    const std::string kind = r["equal_error"].get<std::string>();
    EXPECT_TRUE(kind == "interpolated" || kind == "extrapolated" || kind == "beyond the curve")
        << kind;
    if (kind == "beyond the curve") continue;
    EXPECT_NEAR(r["equal_error_speedup"].get<double>(),
                r["equal_error_time_s"].get<double>() / r["time_s"].get<double>(), 1e-9);
    EXPECT_NEAR(r["equal_error_ray_ratio"].get<double>(),
                r["equal_error_rays"].get<double>() / r["rays"].get<double>(), 1e-9);
    // Within the curve's rays, or off it and said so.
    const double eq_rays = r["equal_error_rays"].get<double>();
    const bool inside = eq_rays >= curve["points"][0]["rays"].get<double>() * (1 - 1e-9) &&
                        eq_rays <= curve["points"][4]["rays"].get<double>() * (1 + 1e-9);
    EXPECT_EQ(inside, kind == "interpolated") << r["label"] << " " << eq_rays;
  }

  // The CSV: the older columns first (as before), the new ones after "heatmap".
  const std::string csv = ReadText(out / "results.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("letter,label,caption,method,eps,max_rays,settings,time_s,", 0), 0u)
      << header;
  EXPECT_NE(header.find(",image,heatmap,target_error,estimated_relmse,equal_error,"
                        "equal_error_time_s,equal_error_rays,equal_error_speedup,"
                        "equal_error_ray_ratio"),
            std::string::npos)
      << header;

  // The page: the columns beside the speedup, the curve dashed in both plots.
  const std::string html = ReadText(out / "index.html");
  EXPECT_NE(html.find("<th data-key=\"equal_error_speedup\""), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"equal_error_ray_ratio\""), std::string::npos);
  EXPECT_NE(html.find("id=\"equal-error-note\""), std::string::npos);
  size_t curves = 0;
  for (size_t at = html.find("data-family=\"stratified curve\""); at != std::string::npos;
       at = html.find("data-family=\"stratified curve\"", at + 1))
    ++curves;
  EXPECT_EQ(curves, 2u);
  EXPECT_NE(html.find("stroke-dasharray"), std::string::npos);
}

TEST(CompareAutoCli, SamplingFlagsReachTheRunsAndTheCacheKey) {
  const auto folder = FreshFolder("compare_auto_sampling");
  const auto out = folder / "report", cache = folder / "cache";
  const std::string common =
      "compare builtin:fig5 --effect shadows --methods uniform --width 12 --height 8 --max 4 "
      "--reference-rays 8 --threads 2 -q --no-uniform-curve --out '" +
      out.string() + "' --cache '" + cache.string() + "'";
  const auto first = RunCli(common + " --sampler independent --light-sampling area", folder);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto json = nlohmann::json::parse(ReadText(out / "results.json"));
  EXPECT_TRUE(json["uniform_curve"].is_null());
  EXPECT_TRUE(json["runs"][0]["equal_error"].is_null());
  const auto second = RunCli(common + " --sampler sobol --light-sampling area", folder);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const auto third = RunCli(common + " --sampler sobol --light-sampling solid-angle", folder);
  ASSERT_EQ(third.exit_code, 0) << third.err;
  int references = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cache))
    references += entry.path().extension() == ".exr";
  EXPECT_EQ(references, 3) << "each sampling setting has its own cached reference";
  // The same flags again: cached.
  const auto again = RunCli(common + " --sampler sobol --light-sampling solid-angle", folder);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(nlohmann::json::parse(ReadText(out / "results.json"))["reference"]["cached"]);
}

struct BadFlag {
  const char* name;
  const char* arguments;
  const char* expected;
};

class CompareAutoBadFlag : public ::testing::TestWithParam<BadFlag> {};

TEST_P(CompareAutoBadFlag, FailsWithAClearErrorAndWritesNothing) {
  const BadFlag& bad = GetParam();
  const auto folder = FreshFolder(std::string("compare_auto_bad_") + bad.name);
  const auto out = folder / "report", cache = folder / "cache";
  const auto run = RunCli(fmt::format("{} --width 8 --height 6 --out '{}' --cache '{}'",
                                      bad.arguments, out.string(), cache.string()),
                          folder);
  EXPECT_NE(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find(bad.expected), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out / "index.html"));
  EXPECT_FALSE(std::filesystem::exists(cache));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CompareAutoBadFlag,
    ::testing::Values(
        BadFlag{"zero_target", "compare builtin:fig3 --effect aa --target-error 0",
                "--target-error: a target error (a relMSE such as 1e-4) must be a number > 0"},
        BadFlag{"text_target", "compare builtin:fig3 --effect aa --target-error 1e-3,lots",
                "--target-error"},
        BadFlag{"target_without_auto",
                "compare builtin:fig3 --effect aa --methods uniform,tum --target-error 1e-3",
                "--target-error: none of the methods (uniform, tum) is auto"},
        BadFlag{"figures_zero_target", "figures --only fig3 --target-error -1", "--target-error"},
        BadFlag{"sampler", "compare builtin:fig3 --effect aa --sampler halton", "--sampler"},
        BadFlag{"light_sampling", "compare builtin:fig3 --effect aa --light-sampling cosine",
                "--light-sampling"},
        BadFlag{"glossy_mis", "compare builtin:fig7 --effect glossy --glossy-mis maybe",
                "--glossy-mis"},
        BadFlag{"figures_sampler", "figures --only fig3 --sampler halton", "--sampler"},
        BadFlag{"curve_max", "compare builtin:fig3 --effect aa --curve-max 0",
                "--curve-max: must be 1 to 1048576, got 0"},
        BadFlag{"curve_max_and_no_curve",
                "compare builtin:fig3 --effect aa --curve-max 8 --no-uniform-curve",
                "--curve-max and --no-uniform-curve: give one of them"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(FiguresAutoCli, TheGalleryShowsAutoAndTheEqualErrorSpeedup) {
  const auto folder = FreshFolder("figures_auto");
  const auto out = folder / "figures";
  const auto run = RunCli(
      "figures --only fig1 --width 12 --height 8 --reference-rays 8 --target-error 1e-2 "
      "--threads 2 -q --out '" +
          out.string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(ReadText(out / "figures.json"));
  const auto& results = json["figures"][0]["results"];
  // fig1 lists its methods (none, uniform, fum, tum): auto joins them.
  const auto& runs = results["runs"];
  EXPECT_EQ(runs.back()["label"], "auto target 0.01");
  EXPECT_TRUE(results["uniform_curve"].is_object());
  const std::string html = ReadText(out / "index.html");
  EXPECT_NE(html.find("Auto"), std::string::npos);
  EXPECT_NE(html.find("eq. "), std::string::npos);
}

}  // namespace
}  // namespace adaptrace
