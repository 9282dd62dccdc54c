// The uniform distributed-ray-tracing effects (Cook et al.) at shading points against exactly
// known answers: soft shadows under a quad light, glossy reflection and refraction through a
// slab, each estimate converging to its answer and the ray counts of the uniform methods
// exact.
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

using testing::CaseName;
using testing::Emitter;
using testing::ErrorStats;
using testing::ExpectFilmSumsToTotals;
using testing::kGrey;
using testing::kLight;
using testing::kSigmas;
using testing::LightScene;
using testing::PointAt;
using testing::Ratio;
using testing::RenderWith;
using testing::RmseRatio;
using testing::WithEffect;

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
  EXPECT_NEAR(exact.x, kGrey.diffuse.x / std::numbers::pi * quadrature.irradiance,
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
  const double incident = GetParam() * std::numbers::pi / 180, ior = 1.5, thickness = 1;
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

}  // namespace
}  // namespace adaptrace
