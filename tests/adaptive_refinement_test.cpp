// The paper's adaptive methods (sections 3-6) on tiny scenes whose answers are known:
//   - an edge pixel gets refined, by exactly the documented counts;
//   - FPM is uniform sampling, bit for bit, outside the penumbra, and a curved surface under
//     an unoccluded light is not a penumbra (its own horizon is not an occluder);
//   - a quad's diagonal through pixel centres leaves no hole (packets find what rays find);
//   - the motion test flags a pixel a moving object crosses, and not a static one.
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
using testing::FilmToPlane;
using testing::kSigmas;
using testing::Moments;
using testing::RenderWith;
using testing::SameBits;

Material Black() { return Material{.name = "black", .diffuse = Rgb(0.0f)}; }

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
// An edge pixel gets refined.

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
// FPM is uniform sampling outside the penumbra.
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
              << where << ": " << Describe(adaptive.film.colour(x, y)) << " vs uniform "
              << Describe(uniform.film.colour(x, y));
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
// The motion test flags a pixel that a moving object crosses.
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

}  // namespace
}  // namespace adaptrace
