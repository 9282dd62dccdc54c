// Every adaptive method end to end on a scene with every effect: the bound on rays of each,
// and every method of every effect deterministic for a seed at any thread count and tile
// size, the film's per-pixel counts summing to the render's totals; and the settings that
// cannot work together.
// (The shared rules on synthetic domains: adaptive_rules_test.cpp; each method on fake
// domains: adaptive_fake_domain_test.cpp; against closed forms: adaptive_unbiased_test.cpp.)

#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/render/camera.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::Emitter;
using testing::ExpectFilmSumsToTotals;
using testing::RenderWith;
using testing::SameBits;

// ----------------------------------------------------------------------------------------
// Every method of every effect: deterministic for a seed at any thread count and
// tile size; the film's per-pixel counts sum to the totals.

// A quad light over a floor with a specular lobe, a glossy sphere, a moving diffuse sphere,
// an emitter panel behind them for the glossy sphere to reflect, a thin lens.
SceneDescription AllEffectsScene() {
  SceneDescription d = testing::EmptyScene(24, 18);
  d.camera = {.eye = {0, 1.2f, 3.5f},
              .target = {0, 0.4f, 0},
              .up = {0, 1, 0},
              .vertical_fov_degrees = 45,
              .aperture_radius = 0.05f,
              .focus_distance = 3.0f};
  d.background = Rgb(0.1f, 0.15f, 0.3f);
  d.ambient = Rgb(0.05f);
  d.max_depth = 3;
  d.materials = {
      Material{.name = "floor", .diffuse = Rgb(0.7f), .specular = Rgb(0.2f), .shininess = 20},
      Material{.name = "glossy", .diffuse = Rgb(0.1f), .reflective = Rgb(0.7f), .roughness = 0.3f},
      Material{.name = "red", .diffuse = Rgb(0.8f, 0.2f, 0.2f)}, Emitter(Rgb(2.0f, 1.5f, 1.0f))};
  d.quads.push_back({{-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, 0});
  d.spheres.push_back({{-0.6f, 0.5f, 0}, 0.5f, 1});
  d.spheres.push_back({{0.6f, 0.35f, 0.4f}, 0.35f, 2, {0.6f, 0, 0}});
  d.quads.push_back({{-2, 0, -2}, {2, 0, 0}, {0, 1.5f, 0}, 3});  // panel behind, x in [-2, 0]
  d.quad_lights.push_back({{-0.5f, 2.5f, -0.5f}, {1, 0, 0}, {0, 0, 1}, Rgb(4.0f)});
  return d;
}

struct MethodCase {
  std::string name;
  Effect effect;
  Method method;
  bool reuse;
};
void PrintTo(const MethodCase& c, std::ostream* os) { *os << c.name; }

// Every method name of every effect, SQM in both modes.
std::vector<MethodCase> EveryMethod() {
  std::vector<MethodCase> cases;
  for (Effect e : kAllEffects)
    for (std::string_view name : MethodNames(e)) {
      const Method m = *ParseMethod(e, name);
      const std::string base = fmt::format("{}_{}", EffectName(e), name);
      cases.push_back({base, e, m, false});
      if (m == Method::kSqm) cases.push_back({base + "_reuse", e, m, true});
    }
  return cases;
}

TEST(EveryMethod, CoversTheMethodsOfTheBrief) {
  std::set<std::string> names;
  for (const MethodCase& c : EveryMethod()) names.insert(c.name);
  for (const char* name :
       {"aa_none",     "aa_uniform",     "aa_stratified",   "aa_sqm",          "aa_sqm_reuse",
        "aa_fum",      "aa_tum",         "shadows_hard",    "shadows_uniform", "shadows_sqm",
        "shadows_fpm", "shadows_tpm",    "glossy_mirror",   "glossy_uniform",  "glossy_adaptive",
        "motion_none", "motion_uniform", "motion_jittered", "motion_adaptive", "dof_none",
        "dof_uniform"})
    EXPECT_TRUE(names.count(name)) << name;
}

// All effects on, uniform and cheap, with the effect under test set to its method.
RenderSettings SettingsFor(const MethodCase& c) {
  RenderSettings settings;
  settings.aa = {Method::kUniform, 2};
  settings.shadows = {Method::kUniform, 3};
  settings.glossy = {Method::kUniform, 3};
  settings.motion = {Method::kUniform, 3};
  settings.dof = {Method::kUniform, 2};
  EffectSettings& tested = settings[c.effect];
  tested.method = c.method;
  tested.rays = 8;
  tested.sqm_depth = 2;
  tested.sqm_reuse = c.reuse;
  return settings;
}

class Determinism : public ::testing::TestWithParam<MethodCase> {};

TEST_P(Determinism, BitIdenticalFilmsForAnyThreadCountAndTileSize) {
  const MethodCase& c = GetParam();
  const Scene scene(AllEffectsScene());
  const RenderSettings settings = SettingsFor(c);
  ASSERT_NO_THROW(ValidateRenderSettings(settings, "test"));
  const RenderResult reference = RenderWith(scene, settings, 21, 1, 16);
  ExpectFilmSumsToTotals(reference);
  // The scene exercises the effect, and an adaptive method both refines and does not.
  const auto& counts = reference.counts.effect(c.effect);
  if (c.method != Method::kBaseline) {
    EXPECT_GT(counts.points, 0u);
  }
  if (IsAdaptive(c.method)) {
    EXPECT_GT(counts.refined, 0u);
    EXPECT_LT(counts.refined, counts.points);
  }
  for (const auto& [threads, tile] : {std::pair{2, 16}, std::pair{2, 7}, std::pair{1, 7}}) {
    const RenderResult other = RenderWith(scene, settings, 21, threads, tile);
    const std::string run = fmt::format("{} threads, tile {}", threads, tile);
    int different = 0;
    for (int y = 0; y < scene.camera().height(); ++y)
      for (int x = 0; x < scene.camera().width(); ++x) {
        different += !SameBits(reference.film.colour(x, y), other.film.colour(x, y));
        const auto& a = reference.film.rays(x, y);
        const auto& b = other.film.rays(x, y);
        ASSERT_TRUE(a.camera == b.camera && a.shadow == b.shadow && a.reflection == b.reflection &&
                    a.refraction == b.refraction)
            << run << " pixel " << x << "," << y;
        for (Effect e : kAllEffects) {
          ASSERT_EQ(reference.film.tracks(e), other.film.tracks(e));
          if (!reference.film.tracks(e)) continue;
          const auto& p = reference.film.effect(e, x, y);
          const auto& q = other.film.effect(e, x, y);
          ASSERT_TRUE(p.points == q.points && p.refined == q.refined && p.rays == q.rays &&
                      p.max_rays_per_point == q.max_rays_per_point)
              << run << " " << EffectName(e) << " pixel " << x << "," << y;
        }
      }
    EXPECT_EQ(different, 0) << run << ": pixels whose colour differs";
    EXPECT_EQ(other.rays().camera, reference.rays().camera) << run;
    EXPECT_EQ(other.rays().shadow, reference.rays().shadow) << run;
    EXPECT_EQ(other.rays().reflection, reference.rays().reflection) << run;
    for (Effect e : kAllEffects) {
      EXPECT_EQ(other.counts.effect(e).rays, reference.counts.effect(e).rays) << run;
      EXPECT_EQ(other.counts.effect(e).refined, reference.counts.effect(e).refined) << run;
      EXPECT_EQ(other.counts.effect(e).points, reference.counts.effect(e).points) << run;
    }
  }
  RecordProperty("effect_counts",
                 fmt::format("{} of {} points refined, {} rays, max {}", counts.refined,
                             counts.points, counts.rays, counts.max_rays_per_point));
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, Determinism, ::testing::ValuesIn(EveryMethod()),
                         [](const auto& info) { return info.param.name; });

// ----------------------------------------------------------------------------------------
// The ray bound, end to end (the rules on synthetic domains: adaptive_rules_test.cpp).

// End to end: with eps = 0 the doubling never settles, so every refined point takes exactly
// the maximum (+1 centre for TUM, +4 corners for TPM); with the default eps never more.
// Soft shadows may add one ray at a point whose samples all fell below its horizon (to the
// part of the light above it, direct_lighting.h): FPM and TPM then take 4 + N + 1.

struct BoundCase {
  std::string name;
  Effect effect;
  Method method;
  int rays;
  uint32_t test_rays;  // extra rays counted at a refined point beyond the N samples
  bool reuse = false;
  uint32_t horizon_ray = 0;  // 1 when a point may add the below-the-horizon ray
};
void PrintTo(const BoundCase& c, std::ostream* os) { *os << c.name; }

class RayBound : public ::testing::TestWithParam<BoundCase> {};

TEST_P(RayBound, RefinedPointsNeverExceedTheMaximumAndReachItWhenEpsIsZero) {
  const BoundCase& c = GetParam();
  const Scene scene(AllEffectsScene());
  const bool sqm = c.method == Method::kSqm;
  // The full count of a refined point, and the most any point may take.
  const uint32_t full = static_cast<uint32_t>(c.rays) + c.test_rays;
  const uint32_t bound =
      sqm ? static_cast<uint32_t>(SqmMaxSamples(2, c.reuse)) : full + c.horizon_ray;
  for (float eps : {0.0f, 0.05f}) {
    RenderSettings settings;
    settings[c.effect] = {c.method, c.rays, eps, 2, c.reuse};
    const RenderResult r = RenderWith(scene, settings, 7, 2);
    const auto& counts = r.counts.effect(c.effect);
    EXPECT_GT(counts.refined, 0u) << "eps " << eps;
    EXPECT_LT(counts.refined, counts.points) << "eps " << eps;
    EXPECT_LE(counts.max_rays_per_point, bound) << "eps " << eps;
    if (eps == 0 && !sqm) {
      EXPECT_GE(counts.max_rays_per_point, full);
    }
    // Per pixel: no camera-domain point beyond the bound.
    if (c.effect == Effect::kAa || c.effect == Effect::kMotion) {
      for (int y = 0; y < r.film.height(); ++y)
        for (int x = 0; x < r.film.width(); ++x) {
          ASSERT_LE(r.film.rays(x, y).camera, bound) << x << "," << y;
          if (eps == 0 && !sqm && r.film.effect(c.effect, x, y).refined) {
            ASSERT_EQ(r.film.rays(x, y).camera, full) << x << "," << y;
          }
        }
    }
    ExpectFilmSumsToTotals(r);
    RecordProperty(fmt::format("refined_eps{}", eps),
                   fmt::format("{} of {} points, max {} rays", counts.refined, counts.points,
                               counts.max_rays_per_point));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, RayBound,
    ::testing::Values(BoundCase{"AaFum", Effect::kAa, Method::kFum, 16, 1},
                      BoundCase{"AaTum", Effect::kAa, Method::kTum, 16, 1},
                      BoundCase{"AaTumMax20", Effect::kAa, Method::kTum, 20, 1},
                      BoundCase{"AaSqm", Effect::kAa, Method::kSqm, 16, 0},
                      BoundCase{"AaSqmReuse", Effect::kAa, Method::kSqm, 16, 0, true},
                      BoundCase{"ShadowsFpm", Effect::kShadows, Method::kFpm, 16, 4, false, 1},
                      BoundCase{"ShadowsTpm", Effect::kShadows, Method::kTpm, 16, 4, false, 1},
                      BoundCase{"ShadowsTpmMax20", Effect::kShadows, Method::kTpm, 20, 4, false, 1},
                      BoundCase{"ShadowsSqm", Effect::kShadows, Method::kSqm, 16, 0},
                      BoundCase{"ShadowsSqmReuse", Effect::kShadows, Method::kSqm, 16, 0, true},
                      BoundCase{"GlossyAdaptive", Effect::kGlossy, Method::kAdaptive, 16, 0},
                      BoundCase{"GlossyAdaptiveMax20", Effect::kGlossy, Method::kAdaptive, 20, 0},
                      BoundCase{"MotionAdaptive", Effect::kMotion, Method::kAdaptive, 16, 5}),
    [](const auto& info) { return info.param.name; });

// ----------------------------------------------------------------------------------------
// Settings that cannot work together or cannot be run.

std::string MessageOf(const RenderSettings& settings) {
  try {
    ValidateRenderSettings(settings, "scene.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidateRenderSettings, RejectsAdaptiveAntialiasingTogetherWithAdaptiveMotionBlur) {
  for (Method aa : {Method::kSqm, Method::kFum, Method::kTum}) {
    RenderSettings settings;
    settings.aa.method = aa;
    settings.motion.method = Method::kAdaptive;
    const std::string message = MessageOf(settings);
    EXPECT_EQ(message.rfind("scene.json", 0), 0u) << "'" << message << "'";
    EXPECT_NE(message.find("motion adaptive"), std::string::npos) << message;
    EXPECT_NE(message.find(MethodName(Effect::kAa, aa)), std::string::npos) << message;
  }
  // Either one alone is fine, with any method of the other.
  for (Method aa : {Method::kBaseline, Method::kUniform, Method::kStratified}) {
    RenderSettings settings;
    settings.aa.method = aa;
    settings.motion.method = Method::kAdaptive;
    EXPECT_EQ(MessageOf(settings), "") << MethodName(Effect::kAa, aa);
  }
  for (Method motion : {Method::kBaseline, Method::kUniform, Method::kJittered}) {
    RenderSettings settings;
    settings.aa.method = Method::kTum;
    settings.motion.method = motion;
    EXPECT_EQ(MessageOf(settings), "") << MethodName(Effect::kMotion, motion);
  }
}

TEST(ValidateRenderSettings, RejectsRayCountsOutsideOneToTheMaximum) {
  for (Effect e : kAllEffects) {
    for (int rays : {0, -1, -256, kMaxRaysPerPoint + 1, std::numeric_limits<int>::max()}) {
      RenderSettings settings;
      settings[e].method = Method::kUniform;
      settings[e].rays = rays;
      const std::string message = MessageOf(settings);
      EXPECT_EQ(message.rfind("scene.json", 0), 0u)
          << EffectName(e) << " rays " << rays << ": '" << message << "'";
      EXPECT_NE(message.find(std::to_string(rays)), std::string::npos) << message;
    }
    for (int rays : {1, 4, kMaxRaysPerPoint}) {
      RenderSettings settings;
      settings[e].rays = rays;
      EXPECT_EQ(MessageOf(settings), "") << EffectName(e) << " rays " << rays;
    }
  }
}

}  // namespace
}  // namespace adaptrace
