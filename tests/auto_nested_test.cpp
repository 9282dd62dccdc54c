// `auto` in the nested domains (--shadows auto, --glossy auto), rendered: unbiased against a
// converged uniform render, the certificate that spares lit points their rays, the gates that
// keep the hard cases' features, determinism, and the error estimate in the stats.

#include <adaptrace/render/nested_auto.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <tuple>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::SameBits;

SceneDescription Small(const std::string& builtin, int width, int height) {
  SceneDescription scene = MakeBuiltinScene(builtin);
  scene.image = {width, height};
  return scene;
}

RenderResult RenderEffect(const Scene& scene, Effect effect, Method method, int rays,
                          float target = kDefaultTargetError, int threads = 2, int tile = 16,
                          TargetScope scope = TargetScope::kImage) {
  RenderOptions options;
  options.settings = scene.description().render;
  options.settings[effect] = {method, rays};
  options.settings.target_error = target;
  options.settings.target_scope = scope;
  options.seed = 11;
  options.threads = threads;
  options.tile_size = tile;
  return Render(scene, options);
}

double RelMse(const RenderResult& render, const RenderResult& reference) {
  return RelativeMse(render.film.ToImage(), reference.film.ToImage());
}

// The mean of channel c over the image.
double ImageMean(const Film& film) {
  double sum = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) sum += MaxComponent(film.colour(x, y));
  return sum / (film.width() * film.height());
}

TEST(NestedAutoSettings, TargetScalesWithTheCameraSamplesAPixelAverages) {
  RenderSettings s;
  s.shadows = {Method::kAuto, 256};
  s.target_error = 1e-4f;
  EXPECT_EQ(FewestCameraSamples(s), 1);
  EXPECT_FLOAT_EQ(NestedAutoSettings(s, Effect::kShadows).target_error, 1e-4f);
  s.aa = {Method::kStratified, 16};
  EXPECT_EQ(FewestCameraSamples(s), 16);
  EXPECT_FLOAT_EQ(NestedAutoSettings(s, Effect::kShadows).target_error, 16e-4f);
  s.aa = {Method::kAuto, 256};  // the pixel's own estimate sees the nested noise: half each
  EXPECT_FLOAT_EQ(NestedAutoSettings(s, Effect::kShadows).target_error, 8e-4f);
  const AutoSettings a = NestedAutoSettings(s, Effect::kShadows);
  EXPECT_EQ(a.min_samples, 16);
  EXPECT_EQ(a.max_samples, 256);
  EXPECT_EQ(a.gated_samples, 64);
}

// Nothing between the floor and the light: every point is certified lit and needs no ray,
// and the image is uniform's wherever uniform sees no occluder (the exact irradiance).
TEST(ShadowsAuto, UnblockedLightNeedsNoShadowRays) {
  SceneDescription d = testing::LightScene(false);
  d.quads.push_back({{-20, -1, 20}, {40, 0, 0}, {0, 0, -40}, 0});  // a floor under the camera
  d.camera.target = {0, -1, -1};
  const Scene scene(d);
  const RenderResult automatic = RenderEffect(scene, Effect::kShadows, Method::kAuto, 64);
  const RenderResult uniform = RenderEffect(scene, Effect::kShadows, Method::kUniform, 64);
  EXPECT_EQ(automatic.rays().shadow, 0u);
  EXPECT_GT(uniform.rays().shadow, 0u);
  EXPECT_GT(automatic.counts.effect(Effect::kShadows).points, 0u);
  EXPECT_TRUE(SameBits(automatic.film, uniform.film));
}

// fig5's penumbrae: auto at a small target converges to the uniform reference, with fewer
// shadow rays than uniform spends for the same maximum, and its estimate in the stats.
TEST(ShadowsAuto, ConvergesToTheUniformReferenceWithFewerRays) {
  const Scene scene(Small("fig5", 48, 36));
  const RenderResult reference = RenderEffect(scene, Effect::kShadows, Method::kUniform, 1024);
  const RenderResult uniform = RenderEffect(scene, Effect::kShadows, Method::kUniform, 256);
  const RenderResult automatic = RenderEffect(scene, Effect::kShadows, Method::kAuto, 1024, 1e-5f);
  const double error = RelMse(automatic, reference), uniform_error = RelMse(uniform, reference);
  std::printf("fig5: auto relMSE %.3g with %llu shadow rays; uniform 256 %.3g with %llu\n", error,
              static_cast<unsigned long long>(automatic.rays().shadow), uniform_error,
              static_cast<unsigned long long>(uniform.rays().shadow));
  EXPECT_LT(error, 1e-4);
  EXPECT_NEAR(ImageMean(automatic.film), ImageMean(reference.film),
              0.002 * ImageMean(reference.film));
  EXPECT_LT(automatic.rays().shadow, uniform.rays().shadow);
  ASSERT_TRUE(automatic.film.tracks_error_estimate());
  const double estimate = automatic.film.MeanNestedErrorEstimate(Effect::kShadows);
  EXPECT_GT(estimate, 0);
  EXPECT_LT(estimate, 1e-4);
}

TEST(NestedAuto, BitIdenticalForOneAndTwoThreadsAndAnyTileSize) {
  for (const auto& [name, effect] :
       {std::tuple{"fig5", Effect::kShadows}, std::tuple{"fig7", Effect::kGlossy}}) {
    const Scene scene(Small(name, 24, 18));
    const RenderResult a = RenderEffect(scene, effect, Method::kAuto, 256, 1e-4f, 1, 16);
    const RenderResult b = RenderEffect(scene, effect, Method::kAuto, 256, 1e-4f, 2, 5);
    EXPECT_TRUE(SameBits(a.film, b.film)) << name;
    EXPECT_EQ(a.rays().total(), b.rays().total()) << name;
    EXPECT_EQ(a.counts.effect(effect).estimated_error, b.counts.effect(effect).estimated_error);
  }
}

// (Every point held to the target: --target-scope pixel.)
TEST(GlossyAuto, ConvergesToTheUniformReferenceFasterThanUniform) {
  const Scene scene(Small("fig7", 48, 36));
  const RenderResult reference = RenderEffect(scene, Effect::kGlossy, Method::kUniform, 1024);
  const RenderResult uniform = RenderEffect(scene, Effect::kGlossy, Method::kUniform, 256);
  const RenderResult automatic =
      RenderEffect(scene, Effect::kGlossy, Method::kAuto, 1024, 1e-5f, 2, 16, TargetScope::kPixel);
  const double error = RelMse(automatic, reference), uniform_error = RelMse(uniform, reference);
  const uint64_t auto_rays = automatic.counts.effect(Effect::kGlossy).rays;
  const uint64_t uniform_rays = uniform.counts.effect(Effect::kGlossy).rays;
  std::printf("fig7: auto relMSE %.3g with %llu glossy rays; uniform 256 %.3g with %llu\n", error,
              static_cast<unsigned long long>(auto_rays), uniform_error,
              static_cast<unsigned long long>(uniform_rays));
  EXPECT_LT(error, 2e-5);
  EXPECT_NEAR(ImageMean(automatic.film), ImageMean(reference.film),
              0.003 * ImageMean(reference.film));
  // A quarter of uniform's error for less than twice its rays: more than uniform would buy
  // with those rays (its relMSE falls as N^-1.3 here).
  EXPECT_LT(error, uniform_error / 4);
  EXPECT_LT(auto_rays, 2 * uniform_rays);
}

TEST(NestedAuto, StatsCarryEachEffectsEstimate) {
  const auto folder = testing::FreshFolder("nested_auto_cli");
  const auto run = testing::RunCli(
      "render builtin:fig5 --width 16 --height 12 --shadows auto --glossy auto "
      "--target-error 1e-3 -q -o '' --stats '" +
          (folder / "stats.json").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json stats = nlohmann::json::parse(testing::ReadText(folder / "stats.json"));
  EXPECT_EQ(stats["effects"]["shadows"]["method"], "auto");
  EXPECT_TRUE(stats["effects"]["shadows"]["estimated_relmse"].is_number());
  EXPECT_TRUE(stats["effects"]["glossy"]["estimated_relmse"].is_number());
  EXPECT_TRUE(stats["estimated_relmse"].is_number());
}

}  // namespace
}  // namespace adaptrace

namespace adaptrace {
namespace {

// The nested hard cases: thin wires under an area light (shadows), a small bright light in
// a rough floor's lobe (glossy). Auto keeps the feature; the paper's method, beside it, is
// printed.
TEST(NestedAuto, KeepsTheFeatureOfTheHardCases) {
  for (const auto& [name, effect] :
       {std::tuple{"wires", Effect::kShadows}, std::tuple{"glint", Effect::kGlossy}}) {
    SceneDescription with = MakeBuiltinScene(name),
                     without = MakeBuiltinScene(std::string(name) + "-featureless");
    with.image = without.image = {64, 48};
    const Scene scene(with), twin(without);
    const RenderResult reference = RenderEffect(scene, effect, Method::kUniform, 1024);
    const RenderResult featureless = RenderEffect(twin, effect, Method::kUniform, 1024);
    const RenderResult paper = RenderEffect(scene, effect, with.render[effect].method, 256);
    const RenderResult automatic = RenderEffect(scene, effect, Method::kAuto, 256);
    const double kept = testing::FeatureKept(automatic.film, reference.film, featureless.film);
    const double paper_kept = testing::FeatureKept(paper.film, reference.film, featureless.film);
    std::printf("%s: auto keeps %.4f of the feature (%llu rays), %s %.4f (%llu)\n", name, kept,
                static_cast<unsigned long long>(automatic.counts.effect(effect).rays),
                std::string(MethodName(effect, with.render[effect].method)).c_str(), paper_kept,
                static_cast<unsigned long long>(paper.counts.effect(effect).rays));
    EXPECT_GE(kept, 0.98) << name;
    EXPECT_LE(kept, 1.02) << name;
  }
}

}  // namespace
}  // namespace adaptrace

namespace adaptrace {
namespace {

// builtin:lights (a triangle light, a spot, a directional light and an environment): shadows
// auto goes through the triangle light's certificates and stopping, and converges to the
// uniform reference.
TEST(ShadowsAuto, TriangleLightsConvergeToTheUniformReference) {
  SceneDescription d = MakeBuiltinScene("lights");
  d.image = {40, 30};
  ASSERT_FALSE(d.triangle_lights.empty());
  const Scene scene(d);
  RenderOptions options;
  options.settings = d.render;
  options.settings.shadows = {Method::kUniform, 1024};
  options.threads = 2;
  options.seed = 5;
  const RenderResult reference = Render(scene, options);
  options.settings.shadows = {Method::kAuto, 1024};
  options.settings.target_error = 1e-5f;
  const RenderResult automatic = Render(scene, options);
  double sum_auto = 0, sum_reference = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      sum_auto += MaxComponent(automatic.film.colour(x, y)),
          sum_reference += MaxComponent(reference.film.colour(x, y));
  EXPECT_NEAR(sum_auto, sum_reference, 0.005 * sum_reference);
  EXPECT_LT(RelativeMse(automatic.film.ToImage(), reference.film.ToImage()), 1e-4);
  EXPECT_LT(automatic.rays().shadow, reference.rays().shadow);
}

}  // namespace
}  // namespace adaptrace
