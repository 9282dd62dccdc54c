// `auto` in the pixel domain, rendered: determinism across threads and tiles, where the
// passes stop, the gates, the error layer, the error it reaches against a converged
// reference, and the validation of its settings.

#include <adaptrace/render/motion_footprint.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include <cstring>
#include <tuple>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::ErrorOf;
using testing::SameBits;

SceneDescription Small(const std::string& builtin, int width, int height) {
  SceneDescription scene = MakeBuiltinScene(builtin);
  scene.image = {width, height};
  scene.render = {};
  return scene;
}

RenderResult RenderAuto(const Scene& scene, float target, int max_rays, int threads = 2,
                        int tile = 16, Effect effect = Effect::kAa,
                        TargetScope scope = TargetScope::kImage) {
  RenderOptions options;
  options.settings = scene.description().render;
  options.settings[effect] = {Method::kAuto, max_rays};
  options.settings.target_error = target;
  options.settings.target_scope = scope;
  options.seed = 7;
  options.threads = threads;
  options.tile_size = tile;
  return Render(scene, options);
}

bool SameErrorLayer(const Film& a, const Film& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float ea = a.error_estimate(x, y), eb = b.error_estimate(x, y);
      if (std::memcmp(&ea, &eb, sizeof(float)) != 0) return false;
    }
  return true;
}

TEST(AutoRender, BitIdenticalForOneAndTwoThreadsAndAnyTileSize) {
  const Scene scene(Small("default", 64, 48));
  const RenderResult one = RenderAuto(scene, 1e-4f, 128, 1, 8);
  const RenderResult two = RenderAuto(scene, 1e-4f, 128, 2, 16);
  const RenderResult odd = RenderAuto(scene, 1e-4f, 128, 2, 5);
  EXPECT_TRUE(SameBits(one.film, two.film));
  EXPECT_TRUE(SameBits(one.film, odd.film));
  EXPECT_TRUE(SameErrorLayer(one.film, two.film));
  EXPECT_EQ(one.rays().total(), two.rays().total());
  EXPECT_EQ(one.rays().total(), odd.rays().total());
}

TEST(AutoRender, CameraEffectsTogetherAreBitIdenticalForAnyThreadsAndTiles) {
  // aa, motion and dof auto at once: one estimate over position, time and lens.
  SceneDescription description = Small("default", 40, 30);
  description.camera.aperture_radius = 0.1f;
  const Scene scene(description);
  RenderOptions options;
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    options.settings[e] = {Method::kAuto, 64};
  options.settings.target_error = 1e-4f;
  options.seed = 3;
  options.threads = 1;
  options.tile_size = 8;
  const RenderResult one = Render(scene, options);
  options.threads = 2;
  options.tile_size = 16;
  const RenderResult two = Render(scene, options);
  EXPECT_TRUE(SameBits(one.film, two.film));
  EXPECT_TRUE(SameErrorLayer(one.film, two.film));
  EXPECT_EQ(one.rays().total(), two.rays().total());
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    EXPECT_EQ(one.counts.effect(e).rays, one.rays().camera) << EffectName(e);
}

TEST(AutoRender, CountsArePowersOfTwoFromTheMinimumToTheMaximum) {
  const Scene scene(Small("default", 48, 36));
  const RenderResult r = RenderAuto(scene, 1e-4f, 128);
  uint64_t camera = 0;
  int refined = 0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) {
      const uint32_t n = r.film.rays(x, y).camera;
      camera += n;
      EXPECT_TRUE(n == 16 || n == 32 || n == 64 || n == 128) << x << "," << y << ": " << n;
      EXPECT_EQ(r.film.effect(Effect::kAa, x, y).rays, n);
      EXPECT_EQ(r.film.effect(Effect::kAa, x, y).refined, n > 16 ? 1u : 0u);
      refined += n > 16;
    }
  EXPECT_EQ(camera, r.rays().camera);
  EXPECT_EQ(r.counts.effect(Effect::kAa).points, 48u * 36u);
  EXPECT_GT(refined, 0);
  EXPECT_LT(refined, 48 * 36);  // some pixels are done at the minimum
  EXPECT_FALSE(r.cancelled);
}

// --target-scope pixel: every pixel's own estimate is held to the target.
TEST(AutoRender, SmallerTargetsSpendMoreAndLayerStaysAtOrBelowTheTargetWhereItStopped) {
  const Scene scene(Small("default", 48, 36));
  const RenderResult coarse =
      RenderAuto(scene, 1e-3f, 256, 2, 16, Effect::kAa, TargetScope::kPixel);
  const RenderResult fine = RenderAuto(scene, 1e-5f, 256, 2, 16, Effect::kAa, TargetScope::kPixel);
  EXPECT_GT(fine.rays().camera, coarse.rays().camera);
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) {
      EXPECT_GE(fine.film.rays(x, y).camera, coarse.film.rays(x, y).camera);
      // A pixel below the maximum stopped because its estimate met the target, or a
      // neighbour's dilation took it further (which only lowers the estimate... usually:
      // the rule is on the estimate at the stop only).
      if (coarse.film.rays(x, y).camera < 256) {
        EXPECT_LE(coarse.film.error_estimate(x, y), 1e-3f) << x << "," << y;
      }
    }
  EXPECT_GT(fine.film.MeanErrorEstimate(), 0.0);
  EXPECT_LT(fine.film.MeanErrorEstimate(), coarse.film.MeanErrorEstimate());
}

TEST(AutoRender, EmptyViewStopsEverywhereAtTheMinimum) {
  SceneDescription description = Small("default", 16, 12);
  description.camera.target = description.camera.eye + Vec3(0, 1, 0);  // the sky
  description.camera.up = {0, 0, 1};
  const Scene scene(description);
  const RenderResult r = RenderAuto(scene, 1e-6f, 256);
  EXPECT_EQ(r.rays().camera, 16u * 16u * 12u);
}

TEST(AutoRender, SurfaceGateRaisesEdgePixelsToTheGatedFloorOnly) {
  // With a target every estimate meets, only the gates ask for more: edge pixels (and their
  // neighbours, by dilation) go to 64 samples, the rest stop at 16.
  const Scene scene(Small("default", 48, 36));
  const RenderResult r = RenderAuto(scene, 1e6f, 256);
  int at_floor = 0, at_minimum = 0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) {
      const uint32_t n = r.film.rays(x, y).camera;
      EXPECT_TRUE(n == 16 || n == 32 || n == 64) << n;
      at_floor += n == 64, at_minimum += n == 16;
    }
  EXPECT_GT(at_floor, 0);
  EXPECT_GT(at_minimum, 0);
}

TEST(AutoRender, MotionFootprintCoversTheMovingSphereAndNothingFar) {
  SceneDescription description = MakeBuiltinScene("fast");
  description.image = {80, 60};
  const std::vector<uint8_t> mask = MovingObjectFootprint(description, 80, 60);
  size_t covered = 0;
  for (uint8_t m : mask) covered += m;
  EXPECT_GT(covered, 0u);
  EXPECT_LT(covered, mask.size() / 2);
  // Every pixel whose centre ray hits the sphere at some time is inside the footprint.
  const Scene scene(description);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      for (float t : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
        CameraSample sample;
        sample.film = {x + 0.5f, y + 0.5f};
        sample.time = t;
        SurfaceHit hit;
        if (scene.accelerator().Intersect(scene.camera().GenerateRay(sample), &hit) &&
            hit.material == description.spheres.back().material) {
          EXPECT_TRUE(mask[static_cast<size_t>(y) * 80 + x]) << x << "," << y << " t " << t;
        }
      }
}

TEST(AutoRender, MotionAutoGivesTheFootprintTheGatedFloor) {
  SceneDescription description = MakeBuiltinScene("fast");
  description.image = {80, 60};
  description.render = {};
  const Scene scene(description);
  const RenderResult r = RenderAuto(scene, 1e6f, 256, 2, 16, Effect::kMotion);
  const std::vector<uint8_t> mask = MovingObjectFootprint(description, 80, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      if (mask[static_cast<size_t>(y) * 80 + x]) {
        EXPECT_GE(r.film.rays(x, y).camera, 64u) << x << "," << y;
      }
  EXPECT_TRUE(r.film.tracks(Effect::kMotion));
  EXPECT_FALSE(r.film.tracks(Effect::kAa));
}

// Over the pixels whose count the statistics decided (past the forced minimum and the gated
// floor, below the maximum): their mean relMSE against `reference`, their mean estimated
// relMSE, and how many there are.
struct StoppedPixels {
  double achieved = 0, estimated = 0;
  int pixels = 0;
};
StoppedPixels StoppedPixelsError(const Film& film, const Image& reference, int max) {
  double sum = 0, estimated = 0;
  int pixels = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const uint32_t n = film.rays(x, y).camera;
      if (n <= 64 || n >= static_cast<uint32_t>(max)) continue;
      const Rgb d = film.colour(x, y) - reference.at(x, y), r = reference.at(x, y);
      sum += (d.x * d.x / (r.x * r.x + 0.01) + d.y * d.y / (r.y * r.y + 0.01) +
              d.z * d.z / (r.z * r.z + 0.01)) /
             3;
      estimated += film.error_estimate(x, y);
      ++pixels;
    }
  if (pixels == 0) return {};
  return {sum / pixels, estimated / pixels, pixels};
}

TEST(AutoRender, EstimateOfStoppedPixelsTracksTheirErrorAndStaysBelowTheTarget) {
  // Independent samples (for which the blocked estimate is unbiased) and one soft-shadow
  // ray per camera sample, so that pixels are noisy; a reference of 8192 camera samples.
  // Over the pixels the statistics stopped, the error reached is within 0.5x-2x of what
  // their estimates said, and below the target: each stopped with an estimate at most the
  // target, and neighbour dilation takes many further (measured: 0.1x-0.25x the target).
  // That is --target-scope pixel's promise (the image scope's: target_scope_test.cpp).
  SceneDescription description = Small("default", 24, 18);
  description.render.sampler = SampleSequence::kIndependent;
  description.render.shadows = {Method::kUniform, 1};
  const Scene scene(description);
  RenderOptions reference_options;
  reference_options.settings = description.render;
  reference_options.settings.aa = {Method::kUniform, 8192};
  reference_options.seed = 99;
  const Image reference = Render(scene, reference_options).film.ToImage();
  for (float target : {1e-3f, 1e-4f}) {
    const RenderResult r = RenderAuto(scene, target, 4096, 2, 16, Effect::kAa, TargetScope::kPixel);
    const StoppedPixels s = StoppedPixelsError(r.film, reference, 4096);
    std::printf("target %g: %d pixels stopped by the statistics, relMSE %g, estimated %g\n", target,
                s.pixels, s.achieved, s.estimated);
    ASSERT_GT(s.pixels, 20) << target;
    EXPECT_GE(s.achieved, 0.5 * s.estimated) << target;
    EXPECT_LE(s.achieved, 2.0 * s.estimated) << target;
    EXPECT_LE(s.achieved, target) << target;
  }
}

TEST(AutoSettings, TargetErrorAndAutoAreValidatedWithLocations) {
  EXPECT_NE(ErrorOf([] {
              ParseSceneText(R"({"render": {"target_error": -1}})", "scene.json", ".");
            }).find("scene.json:1:29: error: render \"target_error\" must be > 0, got -1"),
            std::string::npos)
      << ErrorOf([] { ParseSceneText(R"({"render": {"target_error": -1}})", "scene.json", "."); });
  // Every effect has auto; a misspelt method is refused with the effect's methods listed.
  EXPECT_EQ(ParseSceneText(R"({"render": {"shadows": {"method": "auto"}}})", "scene.json", ".")
                .render.shadows.method,
            Method::kAuto);
  const std::string shadows = ErrorOf(
      [] { ParseSceneText(R"({"render": {"shadows": {"method": "autoo"}}})", "scene.json", "."); });
  EXPECT_NE(shadows.find("scene.json:1:35"), std::string::npos) << shadows;
  EXPECT_NE(shadows.find("unknown shadows method \"autoo\""), std::string::npos) << shadows;
  EXPECT_NE(shadows.find("did you mean \"auto\"?"), std::string::npos) << shadows;
  const std::string mixed = ErrorOf([] {
    ParseSceneText(R"({"render": {"aa": {"method": "auto"}, "motion": {"method": "adaptive"}}})",
                   "scene.json", ".");
  });
  EXPECT_NE(mixed.find("scene.json:1:"), std::string::npos) << mixed;
  EXPECT_NE(mixed.find("cannot be combined with auto"), std::string::npos) << mixed;
  RenderSettings settings;
  settings.aa.method = Method::kAuto;
  settings.motion.method = Method::kAuto;
  settings.dof.method = Method::kAuto;
  EXPECT_EQ(ErrorOf([&] { ValidateRenderSettings(settings, "here"); }), "(no error)");
  settings.target_error = 0;
  EXPECT_NE(ErrorOf([&] { ValidateRenderSettings(settings, "here"); }).find("target error"),
            std::string::npos);
}

TEST(AutoSettings, CommandLineRefusesBadTargetsAndAutoWhereThereIsNone) {
  const auto folder = testing::FreshFolder("auto_cli");
  const auto negative = testing::RunCli(
      "render builtin:default --width 8 --height 6 --aa auto --target-error -1 -q -o ''", folder);
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_NE(negative.err.find("--target-error -1: target error must be a finite number > 0"),
            std::string::npos)
      << negative.err;
  const auto shadows = testing::RunCli(
      "render builtin:default --width 8 --height 6 --shadows autoo -q -o ''", folder);
  EXPECT_NE(shadows.exit_code, 0);
  EXPECT_NE(shadows.err.find("--shadows"), std::string::npos) << shadows.err;
  const auto ok = testing::RunCli(
      "render builtin:default --width 8 --height 6 --aa auto --motion auto --dof auto "
      "--target-error 1e-3 -q -o '' --stats '" +
          (folder / "stats.json").string() + "'",
      folder);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string stats = testing::ReadText(folder / "stats.json");
  EXPECT_NE(stats.find("\"estimated_relmse\""), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"target_error\": 0.001"), std::string::npos) << stats;
}

TEST(AutoSettings, TargetErrorRoundTripsThroughSceneFiles) {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.render.target_error = 3e-5f;
  scene.render.aa.method = Method::kAuto;
  const SceneDescription back = ParseSceneText(SceneToJson(scene), "x.json", ".");
  EXPECT_EQ(back.render.target_error, 3e-5f);
  EXPECT_EQ(back.render.aa.method, Method::kAuto);
}

}  // namespace
}  // namespace adaptrace

namespace adaptrace {
namespace {

// On the hard cases of the pixel domain (sub-pixel grating: aa; a small fast ball: motion),
// auto keeps the feature where the paper's method loses part of it.
TEST(AutoRender, KeepsTheFeatureOfTheHardCases) {
  for (const auto& [name, effect, uniform] :
       {std::tuple{"grating", Effect::kAa, Method::kStratified},
        std::tuple{"fast", Effect::kMotion, Method::kJittered}}) {
    SceneDescription with = MakeBuiltinScene(name),
                     without = MakeBuiltinScene(std::string(name) + "-featureless");
    with.image = without.image = {64, 48};
    RenderOptions options;
    options.threads = 2;
    options.settings = with.render;
    options.settings[effect] = {uniform, 256};
    const Scene scene(with), twin(without);
    const RenderResult reference = Render(scene, options), featureless = Render(twin, options);
    options.settings = with.render;  // the paper's method, as the scene has it
    const RenderResult paper = Render(scene, options);
    options.settings[effect] = {Method::kAuto, 256};
    const RenderResult automatic = Render(scene, options);
    const double kept = testing::FeatureKept(automatic.film, reference.film, featureless.film);
    const double paper_kept = testing::FeatureKept(paper.film, reference.film, featureless.film);
    std::printf("%s: auto keeps %.4f of the feature (%llu camera rays), %s %.4f (%llu)\n", name,
                kept, static_cast<unsigned long long>(automatic.rays().camera),
                std::string(MethodName(effect, with.render[effect].method)).c_str(), paper_kept,
                static_cast<unsigned long long>(paper.rays().camera));
    EXPECT_GE(kept, 0.98) << name;
    EXPECT_LE(kept, 1.02) << name;
  }
}

}  // namespace
}  // namespace adaptrace

namespace adaptrace {
namespace {

// --time-budget stops the passes: a budget shorter than the first pass leaves the forced
// minimum everywhere, a generous one with a target gives the target's image; bad budgets and
// budgets without a pixel auto method are refused.
TEST(AutoTimeBudget, StopsThePassesAndIsValidated) {
  const Scene scene(Small("fig3", 32, 24));
  RenderOptions options;
  options.settings = scene.description().render;
  options.settings.aa = {Method::kAuto, 256};
  options.settings.target_error = kUnreachableTargetError;
  options.threads = 2;
  options.time_budget_s = 1e-6;  // less than any pass takes
  const RenderResult first = Render(scene, options);
  EXPECT_EQ(first.rays().camera, 32u * 24u * 16u);
  EXPECT_FALSE(first.cancelled);
  options.settings.target_error = 1e-3f;
  options.time_budget_s = 1e6;
  const RenderResult generous = Render(scene, options);
  options.time_budget_s = 0;
  const RenderResult unlimited = Render(scene, options);
  EXPECT_TRUE(testing::SameBits(generous.film, unlimited.film));

  const auto folder = testing::FreshFolder("time_budget_cli");
  const auto negative = testing::RunCli(
      "render builtin:default --width 8 --height 6 --aa auto --time-budget -1 -q -o ''", folder);
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_NE(negative.err.find("--time-budget -1: the time budget must be"), std::string::npos)
      << negative.err;
  const auto no_auto = testing::RunCli(
      "render builtin:default --width 8 --height 6 --time-budget 2 -q -o ''", folder);
  EXPECT_NE(no_auto.exit_code, 0);
  EXPECT_NE(no_auto.err.find("--aa, --motion or --dof auto"), std::string::npos) << no_auto.err;
  const auto ok = testing::RunCli(
      "render builtin:default --width 16 --height 12 --aa auto --time-budget 0.5 -q -o '' "
      "--stats '" +
          (folder / "stats.json").string() + "'",
      folder);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(testing::ReadText(folder / "stats.json").find("\"time_budget_s\": 0.5"),
            std::string::npos);
}

}  // namespace
}  // namespace adaptrace
