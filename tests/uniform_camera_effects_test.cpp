// The uniform distributed-ray-tracing effects (Cook et al.) of the camera against exactly
// known answers: antialiased edges, motion blur and depth of field, each estimate converging
// to its answer, its error shrinking like 1/sqrt(N), and the camera ray counts exact.
//
// Statistics: fixed seeds; every tolerance is kSigmas standard errors of the estimator,
// from its variance in closed form, by quadrature, or (for ratios of errors) from the
// sample itself by the delta method. Seeds were not tuned: a correct implementation passes
// for (almost) any seed.

#include <adaptrace/render/camera.h>
#include <adaptrace/render/dielectric.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/pixel_sampler.h>
#include <adaptrace/render/renderer.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::Emitter;
using testing::ErrorStats;
using testing::ExpectFilmSumsToTotals;
using testing::FilmToPlane;
using testing::kSigmas;
using testing::Moments;
using testing::Ratio;
using testing::RenderWith;
using testing::RmseRatio;
using testing::WithEffect;

// ----------------------------------------------------------------------------------------
// Antialiasing: an emitter (radiance 1) behind a straight edge, black elsewhere. A pixel's
// value estimates the fraction of it the emitter covers; with N uniform samples it is a
// binomial mean, variance c (1 - c) / N.

// FilmToPlane, from film to a plane in front of the test camera, is affine: a parallelogram
// on the film is a parallelogram on the plane.
// The emitter covers film positions right of the line x = x0 + slope * y.
struct Edge {
  float x0, slope;
  // Exact covered fraction of pixel (x, row), for an edge crossing the row inside it.
  double Coverage(int x, int row) const { return x + 1 - (x0 + slope * (row + 0.5)); }
};

SceneDescription EdgeScene(int width, int height, const Edge& edge) {
  SceneDescription d = testing::EmptyScene(width, height);
  d.materials = {Emitter()};
  const Camera camera(d.camera, width, height);
  const float depth = 0.5f * static_cast<float>(height);  // pixels about one unit wide
  const float top_y = -1, bottom_y = static_cast<float>(height) + 1;
  const Vec2 top{edge.x0 + edge.slope * top_y, top_y};
  const Vec2 bottom{edge.x0 + edge.slope * bottom_y, bottom_y};
  const Vec3 corner = FilmToPlane(camera, top, depth);
  d.quads.push_back(
      {corner, FilmToPlane(camera, {top.x + static_cast<float>(width) + 2, top.y}, depth) - corner,
       FilmToPlane(camera, bottom, depth) - corner, 0});
  return d;
}

// A column of pixels crossed by a slanted edge: coverage runs from 0.8 down to 0.2.
constexpr int kColumnHeight = 256;
constexpr Edge kColumnEdge{0.2f, 0.6f / kColumnHeight};

// Signed errors of every pixel of the column, for `seeds` renders.
ErrorStats ColumnErrors(const Scene& scene, Method method, int rays, int seeds,
                        double* predicted_uniform_mse = nullptr) {
  ErrorStats stats;
  double variance_sum = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    // Independent samples: the variance law c (1 - c) / N below is theirs.
    RenderSettings settings = WithEffect(Effect::kAa, method, rays);
    settings.sampler = SampleSequence::kIndependent;
    const RenderResult r = RenderWith(scene, settings, seed);
    for (int y = 0; y < kColumnHeight; ++y) {
      const double c = kColumnEdge.Coverage(0, y);
      stats.Add(r.film.colour(0, y).x - c);
      variance_sum += c * (1 - c) / rays;
    }
  }
  if (predicted_uniform_mse) *predicted_uniform_mse = variance_sum / (seeds * kColumnHeight);
  return stats;
}

class Antialiasing : public ::testing::TestWithParam<Method> {};

TEST_P(Antialiasing, PixelHalfCoveredByAnEdgeConvergesToOneHalf) {
  // The edge passes through the pixel centre at a slant: covers exactly half of it.
  const Scene scene(EdgeScene(1, 1, {0.35f, 0.3f}));
  constexpr int kRays = 4096, kSeeds = 8;
  // Binomial standard error for c = 1/2; stratified samples can only do better (the sum of
  // the strata's variances is at most the uniform one, by concavity of c (1 - c)).
  const double sigma = 0.5 / std::sqrt(double(kRays));
  Moments estimates;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RenderResult r = RenderWith(scene, WithEffect(Effect::kAa, GetParam(), kRays), seed);
    const double value = r.film.colour(0, 0).x;
    EXPECT_NEAR(value, 0.5, kSigmas * sigma) << "seed " << seed;
    estimates.Add(value);
    EXPECT_EQ(r.film.rays(0, 0).camera, uint32_t{kRays});
    EXPECT_EQ(r.film.effect(Effect::kAa, 0, 0).rays, uint32_t{kRays});
    EXPECT_EQ(r.film.effect(Effect::kAa, 0, 0).points, 1u);
  }
  EXPECT_NEAR(estimates.mean(), 0.5, kSigmas * sigma / std::sqrt(double(kSeeds)));
}

// Every pixel along a slanted edge (each with its own exact coverage) is estimated without
// bias, for square and non-square sample counts.
TEST_P(Antialiasing, UnbiasedAlongASlantedEdgeForAnySampleCount) {
  const Scene scene(EdgeScene(1, kColumnHeight, kColumnEdge));
  for (int rays : {3, 8, 16, 32}) {
    const ErrorStats stats = ColumnErrors(scene, GetParam(), rays, 4);
    EXPECT_NEAR(stats.error.mean(), 0, kSigmas * stats.error.standard_error() + 1e-6)
        << rays << " rays per pixel: mean error " << stats.error.mean();
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Antialiasing,
                         ::testing::Values(Method::kUniform, Method::kStratified),
                         [](const auto& info) {
                           return std::string(MethodName(Effect::kAa, info.param));
                         });

// RMSE at N = 16 and 16N = 256 over all pixels of the column and 8 seeds: uniform sampling
// errs like 1/sqrt(N) (ratio 4, MSE exactly the binomial c (1 - c) / N); stratified
// sampling errs less at both counts and shrinks at least as fast (like N^-3/4 on an edge).
TEST(Antialiasing, RmseShrinksLikeOneOverSqrtNAndStratifiedDoesBetter) {
  const Scene scene(EdgeScene(1, kColumnHeight, kColumnEdge));
  constexpr int kSeeds = 8;
  double predicted_16 = 0, predicted_256 = 0;
  const ErrorStats uniform_16 = ColumnErrors(scene, Method::kUniform, 16, kSeeds, &predicted_16);
  const ErrorStats uniform_256 = ColumnErrors(scene, Method::kUniform, 256, kSeeds, &predicted_256);
  const ErrorStats stratified_16 = ColumnErrors(scene, Method::kStratified, 16, kSeeds);
  const ErrorStats stratified_256 = ColumnErrors(scene, Method::kStratified, 256, kSeeds);

  EXPECT_NEAR(uniform_16.Mse(), predicted_16, kSigmas * uniform_16.squared.standard_error());
  EXPECT_NEAR(uniform_256.Mse(), predicted_256, kSigmas * uniform_256.squared.standard_error());
  const Ratio uniform = RmseRatio(uniform_16, uniform_256);
  EXPECT_NEAR(uniform.value, 4.0, kSigmas * uniform.standard_error)
      << "uniform RMSE " << uniform_16.Rmse() << " at 16, " << uniform_256.Rmse() << " at 256";

  for (const auto& [stratified, plain] :
       {std::pair{&stratified_16, &uniform_16}, std::pair{&stratified_256, &uniform_256}}) {
    const double margin =
        kSigmas * std::hypot(stratified->squared.standard_error(), plain->squared.standard_error());
    EXPECT_LT(stratified->Mse() + margin, plain->Mse())
        << "stratified RMSE " << stratified->Rmse() << " vs uniform " << plain->Rmse();
  }
  const Ratio stratified = RmseRatio(stratified_16, stratified_256);
  RecordProperty("uniform_rmse_16_256",
                 fmt::format("{:.5f} {:.5f} ratio {:.3f} +- {:.3f}", uniform_16.Rmse(),
                             uniform_256.Rmse(), uniform.value, uniform.standard_error));
  RecordProperty("stratified_rmse_16_256",
                 fmt::format("{:.5f} {:.5f} ratio {:.3f} +- {:.3f}", stratified_16.Rmse(),
                             stratified_256.Rmse(), stratified.value, stratified.standard_error));
  EXPECT_GT(stratified.value, 4.0 - kSigmas * stratified.standard_error)
      << "stratified RMSE " << stratified_16.Rmse() << " at 16, " << stratified_256.Rmse()
      << " at 256";
}

// ----------------------------------------------------------------------------------------
// Motion blur: an emitter moving across the centre of a one-pixel image (antialiasing off,
// so every camera ray goes through the centre). The pixel's value is the fraction of
// camera samples whose time finds the centre covered; the answer is the fraction of the
// shutter interval it is covered. Evenly spread times are a midpoint rule: each moment the
// coverage switches costs at most half a slice, 0.5 / N. Jittered times are unbiased; each
// switch falls in one slice, whose sample errs by at most 1 / N (variance <= 1 / (4 N^2)).

struct MotionCase {
  std::string name;
  bool sphere;
  float shutter_open, shutter_close;
  double covered_fraction;
  int switches;  // times the coverage of the centre changes during the shutter
};

SceneDescription MovingScene(const MotionCase& c) {
  SceneDescription d = testing::EmptyScene(1, 1);
  d.materials = {Emitter()};
  d.camera.shutter_open = c.shutter_open;
  d.camera.shutter_close = c.shutter_close;
  if (c.sphere) {
    // Centre at x = -0.8183 + 2 t: covers the axis for t in (0.15915, 0.65915).
    d.spheres.push_back({{-0.8183f, 0, -3}, 0.5f, 0, {2, 0, 0}});
  } else {
    // Left edge at x = 0.3183 - t: covers the axis from t = 0.3183 on.
    d.quads.push_back({{0.3183f, -10, -1}, {10, 0, 0}, {0, 20, 0}, 0, {-1, 0, 0}});
  }
  return d;
}

void PrintTo(const MotionCase& c, std::ostream* os) { *os << c.name; }

class MotionBlur : public ::testing::TestWithParam<MotionCase> {};

TEST_P(MotionBlur, EvenTimesGiveTheCoveredFractionOfTheShutterWithinHalfASlice) {
  const Scene scene(MovingScene(GetParam()));
  for (int rays : {3, 10, 64, 1000}) {
    const RenderResult r =
        RenderWith(scene, WithEffect(Effect::kMotion, Method::kUniform, rays), 1);
    EXPECT_NEAR(r.film.colour(0, 0).x, GetParam().covered_fraction,
                GetParam().switches * 0.5 / rays + 1e-6)
        << rays << " times";
    EXPECT_EQ(r.film.effect(Effect::kMotion, 0, 0).rays, uint32_t(rays));
    EXPECT_EQ(r.film.rays(0, 0).camera, uint32_t(rays));
  }
}

TEST_P(MotionBlur, JitteredTimesAreUnbiased) {
  const Scene scene(MovingScene(GetParam()));
  constexpr int kSeeds = 200;
  for (int rays : {4, 16, 64}) {
    Moments errors;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const RenderResult r =
          RenderWith(scene, WithEffect(Effect::kMotion, Method::kJittered, rays), seed);
      const double error = r.film.colour(0, 0).x - GetParam().covered_fraction;
      EXPECT_LE(std::abs(error), GetParam().switches * 1.0 / rays + 1e-6) << rays << " times";
      errors.Add(error);
    }
    const double sigma = std::sqrt(GetParam().switches / 4.0) / rays;
    EXPECT_NEAR(errors.mean(), 0, kSigmas * sigma / std::sqrt(double(kSeeds))) << rays;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Movers, MotionBlur,
    ::testing::Values(MotionCase{"QuadEdge", false, 0, 1, 1 - 0.3183, 1},
                      // Shutter open over [0.2, 0.6]: covered from 0.3183 to 0.6.
                      MotionCase{"QuadEdgePartialShutter", false, 0.2f, 0.6f, (0.6 - 0.3183) / 0.4,
                                 1},
                      MotionCase{"SphereCrossing", true, 0, 1, 0.5, 2}),
    [](const auto& info) { return info.param.name; });

// ----------------------------------------------------------------------------------------
// Depth of field. Thin lens of radius A focused at distance f: the rays through one film
// position pass through one point on the plane of focus, and at depth z spread over a disc
// around the pinhole ray of radius R(z) = A |z - f| / f (the circle of confusion in object
// space; on the film it subtends A |z - f| / (f z)). Uniform on the disc: E[r^2] = R^2 / 2,
// Var[r^2] = R^4 / 12, each coordinate variance R^2 / 4.

TEST(DepthOfField, LensSamplesSpreadOverTheThinLensCircleOfConfusion) {
  CameraDescription d = testing::EmptyScene().camera;
  d.aperture_radius = 0.25f;
  d.focus_distance = 5;
  const Camera lens(d, 64, 48);
  d.aperture_radius = 0;
  const Camera pinhole(d, 64, 48);
  const Vec2 film{20.3f, 11.7f};
  const Ray centre = pinhole.GenerateRay({film});
  constexpr int kSamples = 20000;
  const RandomStream random(17);
  for (double depth : {5.0, 2.5, 10.0, 20.0}) {
    const Vec3 sharp = centre.origin + centre.direction * float(depth / -centre.direction.z);
    const double radius = 0.25 * std::abs(depth - 5) / 5;
    Moments r2, dx, dy;
    double max_r = 0;
    for (int k = 0; k < kSamples; ++k) {
      const Ray ray = lens.GenerateRay({film, random.Uniform2D(k)});
      ASSERT_EQ(ray.origin.z, 0.0f);  // on the lens, in the plane of the eye
      const Vec3 p = ray.origin + ray.direction * float((depth + ray.origin.z) / -ray.direction.z);
      const double x = p.x - sharp.x, y = p.y - sharp.y;
      r2.Add(x * x + y * y), dx.Add(x), dy.Add(y);
      max_r = std::max(max_r, std::sqrt(x * x + y * y));
    }
    if (radius == 0) {
      EXPECT_LT(max_r, 1e-5 * depth) << "a point on the plane of focus stays sharp";
      continue;
    }
    EXPECT_LE(max_r, radius * (1 + 1e-4)) << "depth " << depth;
    EXPECT_GE(max_r, 0.98 * radius) << "depth " << depth;  // (0.98^2)^20000: never misses
    const double root_k = std::sqrt(double(kSamples));
    EXPECT_NEAR(r2.mean(), radius * radius / 2,
                kSigmas * radius * radius / std::sqrt(12.0) / root_k)
        << "depth " << depth;
    EXPECT_NEAR(dx.mean(), 0, kSigmas * radius / 2 / root_k) << "depth " << depth;
    EXPECT_NEAR(dy.mean(), 0, kSigmas * radius / 2 / root_k) << "depth " << depth;
  }
}

// Rendered: a one-pixel image of an emitter whose edge sits at offset delta from the pinhole
// ray at depth z. The lens disc's rays spread over the circle of confusion, so the pixel is
// the fraction of that disc beyond the edge: the circular segment
//   F(d) = (acos d - d sqrt(1 - d^2)) / pi,   d = delta / R(z),
// and on the plane of focus (R = 0) it is exactly 0 or 1.
struct DofCase {
  std::string name;
  float depth, delta;
};

double SegmentFraction(double d) {
  if (d >= 1) return 0;
  if (d <= -1) return 1;
  return (std::acos(d) - d * std::sqrt(1 - d * d)) / std::numbers::pi;
}

void PrintTo(const DofCase& c, std::ostream* os) { *os << c.name; }

class DepthOfFieldEdge : public ::testing::TestWithParam<DofCase> {};

TEST_P(DepthOfFieldEdge, PixelIsTheCircleOfConfusionBeyondTheEdge) {
  constexpr float kAperture = 0.2f, kFocus = 4;
  constexpr int kRays = 16384;
  SceneDescription d = testing::EmptyScene(1, 1);
  d.camera.aperture_radius = kAperture;
  d.camera.focus_distance = kFocus;
  d.materials = {Emitter()};
  const float depth = GetParam().depth, delta = GetParam().delta;
  d.quads.push_back({{delta, -50, -depth}, {50, 0, 0}, {0, 100, 0}, 0});  // covers x >= delta
  const Scene scene(d);
  const RenderResult r = RenderWith(scene, WithEffect(Effect::kDof, Method::kUniform, kRays), 5);
  const double radius = kAperture * std::abs(depth - kFocus) / kFocus;
  const double value = r.film.colour(0, 0).x;
  EXPECT_EQ(r.film.effect(Effect::kDof, 0, 0).rays, uint32_t{kRays});
  if (radius == 0) {
    EXPECT_EQ(value, delta > 0 ? 0.0 : 1.0) << "the plane of focus is sharp";
    return;
  }
  const double expected = SegmentFraction(delta / radius);
  const double sigma = std::sqrt(expected * (1 - expected) / kRays);
  EXPECT_NEAR(value, expected, kSigmas * sigma + 1e-6) << "circle of confusion radius " << radius;
}

INSTANTIATE_TEST_SUITE_P(Edges, DepthOfFieldEdge,
                         ::testing::Values(DofCase{"InFocusJustRight", 4, 1e-3f},
                                           DofCase{"InFocusJustLeft", 4, -1e-3f},
                                           DofCase{"NearSide", 2, 0.04f},  // R = 0.1, d = 0.4
                                           DofCase{"FarSide", 8, 0.04f},   // R = 0.2, d = 0.2
                                           DofCase{"FarSideCovered", 8, -0.1f},
                                           DofCase{"BeyondTheCircle", 8, 0.25f}),
                         [](const auto& info) { return info.param.name; });

// ----------------------------------------------------------------------------------------
// Camera sample counts: a pixel shoots N = max(N_aa, N_motion, N_dof) camera rays (an effect
// that is off counts 1), and each of the three camera effects counts those N rays.

struct CameraCountCase {
  std::string name;
  EffectSettings aa, motion, dof;
  int expected;
};

void PrintTo(const CameraCountCase& c, std::ostream* os) { *os << c.name; }

class CameraEffectCounts : public ::testing::TestWithParam<CameraCountCase> {};

TEST_P(CameraEffectCounts, EveryPixelShootsTheLargestCountAndEachEffectCountsIt) {
  SceneDescription d = EdgeScene(6, 5, {2.5f, 0.3f});
  d.camera.aperture_radius = 0.01f;
  d.quads[0].velocity = {0.1f, 0, 0};
  const Scene scene(d);
  RenderSettings settings;
  settings.aa = GetParam().aa, settings.motion = GetParam().motion, settings.dof = GetParam().dof;
  EXPECT_EQ(PixelSampler(settings).samples_per_pixel(), GetParam().expected);
  const RenderResult r = RenderWith(scene, settings, 3);
  const uint32_t n = GetParam().expected;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) {
      EXPECT_EQ(r.film.rays(x, y).camera, n);
      for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof}) {
        if (!r.film.tracks(e)) continue;
        EXPECT_EQ(r.film.effect(e, x, y).rays, n) << EffectName(e);
        EXPECT_EQ(r.film.effect(e, x, y).points, 1u) << EffectName(e);
      }
    }
  EXPECT_EQ(r.counts.rays.camera, 30u * n);
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof}) {
    EXPECT_EQ(r.counts.effect(e).points, 30u) << EffectName(e);
    EXPECT_EQ(r.counts.effect(e).rays, 30u * n) << EffectName(e);
  }
  ExpectFilmSumsToTotals(r);
}

INSTANTIATE_TEST_SUITE_P(
    Combinations, CameraEffectCounts,
    ::testing::Values(
        CameraCountCase{"MotionLargest",
                        {Method::kUniform, 4},
                        {Method::kJittered, 16},
                        {Method::kUniform, 8},
                        16},
        CameraCountCase{"AaLargest",
                        {Method::kStratified, 9},
                        {Method::kUniform, 3},
                        {Method::kBaseline, 1},
                        9},
        CameraCountCase{
            "DofAlone", {Method::kBaseline, 1}, {Method::kBaseline, 1}, {Method::kUniform, 5}, 5},
        CameraCountCase{
            "AllOff", {Method::kBaseline, 1}, {Method::kBaseline, 1}, {Method::kBaseline, 1}, 1}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace adaptrace
