// The uniform distributed-ray-tracing effects (Cook et al.) against exactly known answers:
// antialiased edges, soft shadows, glossy reflection, motion blur, refraction through a
// slab and depth of field. Each estimate converges to its answer, its error shrinks like
// 1/sqrt(N), and the ray counts of the uniform methods are exact.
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
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::CaseName;
using testing::Emitter;
using testing::ExpectFilmSumsToTotals;
using testing::FilmToPlane;
using testing::kGrey;
using testing::kLight;
using testing::kSigmas;
using testing::LightScene;
using testing::Moments;
using testing::PointAt;
using testing::RenderWith;

constexpr double kPiDouble = 3.14159265358979323846;

// Errors of many independent estimates: bias and mean squared error, each with its
// standard error.
struct ErrorStats {
  Moments error, squared;
  void Add(double e) { error.Add(e), squared.Add(e * e); }
  double Mse() const { return squared.mean(); }
  double Rmse() const { return std::sqrt(Mse()); }
};

// RMSE(a) / RMSE(b) and its standard error: relative errors of the MSEs add in quadrature
// and halve under the square root.
struct Ratio {
  double value, standard_error;
};
Ratio RmseRatio(const ErrorStats& a, const ErrorStats& b) {
  const double r = std::sqrt(a.Mse() / b.Mse());
  const double rel_a = a.squared.standard_error() / a.Mse();
  const double rel_b = b.squared.standard_error() / b.Mse();
  return {r, 0.5 * r * std::sqrt(rel_a * rel_a + rel_b * rel_b)};
}

RenderSettings WithEffect(Effect effect, Method method, int rays) {
  RenderSettings settings;
  settings[effect].method = method;
  settings[effect].rays = rays;
  return settings;
}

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
// Soft shadows, at one shading point through DirectLighting. The estimate is
//   kd / pi * E_exact * (sum V_k g_k) / (sum g_k),   g = cos cos' / r^2,
// so unoccluded it is exact, and otherwise the ratio estimator of f = E[V g] / E[g] over
// uniform light points: mean f + b / N + O(1/N^2), variance s^2 / N + O(1/N^2), with
//   s^2 = E[g^2 (V - f)^2] / E[g]^2,   b = -E[g^2 (V - f)] / E[g]^2.

// testing::LightScene: kLight (facing down), and optionally the occluder in the plane y = 1
// covering x in [0, 10].

bool OccluderBlocks(const Vec3& p, const Vec3& q) {
  const double t = (1.0 - p.y) / (q.y - p.y);  // where p -> q crosses y = 1
  const double x = p.x + t * (q.x - p.x), z = p.z + t * (q.z - p.z);
  return t > 0 && t < 1 && x >= 0 && x <= 10 && z >= -10 && z <= 10;
}

struct Visibility {
  double irradiance = 0;  // integral of L g over the light, unoccluded (red channel)
  double fraction = 1;    // f
  double sigma1 = 0;      // s: standard deviation of the estimate with one ray
  double bias1 = 0;       // b
};

// Midpoint quadrature over the light's (s, t) square, in double. With the occluder's edge
// on a cell boundary (x = -p.x with p.x a multiple of 2 / kSteps) the rule is second order.
Visibility QuadratureVisibility(const Vec3& p, const Vec3& n, bool occluder) {
  constexpr int kSteps = 400;
  std::vector<double> g(kSteps * kSteps), v(kSteps * kSteps);
  double sum_g = 0, sum_gv = 0;
  const Vec3 light_normal = kLight.Normal();
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {
      const Vec3 q = QuadLightPoint(kLight, (i + 0.5f) / kSteps, (j + 0.5f) / kSteps);
      const Vec3 d = q - p;
      const double r2 = Dot(d, d);
      const double cos_p = Dot(n, d) / std::sqrt(r2), cos_q = -Dot(light_normal, d) / std::sqrt(r2);
      const int k = i * kSteps + j;
      g[k] = cos_p > 0 && cos_q > 0 ? cos_p * cos_q / r2 : 0;
      v[k] = occluder && OccluderBlocks(p, q) ? 0 : 1;
      sum_g += g[k], sum_gv += g[k] * v[k];
    }
  Visibility result;
  const double cells = double(kSteps) * kSteps, mean_g = sum_g / cells;
  result.irradiance = kLight.radiance.x * kLight.Area() * mean_g;
  result.fraction = sum_gv / sum_g;
  double second = 0, skew = 0;
  for (int k = 0; k < kSteps * kSteps; ++k) {
    const double deviation = g[k] * (v[k] - result.fraction);
    second += deviation * deviation, skew += g[k] * deviation;
  }
  result.sigma1 = std::sqrt(second / cells) / mean_g;
  result.bias1 = -(skew / cells) / (mean_g * mean_g);
  return result;
}

struct ShadingCase {
  std::string name;
  Vec3 point, normal;
};

void PrintTo(const ShadingCase& c, std::ostream* os) { *os << c.name; }

class UnoccludedQuadLight : public ::testing::TestWithParam<ShadingCase> {};

// A fully lit point gets the closed-form irradiance whatever N and the seed: the weights of
// visible and of all samples are the same sums, so their ratio is exactly 1.
TEST_P(UnoccludedQuadLight, EstimateIsTheExactIrradianceForAnyN) {
  const Scene scene(LightScene(false));
  const Vec3 n = Normalize(GetParam().normal);
  const ShadingPoint sp = PointAt(GetParam().point, n, scene.material(0));
  const Rgb exact = kGrey.diffuse / kPi * QuadLightIrradiance(kLight, sp.point, n);
  const Visibility quadrature = QuadratureVisibility(sp.point, n, false);
  EXPECT_NEAR(exact.x, kGrey.diffuse.x / kPiDouble * quadrature.irradiance,
              2e-3 * exact.x);  // the closed form is the integral
  for (int rays : {1, 5, 64})
    for (uint64_t seed : {1, 2}) {
      const DirectLighting direct(scene, {Method::kUniform, rays});
      PixelCounts counts;
      const Rgb radiance = direct.Estimate(sp, RandomStream(seed), counts);
      EXPECT_FLOAT_EQ(radiance.x, exact.x) << rays << " rays, seed " << seed;
      EXPECT_FLOAT_EQ(radiance.y, exact.y);
      EXPECT_FLOAT_EQ(radiance.z, exact.z);
      EXPECT_EQ(counts.rays.shadow, uint32_t(rays));
      EXPECT_EQ(counts.effect(Effect::kShadows).points, 1u);
      EXPECT_EQ(counts.effect(Effect::kShadows).rays, uint32_t(rays));
      EXPECT_EQ(counts.effect(Effect::kShadows).max_rays_per_point, uint32_t(rays));
    }
}

INSTANTIATE_TEST_SUITE_P(Points, UnoccludedQuadLight,
                         ::testing::Values(ShadingCase{"Below", {0, 0, 0}, {0, 1, 0}},
                                           ShadingCase{"OffToTheSide", {3, 0, 1}, {0, 1, 0}},
                                           ShadingCase{"TiltedNormal", {0, 0, 0}, {1, 1, 0}},
                                           ShadingCase{"GrazingLight", {0, 1.5f, 0}, {1, 3, 0}}),
                         CaseName);

// A fully lit point whose horizon cuts the light: a shadow sample on the part below the
// horizon has g = 0 and says nothing about visibility. When all N samples land there, the
// estimate must still be the closed form, not black. (Half the light is below the horizon
// here, so that happens for about half the seeds at N = 1, a quarter at N = 2, ...)
TEST(UnoccludedQuadLight, LightCutByTheHorizonIsExactEvenWhenNoSampleIsAboveIt) {
  const Scene scene(LightScene(false));
  const ShadingPoint sp = PointAt({0.2f, 1.5f, 0}, {1, 0, 0}, scene.material(0));
  const Rgb exact = kGrey.diffuse / kPi * QuadLightIrradiance(kLight, sp.point, sp.normal);
  ASSERT_GT(exact.x, 0.01f);
  for (int rays : {1, 2, 4}) {
    const DirectLighting direct(scene, {Method::kUniform, rays});
    int wrong = 0;
    for (uint64_t seed = 1; seed <= 32; ++seed) {
      PixelCounts counts;
      const Rgb radiance = direct.Estimate(sp, RandomStream(seed), counts);
      if (std::abs(radiance.x - exact.x) > 1e-6f * exact.x) ++wrong;
    }
    EXPECT_EQ(wrong, 0) << "fully lit point is dark for " << wrong << " of 32 seeds with " << rays
                        << " shadow rays";
  }
  // The same with hard shadows: the light's centre (the one sample) is below the horizon.
  const DirectLighting hard(scene, {Method::kBaseline, 1});
  PixelCounts counts;
  EXPECT_FLOAT_EQ(hard.Estimate(sp, RandomStream(1), counts).x, exact.x)
      << "light centre below the horizon, rest of the light above it";
  // With one ray, aimed at the part above the horizon: a ray to the centre below it could
  // not change the estimate.
  EXPECT_EQ(counts.rays.shadow, 1u);
  EXPECT_EQ(counts.effect(Effect::kShadows).rays, 1u);
}

class Penumbra : public ::testing::TestWithParam<ShadingCase> {};

// Repeated estimates at N and 16 N rays: their mean is the exact weighted visible fraction
// (plus the ratio estimator's b / N), their MSE is s^2 / N, and the RMSE ratio is 4.
TEST_P(Penumbra, VisibleFractionConvergesToTheWeightedQuadratureLikeOneOverSqrtN) {
  const Scene scene(LightScene(true));
  const Vec3 n = Normalize(GetParam().normal);
  const ShadingPoint sp = PointAt(GetParam().point, n, scene.material(0));
  const Visibility exact = QuadratureVisibility(sp.point, n, true);
  ASSERT_GT(exact.fraction, 0.05);
  ASSERT_LT(exact.fraction, 0.95);
  // The visible part of the light is itself a quad (x < -p.x): a second, closed-form answer.
  QuadLight visible_part = kLight;
  visible_part.edge_u.x = -sp.point.x - kLight.corner.x;
  EXPECT_NEAR(
      exact.fraction,
      QuadLightIrradiance(visible_part, sp.point, n).x / QuadLightIrradiance(kLight, sp.point, n).x,
      1e-4);

  const float unoccluded = (kGrey.diffuse / kPi * QuadLightIrradiance(kLight, sp.point, n)).x;
  constexpr int kSeeds = 1024;
  ErrorStats errors[2];
  const int rays[2] = {16, 256};
  for (int i = 0; i < 2; ++i) {
    const DirectLighting direct(scene, {Method::kUniform, rays[i]});
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      PixelCounts counts;
      const double fraction = direct.Estimate(sp, RandomStream(seed), counts).x / unoccluded;
      errors[i].Add(fraction - exact.fraction);
      ASSERT_EQ(counts.rays.shadow, uint32_t(rays[i]));
      ASSERT_EQ(counts.effect(Effect::kShadows).rays, uint32_t(rays[i]));
    }
    const double sigma = exact.sigma1 / std::sqrt(double(rays[i]));
    EXPECT_NEAR(errors[i].error.mean(), exact.bias1 / rays[i],
                kSigmas * sigma / std::sqrt(double(kSeeds)))
        << rays[i] << " rays, exact fraction " << exact.fraction;
    EXPECT_NEAR(errors[i].Mse(), sigma * sigma, kSigmas * errors[i].squared.standard_error())
        << rays[i] << " rays";
  }
  const Ratio ratio = RmseRatio(errors[0], errors[1]);
  RecordProperty("fraction", fmt::format("{:.6f} s={:.4f} b={:.4f}", exact.fraction, exact.sigma1,
                                         exact.bias1));
  RecordProperty("rmse_16_256",
                 fmt::format("{:.5f} {:.5f} ratio {:.3f} +- {:.3f}", errors[0].Rmse(),
                             errors[1].Rmse(), ratio.value, ratio.standard_error));
  EXPECT_NEAR(ratio.value, 4.0, kSigmas * ratio.standard_error)
      << "RMSE " << errors[0].Rmse() << " at 16 rays, " << errors[1].Rmse() << " at 256";
}

INSTANTIATE_TEST_SUITE_P(
    Points, Penumbra,
    ::testing::Values(ShadingCase{"HalfTheLightHidden", {0, 0, 0}, {0, 1, 0}},
                      ShadingCase{"OffCentreTiltedNormal", {0.3f, 0, 0.1f}, {-0.3f, 1, 0.2f}}),
    CaseName);

TEST(Penumbra, HalfTheLightHiddenSymmetricallyIsExactlyOneHalf) {
  EXPECT_NEAR(QuadratureVisibility({0, 0, 0}, {0, 1, 0}, true).fraction, 0.5, 1e-9);
}

TEST(SoftShadows, EachQuadLightGetsNRaysPerShadingPoint) {
  SceneDescription d = LightScene(false);
  d.quad_lights.push_back({{3, 2, -1}, {1, 0, 0}, {0, 0, 1}, Rgb(1.0f)});
  const Scene scene(d);
  const DirectLighting direct(scene, {Method::kUniform, 7});
  PixelCounts counts;
  direct.Estimate(PointAt({0, 0, 0}, {0, 1, 0}, scene.material(0)), RandomStream(3), counts);
  EXPECT_EQ(counts.rays.shadow, 14u);
  EXPECT_EQ(counts.effect(Effect::kShadows).points, 2u);
  EXPECT_EQ(counts.effect(Effect::kShadows).rays, 14u);
  EXPECT_EQ(counts.effect(Effect::kShadows).max_rays_per_point, 7u);
}

// A whole render: every camera sample hits a floor lit by two lights, so there are
// 4 samples x 2 lights shading points per pixel, with 5 shadow rays each.
TEST(SoftShadows, RenderCountsNRaysPerPointAndFilmSumsToTotals) {
  SceneDescription d = testing::EmptyScene(8, 8);
  d.camera = {.eye = {0, 3, 0}, .target = {0, 0, 0}, .up = {0, 0, -1}, .vertical_fov_degrees = 60};
  d.quads.push_back({{-50, 0, -50}, {0, 0, 100}, {100, 0, 0}, 0});  // floor, facing up
  d.quad_lights.push_back({{3.5f, 2, -0.5f}, {1, 0, 0}, {0, 0, 1}, Rgb(1.0f)});
  d.quad_lights.push_back({{-4.5f, 2, -0.5f}, {1, 0, 0}, {0, 0, 1}, Rgb(1.0f)});
  const Scene scene(d);
  RenderSettings settings = WithEffect(Effect::kAa, Method::kUniform, 4);
  settings.shadows = {Method::kUniform, 5};
  const RenderResult r = RenderWith(scene, settings, 1);
  const uint64_t points = 8 * 8 * 4 * 2;
  EXPECT_EQ(r.counts.rays.camera, 8u * 8 * 4);
  EXPECT_EQ(r.counts.effect(Effect::kShadows).points, points);
  EXPECT_EQ(r.counts.effect(Effect::kShadows).rays, 5 * points);
  EXPECT_EQ(r.counts.effect(Effect::kShadows).max_rays_per_point, 5u);
  EXPECT_EQ(r.counts.rays.shadow, 5 * points);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(r.film.effect(Effect::kShadows, x, y).rays, 5u * 4 * 2);
      EXPECT_EQ(r.film.rays(x, y).shadow, 5u * 4 * 2);
    }
  ExpectFilmSumsToTotals(r);
}

// ----------------------------------------------------------------------------------------
// Glossy reflection in a white furnace: a glossy reflector (no diffuse) under a uniform
// background of radiance 1 and nothing else. Every lobe sample, mirrored back above the
// surface when it falls below, sees radiance 1, so the estimate is exactly kr.

struct FurnaceCase {
  std::string name;
  bool floor;  // a glossy floor seen at grazing angles; else a glossy sphere
  float roughness;
};

void PrintTo(const FurnaceCase& c, std::ostream* os) { *os << c.name; }

class GlossyFurnace : public ::testing::TestWithParam<FurnaceCase> {};

TEST_P(GlossyFurnace, IntegratesToTheReflectiveColourAndCountsNRaysPerPoint) {
  const Rgb kr(0.7f, 0.5f, 0.3f);
  constexpr int kRays = 24, kAa = 4;
  SceneDescription d = testing::EmptyScene(16, 16);
  d.background = Rgb(1.0f);
  d.materials = {Material{
      .name = "glossy", .diffuse = Rgb(0.0f), .reflective = kr, .roughness = GetParam().roughness}};
  if (GetParam().floor)
    d.quads.push_back({{-100, -0.2f, -100}, {0, 0, 200}, {200, 0, 0}, 0});
  else
    d.spheres.push_back({{0, 0, -1.5f}, 1.0f, 0});
  const Scene scene(d);
  RenderSettings settings = WithEffect(Effect::kAa, Method::kUniform, kAa);
  settings.glossy = {Method::kUniform, kRays};
  const RenderResult r = RenderWith(scene, settings, 7);
  uint64_t glossy_points = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Each camera sample sees either the reflector (exactly kr) or the background (1).
      const uint32_t points = r.film.effect(Effect::kGlossy, x, y).points;
      ASSERT_LE(points, uint32_t{kAa});
      const Rgb expected = (kr * float(points) + Rgb(float(kAa - points))) / float(kAa);
      EXPECT_NEAR(r.film.colour(x, y).x, expected.x, 1e-6f) << x << "," << y;
      EXPECT_NEAR(r.film.colour(x, y).y, expected.y, 1e-6f) << x << "," << y;
      EXPECT_NEAR(r.film.colour(x, y).z, expected.z, 1e-6f) << x << "," << y;
      EXPECT_EQ(r.film.effect(Effect::kGlossy, x, y).rays, kRays * points);
      EXPECT_EQ(r.film.rays(x, y).reflection, kRays * points);
      glossy_points += points;
    }
  EXPECT_GT(glossy_points, 16u * 16 * kAa / 4);  // the reflector fills a good part of the view
  EXPECT_LT(glossy_points, 16u * 16 * kAa);
  EXPECT_EQ(r.counts.effect(Effect::kGlossy).points, glossy_points);
  EXPECT_EQ(r.counts.effect(Effect::kGlossy).rays, kRays * glossy_points);
  EXPECT_EQ(r.counts.effect(Effect::kGlossy).max_rays_per_point, uint32_t{kRays});
  EXPECT_EQ(r.counts.rays.reflection, kRays * glossy_points);
  ExpectFilmSumsToTotals(r);
}

INSTANTIATE_TEST_SUITE_P(Reflectors, GlossyFurnace,
                         ::testing::Values(FurnaceCase{"SphereSharp", false, 0.05f},
                                           FurnaceCase{"SphereRough", false, 0.5f},
                                           FurnaceCase{"SphereUniformLobe", false, 1.0f},
                                           FurnaceCase{"GrazingFloor", true, 0.5f},
                                           FurnaceCase{"GrazingFloorUniformLobe", true, 1.0f}),
                         [](const auto& info) { return info.param.name; });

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
// Refraction through a glass slab (two parallel faces, outward normals): the ray leaves
// parallel to how it came, shifted sideways. A small emitter far below the slab, exactly
// where that ray lands, receives (1 - F_in) (1 - F_out); an emitter where the unrefracted
// line lands receives nothing. Internal reflections leave further along and miss it.

double FresnelReflectance(double incident, double n1, double n2) {
  const double transmitted = std::asin(n1 / n2 * std::sin(incident));
  if (incident == 0) return std::pow((n1 - n2) / (n1 + n2), 2);
  const double r_s = std::sin(incident - transmitted) / std::sin(incident + transmitted);
  const double r_p = std::tan(incident - transmitted) / std::tan(incident + transmitted);
  return 0.5 * (r_s * r_s + r_p * r_p);
}

class SlabRefraction : public ::testing::TestWithParam<double> {};

TEST_P(SlabRefraction, ExitsParallelAndShiftedWithFresnelTransmittance) {
  const double incident = GetParam() * kPiDouble / 180, ior = 1.5, thickness = 1;
  const double inside = std::asin(std::sin(incident) / ior);
  const double depth_below = 20, half_size = 0.05;
  // From (0, 1, 0) the ray meets the top face at x = tan(incident).
  const double exit_x = std::tan(incident) + thickness * std::tan(inside);
  const double refracted_x = exit_x + depth_below * std::tan(incident);
  const double straight_x = (1 + thickness + depth_below) * std::tan(incident);
  ASSERT_GT(std::abs(refracted_x - straight_x), 2 * half_size);
  ASSERT_GT(2 * thickness * std::tan(inside), 2 * half_size);  // internal bounces miss

  const auto radiance_at = [&](double target_x) {
    SceneDescription d = testing::EmptyScene();
    d.materials = {
        Material{
            .name = "glass", .diffuse = Rgb(0.0f), .transmissive = Rgb(1.0f), .ior = float(ior)},
        Emitter()};
    const float h = float(thickness);
    d.quads.push_back({{-50, 0, -50}, {0, 0, 100}, {100, 0, 0}, 0});   // top, normal +y
    d.quads.push_back({{-50, -h, -50}, {100, 0, 0}, {0, 0, 100}, 0});  // bottom, normal -y
    const float s = float(half_size);
    d.quads.push_back({{float(target_x) - s, float(-thickness - depth_below), -s},
                       {0, 0, 2 * s},
                       {2 * s, 0, 0},
                       1});
    const Scene scene(d);
    Ray ray;
    ray.origin = {0, 1, 0};
    ray.direction = {float(std::sin(incident)), -float(std::cos(incident)), 0};
    PixelCounts counts;
    return Integrator(scene, RenderSettings{}).Li(ray, {}, RandomStream(1), counts).x;
  };
  const double expected =
      (1 - FresnelReflectance(incident, 1, ior)) * (1 - FresnelReflectance(inside, ior, 1));
  EXPECT_NEAR(radiance_at(refracted_x), expected, 1e-5);
  EXPECT_EQ(radiance_at(straight_x), 0.0f);
}

INSTANTIATE_TEST_SUITE_P(IncidenceDegrees, SlabRefraction, ::testing::Values(20.0, 45.0, 70.0));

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
  return (std::acos(d) - d * std::sqrt(1 - d * d)) / kPiDouble;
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
