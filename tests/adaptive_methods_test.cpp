// The paper's adaptive methods (sections 3-6) on tiny scenes whose answers are known:
//   - a flat region gets only the test rays (FUM/TUM 5, SQM 4, adaptive motion 5, FPM/TPM
//     the 4 corner rays, adaptive glossy 4);
//   - an edge gets refined, by exactly the documented counts;
//   - the bound on rays of every adaptive method, end to end (the shared rules on synthetic
//     domains: adaptive_rules_test.cpp; each method on fake domains:
//     adaptive_fake_domain_test.cpp; against closed forms: adaptive_unbiased_test.cpp);
//   - FPM is uniform sampling, bit for bit, outside the penumbra, and a curved surface under
//     an unoccluded light is not a penumbra (its own horizon is not an occluder);
//   - a quad's diagonal through pixel centres leaves no hole (packets find what rays find);
//   - the motion test flags a pixel a moving object crosses, and not a static one;
//   - every method of every effect is deterministic for a seed at any thread count and
//     tile size, and the film's per-pixel counts sum to the render's totals.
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

using testing::Emitter;
using testing::ExpectFilmSumsToTotals;
using testing::FilmToPlane;
using testing::kGrey;
using testing::kLight;
using testing::kSigmas;
using testing::Moments;
using testing::PointAt;
using testing::RenderWith;
using testing::SameBits;

Material Black() { return Material{.name = "black", .diffuse = Rgb(0.0f)}; }

std::string Str(const Rgb& c) { return fmt::format("({}, {}, {})", c.x, c.y, c.z); }

// An emitter (radiance 1) covering the film right of the vertical line x = edge_x, on a
// black background.
SceneDescription VerticalEdgeScene(int width, int height, float edge_x) {
  SceneDescription d = testing::EmptyScene(width, height);
  d.materials = {Emitter()};
  const Camera camera(d.camera, width, height);
  const float depth = 0.5f * static_cast<float>(height);
  const float top = -1, bottom = static_cast<float>(height) + 1;
  const Vec3 corner = FilmToPlane(camera, {edge_x, top}, depth);
  d.quads.push_back({corner,
                     FilmToPlane(camera, {static_cast<float>(width) + 2, top}, depth) - corner,
                     FilmToPlane(camera, {edge_x, bottom}, depth) - corner, 0});
  return d;
}

// A one-pixel image of a bright background with a tiny black square (1e-4 of the pixel)
// around the pixel centre: the centre ray sees black, a random ray almost surely (1 - 1e-4)
// sees the background. The test of FUM/TUM always fires; SQM's four random rays miss it.
SceneDescription DarkSpeckScene(Rgb background = Rgb(1.0f)) {
  SceneDescription d = testing::EmptyScene(1, 1);
  d.background = background;
  d.materials = {Black()};
  constexpr float kHalf = 0.01f;  // the pixel spans [-1, 1]^2 at depth 1
  // Slightly off-centre, so that the quad's diagonal misses the centre ray (see FlatRegion).
  d.quads.push_back({{-kHalf, -1.2f * kHalf, -1}, {2 * kHalf, 0, 0}, {0, 2 * kHalf, 0}, 0});
  return d;
}

RenderSettings AaSettings(Method method, int rays, float eps = 0.05f, int depth = 3,
                          bool reuse = false) {
  RenderSettings settings;
  settings.aa = {method, rays, eps, depth, reuse};
  return settings;
}

// ----------------------------------------------------------------------------------------
// 1. A flat region gets only the test rays.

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
        << Str(radiance) << " vs uniform " << Str(reference) << ", seed " << seed;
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

// ----------------------------------------------------------------------------------------
// 2. An edge pixel gets refined.

// A column of pixels, each split by a vertical edge at x = 0.6 of the pixel: the centre
// (x = 0.5) sees black, 40% of the pixel is bright. FUM/TUM's test misses the edge only
// when all 4 random rays land on the centre's side: 0.6^4 = 13%.
constexpr int kColumn = 64;

TEST(EdgePixel, FumShootsTheCentrePlusNWhenRefinedAndCountsIt) {
  const Scene scene(VerticalEdgeScene(1, kColumn, 0.6f));
  constexpr int kRays = 32;
  const RenderResult r = RenderWith(scene, AaSettings(Method::kFum, kRays), 3);
  uint32_t refined = 0;
  for (int y = 0; y < kColumn; ++y) {
    const uint32_t rays = r.film.rays(0, y).camera;
    const bool was_refined = r.film.effect(Effect::kAa, 0, y).refined == 1;
    EXPECT_EQ(rays, was_refined ? 1u + kRays : 5u) << "row " << y;
    EXPECT_EQ(r.film.effect(Effect::kAa, 0, y).rays, rays);
    refined += was_refined;
  }
  EXPECT_EQ(r.counts.effect(Effect::kAa).refined, refined);
  EXPECT_EQ(r.counts.effect(Effect::kAa).max_rays_per_point, 1u + kRays);
  const double p = 1 - std::pow(0.6, 4);
  EXPECT_GT(refined, kColumn * p - kSigmas * std::sqrt(kColumn * p * (1 - p)));
  RecordProperty("fum_refined_of_64", static_cast<int>(refined));
}

TEST(EdgePixel, TumShootsTheCentrePlusAPowerOfTwoTimesFourOrNWhenRefined) {
  const Scene scene(VerticalEdgeScene(1, kColumn, 0.6f));
  for (int max : {64, 100}) {
    const RenderResult r = RenderWith(scene, AaSettings(Method::kTum, max), 3);
    std::set<uint32_t> allowed{5};
    for (int n = 8; n < max; n *= 2) allowed.insert(1 + n);
    allowed.insert(1 + max);
    uint32_t refined = 0;
    std::set<uint32_t> seen;
    for (int y = 0; y < kColumn; ++y) {
      const uint32_t rays = r.film.rays(0, y).camera;
      const bool was_refined = r.film.effect(Effect::kAa, 0, y).refined == 1;
      EXPECT_TRUE(allowed.count(rays)) << rays << " camera rays at row " << y << ", max " << max;
      EXPECT_EQ(was_refined, rays > 5) << "row " << y;
      refined += was_refined;
      seen.insert(rays);
    }
    EXPECT_EQ(r.counts.effect(Effect::kAa).refined, refined);
    EXPECT_LE(r.counts.effect(Effect::kAa).max_rays_per_point, 1u + max);
    const double p = 1 - std::pow(0.6, 4);
    EXPECT_GT(refined, kColumn * p - kSigmas * std::sqrt(kColumn * p * (1 - p)));
    RecordProperty(fmt::format("tum_{}_ray_counts", max), fmt::format("{}", fmt::join(seen, " ")));
  }
}

// A vertical edge exactly through the middle of every pixel: SQM's first four samples are
// black, bright, black, bright (quadrants 0..3), so all four differ from their mean 1/2 and
// split; each subquadrant is then flat. 4 + 16 samples, or 4 + 4 x 3 reusing the parents'.
TEST(EdgePixel, SqmSplitsEachQuadrantOnceOnAnEdgeThroughTheMiddle) {
  const Scene scene(VerticalEdgeScene(1, 16, 0.5f));
  for (bool reuse : {false, true}) {
    const RenderResult r = RenderWith(scene, AaSettings(Method::kSqm, 256, 0.05f, 3, reuse), 5);
    const uint32_t expected = reuse ? 16 : 20;
    for (int y = 0; y < 16; ++y) {
      EXPECT_EQ(r.film.rays(0, y).camera, expected) << "row " << y << " reuse " << reuse;
      EXPECT_EQ(r.film.effect(Effect::kAa, 0, y).refined, 1u);
      EXPECT_EQ(r.film.colour(0, y).x, 0.5f) << "row " << y;
    }
    EXPECT_EQ(r.counts.effect(Effect::kAa).refined, 16u);
    EXPECT_EQ(r.counts.effect(Effect::kAa).rays, 16u * expected);
  }
}

TEST(EdgePixel, SqmShootsMoreThanFourOnAnyEdgePixelItDetects) {
  const Scene scene(VerticalEdgeScene(1, kColumn, 0.6f));
  for (bool reuse : {false, true}) {
    const RenderResult r = RenderWith(scene, AaSettings(Method::kSqm, 256, 0.05f, 3, reuse), 3);
    uint32_t refined = 0;
    for (int y = 0; y < kColumn; ++y) {
      const uint32_t rays = r.film.rays(0, y).camera;
      const bool was_refined = r.film.effect(Effect::kAa, 0, y).refined == 1;
      EXPECT_EQ(was_refined, rays > 4) << "row " << y;
      EXPECT_LE(rays, static_cast<uint32_t>(SqmMaxSamples(3, reuse)));
      refined += was_refined;
    }
    // The right quadrants see the edge at 0.6: both samples there are black with
    // probability 0.2^2, so the pixel splits with probability 0.96.
    EXPECT_GT(refined, kColumn * 0.96 - kSigmas * std::sqrt(kColumn * 0.96 * 0.04));
    EXPECT_EQ(r.counts.effect(Effect::kAa).refined, refined);
  }
}

// The dark speck: FUM and TUM's test fires (centre black, random rays bright) with
// certainty; FUM shoots the full N. TUM's first doubling sees 8 bright rays, whose mean (1)
// equals the 4-ray mean, so it stops there: 9 camera rays and the colour exactly 1.
TEST(EdgePixel, TumStopsAtTheFirstDoublingWhoseMeanMovesLessThanEps) {
  const Scene scene(DarkSpeckScene());
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const RenderResult tum = RenderWith(scene, AaSettings(Method::kTum, 256), seed);
    EXPECT_EQ(tum.film.rays(0, 0).camera, 9u) << "seed " << seed;
    EXPECT_EQ(tum.film.effect(Effect::kAa, 0, 0).refined, 1u);
    EXPECT_EQ(tum.film.colour(0, 0).x, 1.0f) << "seed " << seed;
    const RenderResult fum = RenderWith(scene, AaSettings(Method::kFum, 64), seed);
    EXPECT_EQ(fum.film.rays(0, 0).camera, 65u) << "seed " << seed;
    EXPECT_EQ(fum.film.effect(Effect::kAa, 0, 0).refined, 1u);
    EXPECT_EQ(fum.film.colour(0, 0).x, 1.0f);
    // The paper's aliasing weakness: SQM's 4 random rays all miss the speck.
    const RenderResult sqm = RenderWith(scene, AaSettings(Method::kSqm, 256), seed);
    EXPECT_EQ(sqm.film.rays(0, 0).camera, 4u);
    EXPECT_EQ(sqm.film.effect(Effect::kAa, 0, 0).refined, 0u);
  }
}

// The same on a dimmer background, so that a mean divided by the wrong count would still
// differ from the previous one by more than eps (0.5 vs 0.25 at 4 -> 8).
TEST(EdgePixel, TumStopsOnADimBackgroundToo) {
  const Scene scene(DarkSpeckScene(Rgb(0.25f)));
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const RenderResult tum = RenderWith(scene, AaSettings(Method::kTum, 256), seed);
    EXPECT_EQ(tum.film.rays(0, 0).camera, 9u) << "seed " << seed;
    EXPECT_EQ(tum.film.colour(0, 0).x, 0.25f);
  }
}

// ----------------------------------------------------------------------------------------
// 3. The ray bound, end to end (the rules on synthetic domains: adaptive_rules_test.cpp).

// End to end: with eps = 0 the doubling never settles, so every refined point takes exactly
// the maximum (+1 centre for TUM, +4 corners for TPM); with the default eps never more.
// Soft shadows may add one ray at a point whose samples all fell below its horizon (to the
// part of the light above it, direct_lighting.h): FPM and TPM then take 4 + N + 1.
// All-effects scene below (section 8).
SceneDescription AllEffectsScene();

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
// 5. FPM is uniform sampling outside the penumbra.
//
// A floor seen from straight above (x from -1.5 to 1.5 over 24 columns), a 1 x 1 light at
// height 4 and a large occluder at height 2 over x >= 0. Floor points are fully lit for
// x < -1/2, in the umbra for x > 1/2 and in the penumbra between: columns 8..15.

SceneDescription PenumbraFloorScene() {
  SceneDescription d = testing::EmptyScene(24, 24);
  d.camera = {
      .eye = {0, 1.5f, 0}, .target = {0, 0, 0}, .up = {0, 0, -1}, .vertical_fov_degrees = 90};
  d.materials = {Material{
      .name = "floor", .diffuse = Rgb(0.8f, 0.7f, 0.6f), .specular = Rgb(0.3f), .shininess = 10}};
  // The floor's diagonal (x + z = -5) stays out of view: see FlatRegion below.
  d.quads.push_back({{-20, 0, -25}, {0, 0, 40}, {40, 0, 0}, 0});  // floor
  d.quads.push_back({{0, 2, -20}, {0, 0, 40}, {20, 0, 0}, 0});    // occluder over x >= 0
  d.quad_lights.push_back({{-0.5f, 4, -0.5f}, {1, 0, 0}, {0, 0, 1}, Rgb(5.0f)});
  return d;
}
bool InPenumbraColumn(int x) { return x >= 8 && x <= 15; }

RenderSettings ShadowSettings(Method method, int rays) {
  RenderSettings settings;
  settings.shadows = {method, rays, 0.01f};
  return settings;
}

TEST(FpmVersusUniform, BitIdenticalWhereverTheCornerTestDidNotRefine) {
  const Scene scene(PenumbraFloorScene());
  constexpr int kRays = 16;
  for (Method method : {Method::kFpm, Method::kTpm})
    for (uint64_t seed : {1, 2, 3}) {
      const RenderResult uniform = RenderWith(scene, ShadowSettings(Method::kUniform, kRays), seed);
      const RenderResult adaptive = RenderWith(scene, ShadowSettings(method, kRays), seed);
      int unrefined = 0;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
          const std::string where = fmt::format("{} pixel {},{} seed {}",
                                                MethodName(Effect::kShadows, method), x, y, seed);
          const auto& counts = adaptive.film.effect(Effect::kShadows, x, y);
          ASSERT_EQ(counts.points, 1u) << where;
          EXPECT_EQ(counts.refined, InPenumbraColumn(x) ? 1u : 0u) << where;
          EXPECT_EQ(uniform.film.rays(x, y).shadow, uint32_t{kRays}) << where;
          if (counts.refined) continue;
          ++unrefined;
          EXPECT_EQ(adaptive.film.rays(x, y).shadow, 4u) << where;
          EXPECT_TRUE(SameBits(adaptive.film.colour(x, y), uniform.film.colour(x, y)))
              << where << ": " << Str(adaptive.film.colour(x, y)) << " vs uniform "
              << Str(uniform.film.colour(x, y));
          if (x > 15) {
            EXPECT_EQ(adaptive.film.colour(x, y), Rgb(0.0f)) << where << " (umbra)";
          }
        }
      EXPECT_EQ(unrefined, 16 * 24);
      // FPM in the penumbra shoots the corners and the full N.
      if (method == Method::kFpm) {
        EXPECT_EQ(adaptive.counts.rays.shadow, 4u * 24 * 24 + uint64_t{kRays} * 8 * 24);
      }
    }
}

// A diffuse sphere under a large light with nothing between them: every point is fully lit.
// For most points the light is cut by the point's horizon, and a ray to a corner below the
// horizon runs into the sphere itself. That is the surface's own orientation (the exact
// irradiance accounts for it), not an occluder: the corner test must not call it a penumbra.
TEST(FpmVersusUniform, UnoccludedCurvedSurfaceIsFullyLitEverywhere) {
  SceneDescription d = testing::EmptyScene(32, 32);
  d.camera.eye = {0, 0, 4};
  d.camera.vertical_fov_degrees = 40;
  d.materials = {Material{.name = "white", .diffuse = Rgb(0.8f)}};
  d.spheres.push_back({{0, 0, 0}, 1, 0});
  d.quad_lights.push_back({{-2, 3, -2}, {4, 0, 0}, {0, 0, 4}, Rgb(2.0f)});  // faces down
  const Scene scene(d);
  constexpr int kRays = 16;
  const RenderResult uniform = RenderWith(scene, ShadowSettings(Method::kUniform, kRays), 1);
  for (Method method : {Method::kFpm, Method::kTpm}) {
    const RenderResult r = RenderWith(scene, ShadowSettings(method, kRays), 1);
    const auto& counts = r.counts.effect(Effect::kShadows);
    ASSERT_GT(counts.points, 100u);
    EXPECT_EQ(counts.refined, 0u) << MethodName(Effect::kShadows, method) << ": " << counts.refined
                                  << " of " << counts.points
                                  << " unoccluded points called penumbra";
    EXPECT_LE(counts.max_rays_per_point, 4u);
    int different = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x)
        different += !SameBits(r.film.colour(x, y), uniform.film.colour(x, y));
    EXPECT_EQ(different, 0) << "pixels that differ from uniform";
    RecordProperty(
        fmt::format("{}_shadow_rays", MethodName(Effect::kShadows, method)),
        fmt::format("{} vs uniform {}", r.counts.rays.shadow, uniform.counts.rays.shadow));
  }
}

// Inside the penumbra FPM shoots uniform's N samples: equal in expectation. The mean over
// the penumbra pixels, over seeds, agrees within kSigmas standard errors.
TEST(FpmVersusUniform, EqualInExpectationInsideThePenumbra) {
  const Scene scene(PenumbraFloorScene());
  constexpr int kRays = 16, kSeeds = 12;
  Moments fpm, uniform;
  int identical = 0, pixels = 0;
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const RenderResult u = RenderWith(scene, ShadowSettings(Method::kUniform, kRays), seed);
    const RenderResult f = RenderWith(scene, ShadowSettings(Method::kFpm, kRays), seed);
    double sum_u = 0, sum_f = 0;
    int count = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 8; x <= 15; ++x) {
        ASSERT_EQ(f.film.effect(Effect::kShadows, x, y).refined, 1u);
        sum_u += Luminance(u.film.colour(x, y)), sum_f += Luminance(f.film.colour(x, y));
        ++count;
        identical += SameBits(u.film.colour(x, y), f.film.colour(x, y));
        ++pixels;
      }
    uniform.Add(sum_u / count), fpm.Add(sum_f / count);
  }
  ASSERT_GT(uniform.mean(), 0.01);
  EXPECT_NEAR(fpm.mean(), uniform.mean(),
              kSigmas * std::hypot(fpm.standard_error(), uniform.standard_error()) + 1e-7);
  RecordProperty("penumbra_mean",
                 fmt::format("fpm {:.6f} +- {:.6f}, uniform {:.6f} +- {:.6f}", fpm.mean(),
                             fpm.standard_error(), uniform.mean(), uniform.standard_error()));
  RecordProperty("penumbra_pixels_bit_identical", fmt::format("{} of {}", identical, pixels));
}

// A flat, lit floor whose quad diagonal (x = -z) passes exactly through pixel centres: every
// pixel must see the floor. Camera rays of one-ray-per-pixel renders are traced as 8-wide
// packets, which must find the same hits as single rays (Embree's packet quad test is not
// watertight on the diagonal unless the scene is built robust).
TEST(FlatRegion, EveryPixelSeesAFloorWhoseDiagonalCrossesPixelCentres) {
  SceneDescription d = PenumbraFloorScene();
  d.quads = {{{-20, 0, -20}, {0, 0, 40}, {40, 0, 0}, 0}};  // no occluder; diagonal x = -z
  const Scene scene(d);
  for (Method method : {Method::kBaseline, Method::kUniform, Method::kFpm}) {
    const RenderResult r = RenderWith(scene, ShadowSettings(method, 4), 1);
    int holes = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const bool shaded = r.film.rays(x, y).shadow > 0 && Luminance(r.film.colour(x, y)) > 0;
        if (!shaded) {
          ++holes;
          ADD_FAILURE() << MethodName(Effect::kShadows, method) << ": pixel " << x << "," << y
                        << " does not see the floor";
        }
      }
    EXPECT_EQ(holes, 0);
  }
}

// ----------------------------------------------------------------------------------------
// 6. The motion test flags a pixel that a moving object crosses.
//
// A 2 x 1 image: pixel 0 looks along (-1, 0, -1), pixel 1 along (1, 0, -1). A static
// emitter sphere fills pixel 1's centre ray; an emitter sphere moving along x at depth 3
// crosses pixel 0's centre ray. With antialiasing off every camera ray goes through the
// pixel centre.

SceneDescription MotionScene(float start_x, float velocity_x, float radius) {
  SceneDescription d = testing::EmptyScene(2, 1);
  d.background = Rgb(0.1f);
  d.materials = {Emitter(Rgb(0.5f)), Emitter(Rgb(1.0f))};
  d.spheres.push_back({{3, 0, -3}, 1, 0});  // static, seen by pixel 1
  d.spheres.push_back({{start_x, 0, -3}, radius, 1, {velocity_x, 0, 0}});
  return d;
}

TEST(AdaptiveMotion, FlagsThePixelAMovingObjectCrossesAndNotTheStaticOne) {
  // Centre x = -5 + 4t, radius 0.5: on pixel 0's ray for |t - 1/2| < 0.177, so the test
  // times 0, 1/4, 3/4, 1 miss it and 1/2 sees it.
  const Scene scene(MotionScene(-5, 4, 0.5f));
  constexpr int kRays = 32;
  RenderSettings settings;
  settings.motion = {Method::kAdaptive, kRays, 0.01f};
  for (uint64_t seed : {1, 2}) {
    const RenderResult r = RenderWith(scene, settings, seed);
    EXPECT_EQ(r.film.effect(Effect::kMotion, 0, 0).refined, 1u);
    EXPECT_EQ(r.film.rays(0, 0).camera, 5u + kRays);
    EXPECT_EQ(r.film.effect(Effect::kMotion, 0, 0).rays, 5u + kRays);
    // N evenly spread times: the covered fraction 2 * 0.1768 of the shutter, within a
    // slice at each of the two switches.
    const double covered = 0.25 * std::sqrt(2.0);
    EXPECT_NEAR(r.film.colour(0, 0).x, 0.1 + 0.9 * covered, 0.9 * 2.0 / kRays);
    EXPECT_EQ(r.film.effect(Effect::kMotion, 1, 0).refined, 0u);
    EXPECT_EQ(r.film.rays(1, 0).camera, 5u);
    EXPECT_FLOAT_EQ(r.film.colour(1, 0).x, 0.5f);
    EXPECT_EQ(r.counts.effect(Effect::kMotion).refined, 1u);
  }
}

// The paper's documented limitation: a small, fast object that crosses between two test
// times is missed, and the pixel keeps the background.
TEST(AdaptiveMotion, MissesASmallFastObjectBetweenTestTimes) {
  // Centre x = -3 + 10 (t - 0.625), radius 0.2: on the ray only for |t - 0.625| < 0.03.
  const Scene scene(MotionScene(-3 - 6.25f, 10, 0.2f));
  RenderSettings settings;
  settings.motion = {Method::kAdaptive, 32, 0.01f};
  const RenderResult r = RenderWith(scene, settings, 1);
  EXPECT_EQ(r.film.effect(Effect::kMotion, 0, 0).refined, 0u);
  EXPECT_EQ(r.film.rays(0, 0).camera, 5u);
  EXPECT_FLOAT_EQ(r.film.colour(0, 0).x, 0.1f);
  // Uniform motion blur with enough times does see it.
  settings.motion.method = Method::kUniform;
  settings.motion.rays = 256;
  EXPECT_GT(RenderWith(scene, settings, 1).film.colour(0, 0).x, 0.11f);
}

// ----------------------------------------------------------------------------------------
// 7, 8. Every method of every effect: deterministic for a seed at any thread count and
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
