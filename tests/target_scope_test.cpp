// --target-scope: what --target-error bounds. image (the default): the image's relMSE, the
// mean over its pixels, ends near the target, with an estimate near what it reached, for the
// pixel auto passes and for the nested auto effects' pilot and passes; pixel: every pixel's
// own estimate, so the image ends far below the target. The scene key, the flag and the
// stats spell it.

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

SceneDescription Small(const std::string& builtin, int width, int height) {
  SceneDescription scene = MakeBuiltinScene(builtin);
  scene.image = {width, height};
  return scene;
}

RenderResult RenderWith(const Scene& scene, Effect effect, Method method, int rays, float target,
                        TargetScope scope, uint64_t seed = 3) {
  RenderOptions options;
  options.settings = scene.description().render;
  options.settings[effect] = {method, rays};
  options.settings.target_error = target;
  options.settings.target_scope = scope;
  options.seed = seed;
  options.threads = 2;
  return Render(scene, options);
}

struct Reached {
  double achieved, estimated;
  uint64_t rays;
};

Reached Measure(const RenderResult& r, const Image& reference) {
  return {RelativeMse(r.film.ToImage(), reference), r.film.MeanErrorEstimate(), r.rays().total()};
}

// The image scope's promise: the image's relMSE within 0.5x-2x of the target, and the
// estimate within 0.5x-2x of what it reached.
void ExpectNearTheTarget(const Reached& r, float target, const char* scene) {
  std::printf("%s target %g: relMSE %.3g, estimated %.3g, %llu rays\n", scene, target, r.achieved,
              r.estimated, static_cast<unsigned long long>(r.rays));
  EXPECT_GE(r.achieved, 0.5 * target) << scene << " " << target;
  EXPECT_LE(r.achieved, 2.0 * target) << scene << " " << target;
  EXPECT_GE(r.estimated, 0.5 * r.achieved) << scene << " " << target;
  EXPECT_LE(r.estimated, 2.0 * r.achieved) << scene << " " << target;
}

// fig5's soft shadows, no pixel auto: the pilot picks the threshold, the image meets it.
TEST(TargetScope, NestedShadowsEndNearAnImageTarget) {
  const Scene scene(Small("fig5", 64, 48));
  const Image reference =
      RenderWith(scene, Effect::kShadows, Method::kUniform, 4096, 0, TargetScope::kImage, 1)
          .film.ToImage();
  for (float target : {3e-6f, 1e-6f}) {
    const Reached r = Measure(
        RenderWith(scene, Effect::kShadows, Method::kAuto, 1024, target, TargetScope::kImage),
        reference);
    ExpectNearTheTarget(r, target, "fig5");
  }
}

// The pixel scope's promise is every pixel's: the image then ends far below the target, and
// spends more rays for it than the image scope at the same target.
TEST(TargetScope, PixelScopeEndsFarBelowTheTargetForMoreRays) {
  const Scene scene(Small("fig5", 64, 48));
  const Image reference =
      RenderWith(scene, Effect::kShadows, Method::kUniform, 4096, 0, TargetScope::kImage, 1)
          .film.ToImage();
  const float target = 3e-6f;
  const Reached pixel =
      Measure(RenderWith(scene, Effect::kShadows, Method::kAuto, 1024, target, TargetScope::kPixel),
              reference);
  const Reached image =
      Measure(RenderWith(scene, Effect::kShadows, Method::kAuto, 1024, target, TargetScope::kImage),
              reference);
  std::printf("fig5 target %g: pixel scope %.3g with %llu rays, image scope %.3g with %llu\n",
              target, pixel.achieved, static_cast<unsigned long long>(pixel.rays), image.achieved,
              static_cast<unsigned long long>(image.rays));
  EXPECT_LT(pixel.achieved, 0.4 * target);
  EXPECT_GT(pixel.rays, image.rays);
}

// The pixel auto passes: fig3's antialiasing against a stratified reference.
TEST(TargetScope, PixelAutoEndsNearAnImageTarget) {
  SceneDescription d = Small("fig3", 64, 48);
  const Scene scene(d);
  const Image reference =
      RenderWith(scene, Effect::kAa, Method::kStratified, 4096, 0, TargetScope::kImage, 1)
          .film.ToImage();
  for (float target : {3e-5f, 1e-5f}) {
    const Reached r =
        Measure(RenderWith(scene, Effect::kAa, Method::kAuto, 1024, target, TargetScope::kImage),
                reference);
    ExpectNearTheTarget(r, target, "fig3");
  }
}

// Interrupted before it starts: a black image marked cancelled, no pass after the pilot.
TEST(TargetScope, NestedPassesStopAtACancel) {
  const Scene scene(Small("fig5", 32, 24));
  RenderOptions options;
  options.settings = scene.description().render;
  options.settings.shadows = {Method::kAuto, 256};
  const std::atomic<bool> cancel{true};
  options.cancel = &cancel;
  const RenderResult r = Render(scene, options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.pixels_done, 0u);
}

TEST(TargetScope, SceneKeyFlagAndStatsSpellIt) {
  EXPECT_EQ(ParseSceneText(R"({"render": {"target_scope": "pixel"}})", "scene.json", ".")
                .render.target_scope,
            TargetScope::kPixel);
  EXPECT_EQ(ParseSceneText(R"({"render": {}})", "scene.json", ".").render.target_scope,
            TargetScope::kImage);
  const std::string bad = testing::ErrorOf(
      [] { ParseSceneText(R"({"render": {"target_scope": "frame"}})", "scene.json", "."); });
  EXPECT_NE(bad.find("scene.json:1:29"), std::string::npos) << bad;
  EXPECT_NE(bad.find("unknown target scope \"frame\"; target scopes are \"image\", \"pixel\""),
            std::string::npos)
      << bad;

  const auto folder = testing::FreshFolder("target_scope_cli");
  const auto run = testing::RunCli(
      "render builtin:fig5 --width 16 --height 12 --shadows auto --target-scope pixel -q -o '' "
      "--stats '" +
          (folder / "stats.json").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json stats = nlohmann::json::parse(testing::ReadText(folder / "stats.json"));
  EXPECT_EQ(stats["settings"]["target_scope"], "pixel");
  const auto wrong = testing::RunCli(
      "render builtin:fig5 --width 16 --height 12 --shadows auto --target-scope frame -q -o ''",
      folder);
  EXPECT_NE(wrong.exit_code, 0);
  EXPECT_NE(wrong.err.find("--target-scope"), std::string::npos) << wrong.err;
}

}  // namespace
}  // namespace adaptrace
