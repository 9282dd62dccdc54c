// The paper's adaptive methods (sections 3-6) on tiny scenes whose answers are known: a
// flat region gets only the test rays (FUM/TUM 5, SQM 4, adaptive motion 5, FPM/TPM the 4
// corner rays, adaptive glossy 4), and a lobe that sees an edge is refined.
// (The shared rules on synthetic domains: adaptive_rules_test.cpp; each method on fake
// domains: adaptive_fake_domain_test.cpp; against closed forms: adaptive_unbiased_test.cpp.)
//
// Statistics: fixed seeds, not tuned; where a count depends on where random samples land,
// the scene makes the unwanted outcome improbable (< 1e-3 per pixel) or the test bounds a
// fraction by kSigmas binomial standard errors.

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

using testing::Describe;
using testing::Emitter;
using testing::kGrey;
using testing::kLight;
using testing::kSigmas;
using testing::PointAt;
using testing::RenderWith;
using testing::SameBits;

// ----------------------------------------------------------------------------------------
// A flat region gets only the test rays.

// A view filled by one colour: the background, or an emitter quad in front of the camera
// that moves in its own plane (so it stays flat over the shutter).
constexpr Rgb kFlat{0.3f, 0.6f, 0.9f};
SceneDescription FlatScene(bool emitter_quad) {
  SceneDescription d = testing::EmptyScene(4, 4);
  if (emitter_quad) {
    d.materials = {Emitter(kFlat)};
    // Its diagonal (x + y = -0.3) misses the pixel centres (see FlatRegion).
    d.quads.push_back({{-10, -10.3f, -2}, {20, 0, 0}, {0, 20, 0}, 0, {1, 0, 0}});
  } else {
    d.background = kFlat;
  }
  return d;
}

struct PixelMethodCase {
  std::string name;
  EffectSettings aa, motion;
  uint32_t camera_rays;  // of a flat pixel
};
void PrintTo(const PixelMethodCase& c, std::ostream* os) { *os << c.name; }

class FlatPixel : public ::testing::TestWithParam<PixelMethodCase> {};

TEST_P(FlatPixel, GetsOnlyTheTestRaysAndTheFlatColour) {
  for (bool quad : {false, true}) {
    const Scene scene(FlatScene(quad));
    RenderSettings settings;
    settings.aa = GetParam().aa;
    settings.motion = GetParam().motion;
    for (uint64_t seed : {1, 2}) {
      const RenderResult r = RenderWith(scene, settings, seed);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          const std::string where = fmt::format("{} pixel {},{} seed {}",
                                                quad ? "emitter quad" : "background", x, y, seed);
          EXPECT_EQ(r.film.rays(x, y).camera, GetParam().camera_rays) << where;
          EXPECT_FLOAT_EQ(r.film.colour(x, y).x, kFlat.x) << where;
          EXPECT_FLOAT_EQ(r.film.colour(x, y).y, kFlat.y) << where;
          EXPECT_FLOAT_EQ(r.film.colour(x, y).z, kFlat.z) << where;
          for (Effect e : {Effect::kAa, Effect::kMotion}) {
            if (!r.film.tracks(e)) continue;
            EXPECT_EQ(r.film.effect(e, x, y).points, 1u) << EffectName(e) << " " << where;
            EXPECT_EQ(r.film.effect(e, x, y).rays, GetParam().camera_rays) << where;
            EXPECT_EQ(r.film.effect(e, x, y).refined, 0u) << EffectName(e) << " " << where;
          }
        }
      EXPECT_EQ(r.counts.rays.camera, 16u * GetParam().camera_rays);
      EXPECT_EQ(r.counts.effect(Effect::kAa).refined + r.counts.effect(Effect::kMotion).refined,
                0u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, FlatPixel,
    ::testing::Values(PixelMethodCase{"Fum", {Method::kFum, 64}, {}, 5},
                      PixelMethodCase{"Tum", {Method::kTum, 64}, {}, 5},
                      PixelMethodCase{"Sqm", {Method::kSqm, 64, 0.05f, 3, false}, {}, 4},
                      PixelMethodCase{"SqmReuse", {Method::kSqm, 64, 0.05f, 3, true}, {}, 4},
                      PixelMethodCase{"SqmDepth4", {Method::kSqm, 64, 0.05f, 4, false}, {}, 4},
                      PixelMethodCase{"AdaptiveMotion", {}, {Method::kAdaptive, 64}, 5},
                      PixelMethodCase{"AdaptiveMotionWithUniformAa",
                                      {Method::kUniform, 3},
                                      {Method::kAdaptive, 64},
                                      5}),
    [](const auto& info) { return info.param.name; });

// Soft shadows at one shading point through DirectLighting, under testing::kLight with its
// occluder: from (-3, 0, 0) all of the light is visible, from (5, 0, 0) none of it, from
// (0, 0, 0) half.
const Vec3 kUp{0, 1, 0};
const Vec3 kLitPoint{-3, 0, 0}, kUmbraPoint{5, 0, 0}, kPenumbraPoint{0, 0, 0};

SceneDescription OccluderScene() { return testing::LightScene(true); }

class PenumbraTest : public ::testing::TestWithParam<Method> {};

TEST_P(PenumbraTest, FullyLitPointShootsOnlyTheFourCornerRaysAndIsUniformsExactAnswer) {
  const Scene scene(OccluderScene());
  const ShadingPoint sp = PointAt(kLitPoint, kUp, scene.material(0));
  const Rgb exact = kGrey.diffuse / kPi * QuadLightIrradiance(kLight, sp.point, sp.normal);
  ASSERT_GT(exact.x, 0.01f);
  constexpr int kRays = 64;
  const DirectLighting adaptive(scene, {GetParam(), kRays, 0.01f});
  const DirectLighting uniform(scene, {Method::kUniform, kRays});
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    PixelCounts counts, uniform_counts;
    const Rgb radiance = adaptive.Estimate(sp, RandomStream(seed), counts);
    const Rgb reference = uniform.Estimate(sp, RandomStream(seed), uniform_counts);
    EXPECT_EQ(counts.rays.shadow, 4u) << "seed " << seed;
    const auto& shadows = counts.effect(Effect::kShadows);
    EXPECT_EQ(shadows.points, 1u);
    EXPECT_EQ(shadows.rays, 4u);
    EXPECT_EQ(shadows.refined, 0u);
    EXPECT_EQ(shadows.max_rays_per_point, 4u);
    EXPECT_FLOAT_EQ(radiance.x, exact.x);
    EXPECT_FLOAT_EQ(radiance.y, exact.y);
    EXPECT_FLOAT_EQ(radiance.z, exact.z);
    EXPECT_TRUE(SameBits(radiance, reference))
        << Describe(radiance) << " vs uniform " << Describe(reference) << ", seed " << seed;
    EXPECT_EQ(uniform_counts.rays.shadow, uint32_t{kRays});
  }
}

TEST_P(PenumbraTest, UmbraPointShootsOnlyTheFourCornerRaysAndIsExactlyBlack) {
  const Scene scene(OccluderScene());
  const ShadingPoint sp = PointAt(kUmbraPoint, kUp, scene.material(0));
  ASSERT_TRUE(QuadLightReaches(kLight, sp.point, sp.normal));
  const DirectLighting adaptive(scene, {GetParam(), 64, 0.01f});
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    PixelCounts counts;
    const Rgb radiance = adaptive.Estimate(sp, RandomStream(seed), counts);
    EXPECT_EQ(counts.rays.shadow, 4u);
    EXPECT_EQ(counts.effect(Effect::kShadows).points, 1u);
    EXPECT_EQ(counts.effect(Effect::kShadows).rays, 4u);
    EXPECT_EQ(counts.effect(Effect::kShadows).refined, 0u);
    EXPECT_EQ(radiance.x, 0.0f);
    EXPECT_EQ(radiance.y, 0.0f);
    EXPECT_EQ(radiance.z, 0.0f);
  }
}

// In the penumbra: FPM shoots the corners plus the full N; TPM the corners plus 8, 16, ...
// (doubling from the first 4), never more than N.
TEST_P(PenumbraTest, PenumbraPointIsRefinedWithinTheBound) {
  const Scene scene(OccluderScene());
  const ShadingPoint sp = PointAt(kPenumbraPoint, kUp, scene.material(0));
  constexpr int kRays = 64;
  const DirectLighting adaptive(scene, {GetParam(), kRays, 0.01f});
  const std::set<uint32_t> allowed = GetParam() == Method::kFpm
                                         ? std::set<uint32_t>{4 + kRays}
                                         : std::set<uint32_t>{4 + 8, 4 + 16, 4 + 32, 4 + 64};
  std::set<uint32_t> seen;
  for (uint64_t seed = 1; seed <= 32; ++seed) {
    PixelCounts counts;
    const Rgb radiance = adaptive.Estimate(sp, RandomStream(seed), counts);
    EXPECT_EQ(counts.effect(Effect::kShadows).refined, 1u);
    EXPECT_EQ(counts.effect(Effect::kShadows).rays, counts.rays.shadow);
    EXPECT_TRUE(allowed.count(counts.rays.shadow)) << counts.rays.shadow << " rays, seed " << seed;
    EXPECT_GT(radiance.x, 0.0f);
    seen.insert(counts.rays.shadow);
  }
  RecordProperty("penumbra_ray_counts", fmt::format("{}", fmt::join(seen, " ")));
}

INSTANTIATE_TEST_SUITE_P(Methods, PenumbraTest, ::testing::Values(Method::kFpm, Method::kTpm),
                         [](const auto& info) {
                           return std::string(MethodName(Effect::kShadows, info.param));
                         });

// A glossy floor (no diffuse) under a uniform environment of radiance 1 and nothing else:
// every lobe sample sees 1, so the test's 4 rays agree and the estimate is exactly kr.
// With an emitter over half of the sky, the lobe sees an edge and is refined.
SceneDescription GlossyFloorScene(bool half_sky_emitter) {
  SceneDescription d = testing::EmptyScene();
  d.materials = {Material{.name = "glossy",
                          .diffuse = Rgb(0.0f),
                          .reflective = Rgb(0.7f, 0.5f, 0.3f),
                          .roughness = 0.5f}};
  d.quads.push_back({{-50, 0, -53}, {0, 0, 100}, {100, 0, 0}, 0});  // floor; diagonal off 0
  if (half_sky_emitter) {
    d.materials.push_back(Emitter());
    d.quads.push_back({{0, 5, -50}, {50, 0, 0}, {0, 0, 100}, 1});  // x >= 0, above the floor
  } else {
    d.background = Rgb(1.0f);
  }
  return d;
}

Rgb GlossyAt(const Scene& scene, const EffectSettings& glossy, uint64_t seed, PixelCounts& counts) {
  RenderSettings settings;
  settings.glossy = glossy;
  Ray ray;
  ray.origin = {0, 1, 0};
  ray.direction = {0, -1, 0};  // the mirror direction is straight up
  return Integrator(scene, settings).Li(ray, {}, RandomStream(seed), counts);
}

TEST(AdaptiveGlossy, UniformEnvironmentGetsOnlyTheFourTestRays) {
  const Scene scene(GlossyFloorScene(false));
  const Rgb kr = scene.material(0).reflective;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    PixelCounts counts;
    const Rgb radiance = GlossyAt(scene, {Method::kAdaptive, 64, 0.05f}, seed, counts);
    EXPECT_EQ(counts.rays.reflection, 4u) << "seed " << seed;
    EXPECT_EQ(counts.effect(Effect::kGlossy).points, 1u);
    EXPECT_EQ(counts.effect(Effect::kGlossy).rays, 4u);
    EXPECT_EQ(counts.effect(Effect::kGlossy).refined, 0u);
    EXPECT_FLOAT_EQ(radiance.x, kr.x);
    EXPECT_FLOAT_EQ(radiance.y, kr.y);
    EXPECT_FLOAT_EQ(radiance.z, kr.z);
  }
}

TEST(AdaptiveGlossy, LobeSeeingAnEdgeIsRefinedByDoublingUpToTheMaximum) {
  const Scene scene(GlossyFloorScene(true));
  constexpr int kRays = 64, kSeeds = 64;
  int refined = 0;
  std::set<uint32_t> seen;
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    PixelCounts counts;
    GlossyAt(scene, {Method::kAdaptive, kRays, 0.05f}, seed, counts);
    const auto& glossy = counts.effect(Effect::kGlossy);
    EXPECT_EQ(glossy.points, 1u);
    EXPECT_EQ(glossy.rays, counts.rays.reflection);
    if (glossy.refined) {
      ++refined;
      EXPECT_TRUE(std::set<uint32_t>({8, 16, 32, 64}).count(glossy.rays)) << glossy.rays;
    } else {
      EXPECT_EQ(glossy.rays, 4u);
    }
    seen.insert(glossy.rays);
    // eps = 0: the doubling never settles, so a refined point takes exactly the maximum.
    PixelCounts exhaustive;
    GlossyAt(scene, {Method::kAdaptive, kRays, 0.0f}, seed, exhaustive);
    EXPECT_EQ(exhaustive.effect(Effect::kGlossy).rays,
              exhaustive.effect(Effect::kGlossy).refined ? uint32_t{kRays} : 4u);
  }
  // Each lobe ray sees the emitter with some probability p near 1/2; the test misses the
  // edge only when all 4 agree: p^4 + (1-p)^4, about 1/8. Demand far more than half.
  EXPECT_GT(refined, kSeeds / 2) << "refined at " << refined << " of " << kSeeds << " seeds";
  RecordProperty("glossy_refined_of_64", refined);
  RecordProperty("glossy_ray_counts", fmt::format("{}", fmt::join(seen, " ")));
}

}  // namespace
}  // namespace adaptrace
