// `adaptrace compare` and `adaptrace figures` end to end, and the planning behind them: the
// report's files, its JSON/CSV/HTML agree, the reference is cached and reused, bad names
// fail cleanly with nothing written.

#include <adaptrace/report/assets.h>
#include <adaptrace/report/compare_report.h>
#include <adaptrace/report/figures_gallery.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

const char* const kRunKeys[] = {"label",  "method", "eps",  "time_s", "rays",    "rays_per_pixel",
                                "relmse", "rmse",   "psnr", "ssim",   "speedup", "effect_time_s"};

int Count(const std::string& text, const std::string& part) {
  int count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

int CacheFiles(const std::filesystem::path& cache) {
  int count = 0;
  if (std::filesystem::exists(cache))
    for (const auto& entry : std::filesystem::directory_iterator(cache))
      count += entry.path().extension() == ".exr" ? 1 : 0;
  return count;
}

TEST(CompareCli, TinyCompareWritesAConsistentReportAndReusesTheReference) {
  const auto folder = FreshFolder("compare_tiny");
  const auto out = folder / "report", cache = folder / "cache";
  const std::string arguments =
      "compare builtin:fig5 --effect shadows --width 32 --height 24 --methods hard,uniform,tpm "
      "--max 16 --eps 0.01,0.05 --reference-rays 64 --threads 2 --out '" +
      out.string() + "' --cache '" + cache.string() + "'";
  const auto first = RunCli(arguments, folder);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("reference: rendered"), std::string::npos) << first.out;
  // 4 runs, then the uniform curve at 1, 2, 4, 8 (16 is the uniform 16 run, reused).
  EXPECT_NE(first.err.find("[1/9] reference"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("[5/9] tpm eps 0.05"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("[9/9] curve uniform 8"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("ETA"), std::string::npos) << first.err;

  for (const char* file :
       {"index.html", "results.json", "results.csv", "reference.png", "reference.exr"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  const Image reference = ReadExr(out / "reference.exr");
  EXPECT_EQ(reference.width, 32);
  EXPECT_EQ(reference.height, 24);

  // results.json: one row per run, in caption order, with every documented key.
  const auto json = nlohmann::json::parse(ReadText(out / "results.json"));
  EXPECT_EQ(json["scene"], "builtin:fig5");
  EXPECT_EQ(json["effect"], "shadows");
  EXPECT_EQ(json["layout"], "methods");
  EXPECT_EQ(json["reference"]["rays"], 64);
  EXPECT_EQ(json["reference"]["method"], "uniform");
  EXPECT_FALSE(json["reference"]["cached"].get<bool>());
  const auto& runs = json["runs"];
  ASSERT_EQ(runs.size(), 4u);
  const char* const labels[] = {"hard", "uniform 16", "tpm eps 0.01", "tpm eps 0.05"};
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& run = runs[i];
    for (const char* key : kRunKeys) EXPECT_TRUE(run.contains(key)) << key;
    EXPECT_EQ(run["label"], labels[i]);
    EXPECT_EQ(run["letter"], std::string(1, static_cast<char>('a' + i)));
    EXPECT_GT(run["time_s"].get<double>(), 0);
    // Hard shadows are the effect switched off: not timed.
    EXPECT_EQ(run["effect_time_s"].get<double>() > 0, i > 0) << labels[i];
    EXPECT_LE(run["effect_time_s"].get<double>(), run["time_s"].get<double>() * 1.01);
    EXPECT_GT(run["rays"].get<uint64_t>(), 0u);
    EXPECT_DOUBLE_EQ(run["rays_per_pixel"].get<double>(),
                     run["rays"].get<double>() / (32.0 * 24.0));
    EXPECT_GT(run["relmse"].get<double>(), 0);
    EXPECT_GT(run["rmse"].get<double>(), 0);
    EXPECT_GT(run["psnr"].get<double>(), 10);
    EXPECT_GT(run["ssim"].get<double>(), 0);
    EXPECT_LE(run["ssim"].get<double>(), 1);
    EXPECT_NEAR(run["speedup"].get<double>(),
                runs[1]["time_s"].get<double>() / run["time_s"].get<double>(), 1e-9);
    EXPECT_TRUE(std::filesystem::exists(out / run["image"].get<std::string>()));
    EXPECT_TRUE(std::filesystem::exists(out / run["heatmap"].get<std::string>()));
  }
  EXPECT_EQ(runs[0]["method"], "hard");
  EXPECT_TRUE(runs[0]["eps"].is_null());
  EXPECT_TRUE(runs[1]["eps"].is_null());
  EXPECT_NEAR(runs[2]["eps"].get<double>(), 0.01, 1e-6);
  EXPECT_NEAR(runs[3]["eps"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(runs[1]["speedup"].get<double>(), 1.0);
  EXPECT_EQ(runs[2]["max_rays"], 16);
  // Uniform shadows with 16 rays: 16 shadow rays per lit point, some adaptive ones fewer.
  EXPECT_LT(runs[2]["rays"].get<uint64_t>(), runs[1]["rays"].get<uint64_t>());

  // results.csv: the same rows, the run keys as its header.
  const auto csv = Lines(ReadText(out / "results.csv"));
  ASSERT_EQ(csv.size(), 5u);
  for (const char* key : kRunKeys)
    EXPECT_NE(("," + csv[0] + ",").find(std::string(",") + key + ","), std::string::npos) << key;
  for (size_t i = 0; i < runs.size(); ++i)
    EXPECT_EQ(csv[i + 1].rfind(fmt::format("{},{},", runs[i]["letter"].get<std::string>(),
                                           runs[i]["label"].get<std::string>()),
                               0),
              0u)
        << csv[i + 1];

  // index.html: a row per run, the plots, sized images, captions as the paper's, and
  // nothing from the network.
  const std::string html = ReadText(out / "index.html");
  EXPECT_NE(html.find("<table id=\"results\">"), std::string::npos);
  EXPECT_EQ(Count(html, "<tr class=\"run\""), 4);
  EXPECT_EQ(Count(html, "<svg class=\"plot\""), 2);
  EXPECT_NE(html.find("id=\"plot-time\""), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-rays\""), std::string::npos);
  EXPECT_NE(html.find("<polyline"), std::string::npos) << "tpm's two eps make a curve";
  EXPECT_NE(html.find("(a) Perfect shadows\u2014no soft shadows \u2014 "), std::string::npos);
  EXPECT_NE(html.find("(b) 16 shadow rays per point \u2014 "), std::string::npos);
  EXPECT_NE(html.find("(d) TPM, \u03b5 = 0.05 \u2014 "), std::string::npos);
  int images = 0;
  for (size_t at = html.find("<img "); at != std::string::npos;
       at = html.find("<img ", at + 1), ++images) {
    const std::string tag = html.substr(at, html.find('>', at) - at + 1);
    EXPECT_NE(tag.find(" width=\""), std::string::npos) << tag;
    EXPECT_NE(tag.find(" height=\""), std::string::npos) << tag;
    const size_t src = tag.find(" src=\"");
    ASSERT_NE(src, std::string::npos) << tag;
    const size_t start = src + 6;
    EXPECT_TRUE(std::filesystem::exists(out / tag.substr(start, tag.find('"', start) - start)))
        << tag;
  }
  EXPECT_EQ(images, 4 + 1 + 4 + 2);  // renders, reference, heatmaps, the compare view's two
  for (const char* remote : {"src=\"http", "href=\"http", "src=\"//", "href=\"//", "@import"})
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;
  for (const char* id : {"compare-a", "compare-b", "wipe", "zoom", "compare-stage"})
    EXPECT_NE(html.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;

  // The second run loads the reference from the cache and leaves the file alone.
  ASSERT_EQ(CacheFiles(cache), 1);
  const auto cached = std::filesystem::directory_iterator(cache)->path();
  const auto written = std::filesystem::last_write_time(cached);
  const auto second = RunCli(arguments, folder);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("reference: cached"), std::string::npos) << second.out;
  EXPECT_NE(second.err.find("(cached)"), std::string::npos) << second.err;
  EXPECT_EQ(std::filesystem::last_write_time(cached), written);
  EXPECT_EQ(CacheFiles(cache), 1);
  const auto again = nlohmann::json::parse(ReadText(out / "results.json"));
  EXPECT_TRUE(again["reference"]["cached"].get<bool>());
  // Same seed, same reference: the same errors.
  EXPECT_EQ(again["runs"][2]["relmse"], runs[2]["relmse"]);
}

TEST(CompareCli, CombinationLayoutHasOnlyEachEffectThenBothAndTheCombinedMap) {
  const auto folder = FreshFolder("compare_combination");
  const auto out = folder / "report";
  const auto run = RunCli(
      "compare builtin:fig12 --effect aa+shadows --width 24 --height 16 --max 8 "
      "--reference-rays 16 --threads 2 -q --out '" +
          out.string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(ReadText(out / "results.json"));
  EXPECT_EQ(json["layout"], "combination");
  EXPECT_EQ(json["effect"], "aa+shadows");
  ASSERT_EQ(json["runs"].size(), 3u);
  EXPECT_EQ(json["runs"][0]["label"], "only aa fum");
  EXPECT_EQ(json["runs"][1]["label"], "only shadows fpm");
  EXPECT_EQ(json["runs"][2]["label"], "aa fum + shadows fpm");
  EXPECT_EQ(json["runs"][0]["caption"], "Only antialiasing FUM");
  EXPECT_EQ(json["runs"][2]["caption"], "Both antialiasing FUM and soft shadowing FPM");
  for (const auto& r : json["runs"]) EXPECT_TRUE(r["speedup"].is_null());
  EXPECT_EQ(json["reference"]["method"], "stratified");
  EXPECT_TRUE(std::filesystem::exists(out / json["combined_heatmap"].get<std::string>()));
  const std::string html = ReadText(out / "index.html");
  EXPECT_EQ(Count(html, "<tr class=\"run\""), 3);
  EXPECT_NE(html.find("(d) Visualization of the adaptive methods. Red: solely antialiased, Green: "
                      "solely soft-shadowed"),
            std::string::npos);
}

struct BadCompare {
  const char* name;
  const char* arguments;
  const char* expected;  // part of the message
};

class CompareBadInput : public ::testing::TestWithParam<BadCompare> {};

TEST_P(CompareBadInput, FailsWithExit1AClearMessageAndWritesNothing) {
  const BadCompare& bad = GetParam();
  const auto folder = FreshFolder(std::string("compare_bad_") + bad.name);
  const auto out = folder / "report", cache = folder / "cache";
  const auto run = RunCli(std::string(bad.arguments) + " --width 16 --height 12 --out '" +
                              out.string() + "' --cache '" + cache.string() + "'",
                          folder);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(bad.expected), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(cache));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CompareBadInput,
    ::testing::Values(
        BadCompare{"effect", "compare builtin:fig5 --effect blur",
                   "--effect: unknown effect \"blur\"; effects are: aa, shadows, glossy"},
        BadCompare{"method", "compare builtin:fig5 --effect shadows --methods hard,fancy",
                   "--methods: shadows has no method \"fancy\"; its methods are: hard, uniform"},
        BadCompare{"other_effects_method", "compare builtin:fig5 --effect shadows --methods tum",
                   "shadows has no method \"tum\""},
        BadCompare{"repeated_method", "compare builtin:fig5 --effect shadows --methods tpm,tpm",
                   "\"tpm\" is listed twice"},
        BadCompare{"eps_without_adaptive",
                   "compare builtin:fig5 --effect shadows --methods hard,uniform --eps 0.1",
                   "--eps: none of the methods"},
        BadCompare{"negative_eps", "compare builtin:fig5 --effect shadows --eps -1",
                   "--eps: eps must be a number >= 0"},
        BadCompare{"max", "compare builtin:fig5 --effect shadows --max 0", "--max: the ray count"},
        BadCompare{"reference_rays", "compare builtin:fig5 --effect shadows --reference-rays 0",
                   "--reference-rays"},
        BadCompare{"same_effect_twice", "compare builtin:fig5 --effect aa+aa",
                   "two different effects"},
        BadCompare{"combination_off", "compare builtin:fig5 --effect aa+shadows",
                   "aa is off (none) in this scene"},
        BadCompare{"unknown_scene", "compare builtin:nope --effect aa", "no such built-in scene"},
        // Effects the scene gives nothing to sample: every run would be the same image.
        BadCompare{"glossy_without_glossy_points", "compare builtin:fig5 --effect glossy",
                   "adaptrace: error: --effect glossy: builtin:fig5 has nothing for glossy "
                   "reflection to sample: "
                   "no object has a rough reflective material"},
        BadCompare{"motion_without_moving_objects", "compare builtin:fig5 --effect motion",
                   "--effect motion: builtin:fig5 has nothing for motion blur to sample: no "
                   "object moves"},
        BadCompare{"dof_with_a_pinhole", "compare builtin:fig5 --effect dof",
                   "has nothing for depth of field to sample: its camera is a pinhole"},
        BadCompare{"combination_without_glossy_points",
                   "compare builtin:fig5 --effect aa+glossy --methods tum,adaptive",
                   "--effect aa+glossy: builtin:fig5 has nothing for glossy reflection"},
        BadCompare{"figures_only", "figures --only fig4", "--only: no paper figure \"fig4\""}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(FiguresCli, WritesAGalleryLinkingEachFiguresComparison) {
  const auto folder = FreshFolder("figures_tiny");
  const auto out = folder / "figures";
  const auto run = RunCli(
      "figures --only fig3,fig11 --width 16 --height 12 --reference-rays 8 "
      "--threads 2 --out '" +
          out.string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = ReadText(out / "index.html");
  for (const char* fig : {"fig3", "fig11"}) {
    EXPECT_NE(html.find(fmt::format("href=\"{}/index.html\"", fig)), std::string::npos) << fig;
    EXPECT_TRUE(std::filesystem::exists(out / fig / "index.html")) << fig;
    EXPECT_TRUE(std::filesystem::exists(out / fig / "results.json")) << fig;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "fig5"));
  EXPECT_EQ(Count(html, "<article class=\"figure\""), 2);
  EXPECT_NE(html.find("Figure 3: Comparison of antialiasing methods."), std::string::npos);
  const auto json = nlohmann::json::parse(ReadText(out / "figures.json"));
  ASSERT_EQ(json["figures"].size(), 2u);
  EXPECT_EQ(json["figures"][0]["name"], "fig3");
  // fig3's thumbnail is its own method, TUM; fig11's is (c), both effects.
  EXPECT_EQ(json["figures"][0]["thumbnail"], "fig3/e-tum-eps-0.05.png");
  EXPECT_EQ(json["figures"][1]["thumbnail"], "fig11/c-aa-tum-glossy-adaptive.png");
  EXPECT_TRUE(std::filesystem::exists(out / json["figures"][1]["thumbnail"].get<std::string>()));
  EXPECT_EQ(json["figures"][1]["results"]["layout"], "combination");
  // Figure 11's (d) shows the compared effects only: its 4 constant shadow samples per point
  // would otherwise paint every lit pixel green.
  const Image map = ReadPng(out / "fig11" / "d-combined-heatmap.png");
  ASSERT_EQ(map.width, 16);
  int green = 0, marked = 0;
  for (const Rgb& c : map.pixels) {
    green += c.y > 0.99f && c.x < 0.01f && c.z < 0.01f;
    marked += (c.x > 0.99f || c.z > 0.99f) ? 1 : 0;
  }
  EXPECT_EQ(green, 0);
  EXPECT_GT(marked, 0) << "some pixels were antialiased or glossied";
}

TEST(CompareCli, ShadowsOfASceneWithoutAQuadLightAreRefused) {
  const auto folder = FreshFolder("compare_no_quad_light");
  const auto scene = folder / "scene.json";
  std::ofstream(scene) << R"({"lights": [{"type": "point", "position": [0, 4, 0]}],
    "objects": [{"type": "sphere", "center": [0, 1, 0], "radius": 1}]})";
  const auto out = folder / "report";
  const auto run =
      RunCli("compare '" + scene.string() +
                 "' --effect shadows --width 8 --height 6 --no-cache --out '" + out.string() + "'",
             folder);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err.rfind("adaptrace: error: --effect shadows: ", 0), 0u) << run.err;
  EXPECT_EQ(Count(run.err, "error:"), 1) << run.err;
  EXPECT_NE(run.err.find("has nothing for soft shadows to sample: it has no quad light"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// ---- planning ----------------------------------------------------------------------------

TEST(ComparePoints, EachPaperFigureHasPointsForWhatItCompares) {
  const std::pair<const char*, Effect> figures[] = {
      {"fig3", Effect::kAa},     {"fig5", Effect::kShadows}, {"fig7", Effect::kGlossy},
      {"fig8", Effect::kMotion}, {"fig11", Effect::kGlossy}, {"fig12", Effect::kShadows}};
  for (const auto& [name, effect] : figures)
    EXPECT_EQ(WhyEffectHasNoPoints(MakeBuiltinScene(name), effect), "") << name;
  EXPECT_EQ(WhyEffectHasNoPoints(MakeBuiltinScene("fig5"), Effect::kAa), "");
}

TEST(ComparePoints, EachEffectNeedsWhatItSamples) {
  SceneDescription scene;
  scene.name = "test";
  const int plain = scene.AddMaterial({.name = "plain"});
  scene.spheres.push_back({{0, 1, 0}, 1, plain});
  scene.point_lights.push_back({{0, 4, 0}});
  scene.camera.aperture_radius = 0;
  for (Effect e : {Effect::kShadows, Effect::kGlossy, Effect::kMotion, Effect::kDof})
    EXPECT_NE(WhyEffectHasNoPoints(scene, e), "") << EffectName(e);

  scene.quad_lights.push_back({{-1, 3, -1}, {2, 0, 0}, {0, 0, 2}});
  EXPECT_EQ(WhyEffectHasNoPoints(scene, Effect::kShadows), "");

  // Glossy needs a rough mirror that some object uses, opaque, and a reflection depth.
  const int rough =
      scene.AddMaterial({.name = "rough", .reflective = Rgb(0.5f), .roughness = 0.2f});
  EXPECT_NE(WhyEffectHasNoPoints(scene, Effect::kGlossy), "") << "no object uses it";
  scene.quads.push_back({{-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, rough});
  EXPECT_EQ(WhyEffectHasNoPoints(scene, Effect::kGlossy), "");
  scene.max_depth = 0;
  EXPECT_NE(WhyEffectHasNoPoints(scene, Effect::kGlossy).find("max_depth"), std::string::npos);
  scene.max_depth = 5;
  scene.materials[rough].transmissive = Rgb(1.0f);
  EXPECT_NE(WhyEffectHasNoPoints(scene, Effect::kGlossy), "") << "glass refracts instead";
  scene.materials[rough].transmissive = Rgb(0.0f);
  scene.materials[rough].roughness = 0;
  EXPECT_NE(WhyEffectHasNoPoints(scene, Effect::kGlossy), "") << "a perfect mirror";

  // Motion needs something moving during an open shutter.
  scene.meshes.push_back(
      {"moving", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {{0, 1, 2}}, plain, Vec3(0.5f, 0, 0)});
  EXPECT_EQ(WhyEffectHasNoPoints(scene, Effect::kMotion), "");
  scene.camera.shutter_close = scene.camera.shutter_open;
  EXPECT_NE(WhyEffectHasNoPoints(scene, Effect::kMotion).find("shutter"), std::string::npos);

  scene.camera.aperture_radius = 0.05f;
  EXPECT_EQ(WhyEffectHasNoPoints(scene, Effect::kDof), "");
}

TEST(ComparePlan, DefaultMethodsInThePapersOrderWithItsCaptions) {
  RenderSettings scene;
  scene.aa = {Method::kTum, 256, 0.05f};
  const ComparePlan plan = PlanComparison(scene, {{Effect::kAa}, {}, {}, {}, {}});
  ASSERT_EQ(plan.runs.size(), 6u);
  const char* const labels[] = {"none",         "uniform 256",  "sqm eps 0.05",
                                "fum eps 0.05", "tum eps 0.05", "auto target 0.0002"};
  const char* const captions[] = {
      "No antialiasing", "256 rays per pixel", "SQM", "FUM", "TUM", "Auto"};
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].run.label, labels[i]);
    EXPECT_EQ(plan.runs[i].caption, captions[i]);
    EXPECT_EQ(plan.runs[i].letter, std::string(1, static_cast<char>('a' + i)));
  }
  EXPECT_EQ(plan.runs[4].file_stem, "e-tum-eps-0.05");
  EXPECT_EQ(plan.runs[4].run.settings.aa.method, Method::kTum);
  EXPECT_EQ(plan.reference_effect, Effect::kAa);
}

TEST(ComparePlan, GivenMethodsAreSortedAndSweptOverEps) {
  RenderSettings scene;
  scene.shadows = {Method::kTpm, 256, 0.01f};
  scene.aa = {Method::kUniform, 4, 0.05f};  // other effects keep the scene's settings
  const ComparePlan plan = PlanComparison(
      scene, {{Effect::kShadows}, {"tpm", "uniform", "sqm"}, {0.05f, 0.01f}, 32, {}});
  ASSERT_EQ(plan.runs.size(), 5u);
  EXPECT_EQ(plan.runs[0].run.label, "uniform 32");
  EXPECT_EQ(plan.runs[1].run.label, "sqm eps 0.01");
  EXPECT_EQ(plan.runs[2].run.label, "sqm eps 0.05");
  EXPECT_EQ(plan.runs[3].run.label, "tpm eps 0.01");
  EXPECT_EQ(plan.runs[4].caption, "TPM, \u03b5 = 0.05");
  for (const PlannedRun& run : plan.runs) {
    EXPECT_EQ(run.run.settings.shadows.rays, 32);
    EXPECT_EQ(run.run.settings.aa.method, Method::kUniform);
    EXPECT_EQ(run.run.settings.aa.rays, 4);
  }
  EXPECT_EQ(plan.runs[1].family, "sqm");
  EXPECT_FLOAT_EQ(*plan.runs[4].eps, 0.05f);
  EXPECT_FALSE(plan.runs[0].eps.has_value());
}

TEST(ComparePlan, CombinationReferenceSamplesThePixelEffect) {
  RenderSettings scene;
  scene.aa = {Method::kTum, 256, 0.05f};
  scene.glossy = {Method::kAdaptive, 256, 0.05f};
  scene.shadows = {Method::kUniform, 4, 0.01f};
  const ComparePlan plan = PlanComparison(scene, {{Effect::kGlossy, Effect::kAa}, {}, {}, {}, {}});
  EXPECT_EQ(plan.layout, CompareLayout::kCombination);
  EXPECT_EQ(plan.reference_effect, Effect::kAa);
  EXPECT_EQ(plan.reference_base.glossy.method, Method::kUniform);
  EXPECT_EQ(plan.reference_base.glossy.rays, kCombinationReferenceInnerRays);
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(plan.runs[0].caption, "Only adaptive glossiness");
  EXPECT_EQ(plan.runs[0].run.settings.aa.method, Method::kBaseline);
  EXPECT_EQ(plan.runs[1].caption, "Only antialiasing TUM");
  EXPECT_EQ(plan.runs[1].run.settings.glossy.method, Method::kBaseline);
  EXPECT_EQ(plan.runs[2].run.settings.shadows.rays, 4);
}

TEST(ComparePlan, EffectsParseAndBadOnesAreRefused) {
  EXPECT_EQ(ParseCompareEffects("motion"), std::vector<Effect>{Effect::kMotion});
  EXPECT_EQ(ParseCompareEffects("aa+glossy"), (std::vector<Effect>{Effect::kAa, Effect::kGlossy}));
  EXPECT_THROW(ParseCompareEffects(""), InputError);
  EXPECT_THROW(ParseCompareEffects("aa+"), InputError);
  EXPECT_THROW(ParseCompareEffects("aa+glossy+shadows"), InputError);
  RenderSettings scene;
  scene.shadows = {Method::kUniform, 8, 0.01f};
  scene.glossy = {Method::kUniform, 8, 0.01f};
  EXPECT_THROW(PlanComparison(scene, {{Effect::kShadows, Effect::kGlossy}, {}, {}, {}, {}}),
               InputError);  // no pixel effect to converge the reference
  scene.aa = {Method::kTum, 16, 0.05f};
  EXPECT_THROW(PlanComparison(scene, {{Effect::kMotion}, {"adaptive"}, {}, {}, {}}),
               InputError);  // adaptive aa and motion cannot be combined
}

TEST(CompareProgress, EtaFollowsTheCostOfWhatIsLeft) {
  EXPECT_DOUBLE_EQ(EstimatedCost(RenderSettings{}), 1);
  RenderSettings settings;
  settings.aa = {Method::kUniform, 16, 0};
  settings.shadows = {Method::kTpm, 40, 0.01f};
  EXPECT_DOUBLE_EQ(EstimatedCost(settings), 16 * 3);
}

// The build embeds each asset byte for byte (cmake/embed_asset.cmake), and the page and the
// gallery carry them.
TEST(ReportAssets, EmbeddedBytesAreTheFilesBytes) {
  const auto assets_folder =
      std::filesystem::path(ADAPTRACE_TEST_DATA).parent_path().parent_path() / "src" / "adaptrace" /
      "report" / "assets";
  const std::pair<std::string_view, const char*> embedded[] = {
      {assets::kReportCss, "report.css"},
      {assets::kReportJs, "report.js"},
      {assets::kGalleryCss, "gallery.css"}};
  for (const auto& [bytes, file] : embedded) {
    const std::string text = ReadText(assets_folder / file);
    EXPECT_FALSE(text.empty()) << file;
    EXPECT_EQ(std::string(bytes), text) << file;
    EXPECT_EQ(bytes.data()[bytes.size()], '\0') << file;
  }
  EXPECT_NE(GalleryHtml({}, 1).find(std::string(assets::kGalleryCss)), std::string::npos);
}

}  // namespace
}  // namespace adaptrace
