// Shading against closed forms: Lambert from a point light, and the exact irradiance of a
// quad light against brute-force quadrature of the irradiance integral.

#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace adaptrace {
namespace {

struct LambertCase {
  Vec3 light_position;
  float expected_cosine_over_r2;
};

class LambertPointLight : public ::testing::TestWithParam<LambertCase> {};

TEST_P(LambertPointLight, RadianceIsAlbedoOverPiTimesIntensityCosineOverR2) {
  SceneDescription description = testing::EmptyScene();
  description.spheres.push_back({{0, 0, 0}, 1.0f, 0});  // kd 0.5
  const Rgb intensity(10.0f, 5.0f, 2.0f);
  description.point_lights.push_back({GetParam().light_position, intensity});
  const Scene scene(description);
  const Integrator integrator(scene, RenderSettings{});
  Ray ray;
  ray.origin = {0, 0, 5};
  ray.direction = {0, 0, -1};  // meets the sphere at (0, 0, 1), normal +z
  PixelCounts counts;
  const Rgb radiance = integrator.Li(ray, {}, RandomStream(1), counts);
  const Rgb expected = intensity * (0.5f / kPi * GetParam().expected_cosine_over_r2);
  EXPECT_NEAR(radiance.x, expected.x, 1e-5f * expected.x + 1e-7f);
  EXPECT_NEAR(radiance.y, expected.y, 1e-5f * expected.y + 1e-7f);
  EXPECT_NEAR(radiance.z, expected.z, 1e-5f * expected.z + 1e-7f);
  EXPECT_EQ(counts.rays.shadow, GetParam().expected_cosine_over_r2 > 0 ? 1u : 0u);
}

INSTANTIATE_TEST_SUITE_P(Positions, LambertPointLight,
                         ::testing::Values(LambertCase{{0, 0, 3}, 1.0f / 4.0f},  // overhead, r = 2
                                           LambertCase{{0, 2, 3},
                                                       0.70710678f / 8.0f},  // 45 degrees
                                           LambertCase{{0, -4, 1 + 4 * 1.7320508f},
                                                       0.8660254f / 64.0f},  // 30 degrees, r = 8
                                           LambertCase{{0, 0, -3}, 0.0f}));  // behind: dark

TEST(LambertPointLight, OccluderCastsAShadow) {
  SceneDescription description = testing::EmptyScene();
  description.spheres.push_back({{0, 0, 0}, 1.0f, 0});
  description.spheres.push_back({{0, 0, 2}, 0.2f, 0});  // between the point and the light
  description.point_lights.push_back({{0, 0, 3}, Rgb(10.0f)});
  const Scene scene(description);
  PixelCounts counts;
  // Straight down the axis the small sphere blocks the light.
  Ray ray;
  ray.origin = {0, 0, 1.5f};
  ray.direction = {0, 0, -1};
  EXPECT_EQ(Integrator(scene, RenderSettings{}).Li(ray, {}, RandomStream(1), counts), Rgb(0.0f));
}

// Irradiance integral E = L * integral over the light of cos(theta) cos(theta') / r^2 dA,
// by the midpoint rule on a fine grid.
Rgb QuadratureIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  constexpr int kSteps = 600;
  const Vec3 light_normal = light.Normal();
  const float cell_area = light.Area() / (kSteps * kSteps);
  double sum = 0;
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {
      const Vec3 q = QuadLightPoint(light, (i + 0.5f) / kSteps, (j + 0.5f) / kSteps);
      const Vec3 d = q - p;
      const float r2 = Dot(d, d);
      const Vec3 w = d / std::sqrt(r2);
      const float cos_p = Dot(n, w), cos_q = -Dot(light_normal, w);
      if (cos_p > 0 && cos_q > 0) sum += cos_p * cos_q / r2 * cell_area;
    }
  return light.radiance * static_cast<float>(sum);
}

struct IrradianceCase {
  Vec3 point, normal;
};

class QuadIrradiance : public ::testing::TestWithParam<IrradianceCase> {};

TEST_P(QuadIrradiance, ClosedFormMatchesQuadrature) {
  // 2 x 1 light at height 2 facing down.
  const QuadLight light{{-1, 2, -0.5f}, {2, 0, 0}, {0, 0, 1}, Rgb(3.0f, 2.0f, 1.0f)};
  ASSERT_LT(light.Normal().y, 0);
  const Vec3 n = Normalize(GetParam().normal);
  const Rgb exact = QuadLightIrradiance(light, GetParam().point, n);
  const Rgb numeric = QuadratureIrradiance(light, GetParam().point, n);
  EXPECT_NEAR(exact.x, numeric.x, 2e-3f * numeric.x + 1e-5f);
  EXPECT_NEAR(exact.y, numeric.y, 2e-3f * numeric.y + 1e-5f);
  EXPECT_NEAR(exact.z, numeric.z, 2e-3f * numeric.z + 1e-5f);
}

INSTANTIATE_TEST_SUITE_P(Points, QuadIrradiance,
                         ::testing::Values(IrradianceCase{{0, 0, 0}, {0, 1, 0}},  // straight below
                                           IrradianceCase{{3, 0, 1}, {0, 1, 0}},  // off to the side
                                           IrradianceCase{{0, 0, 0}, {1, 1, 0}},  // tilted normal
                                           IrradianceCase{{0, 1.5f, 0},
                                                          {1, 0, 0}},  // light half below horizon
                                           IrradianceCase{{0.5f, 1.9f, 0}, {0, 1, 0}}  // very close
                                           ));

// Lambert's polygon formula in double precision, for a light wholly above the horizon.
double LambertIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  const Vec3 corners[4] = {light.corner, light.corner + light.edge_u,
                           light.corner + light.edge_u + light.edge_v, light.corner + light.edge_v};
  double v[4][3];
  for (int i = 0; i < 4; ++i) {
    const double d[3] = {double(corners[i].x) - p.x, double(corners[i].y) - p.y,
                         double(corners[i].z) - p.z};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) v[i][k] = d[k] / length;
  }
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    const double* a = v[i];
    const double* b = v[(i + 1) % 4];
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    const double sin_angle = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double angle = std::atan2(sin_angle, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    sum += angle * (n.x * c[0] + n.y * c[1] + n.z * c[2]) / sin_angle;
  }
  return 0.5 * std::abs(sum) * light.radiance.x;
}

// Irradiance is a solid-angle integral: scaling the light and the point together leaves it
// unchanged. Checked against double precision from a scale of 1e-6 (every corner nearer than
// the fast path's range) to 1e9 (farther), at random points and normals.
TEST(QuadIrradiance, MatchesDoublePrecisionAtEveryScale) {
  const QuadLight unit_light{{-1, 2, -0.5f}, {2, 0, 0}, {0, 0, 1}, Rgb(1.0f)};
  RandomStream random(0x1e7);
  int checked = 0;
  for (float scale : {1e-6f, 1e-3f, 1.0f, 1e3f, 1e6f, 1e9f}) {
    const QuadLight light{unit_light.corner * scale, unit_light.edge_u * scale,
                          unit_light.edge_v * scale, unit_light.radiance};
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      const Vec2 u = random.Uniform2D(2 * k), w = random.Uniform2D(2 * k + 1);
      const Vec3 p = Vec3(6 * u.x - 3, 1.9f * u.y - 1, 4 * w.x - 2) * scale;
      const Vec3 n = Normalize(Vec3(w.y - 0.5f, 1.0f, u.x - 0.5f));
      bool above = true;
      for (const Vec3& c :
           {light.corner, light.corner + light.edge_u, light.corner + light.edge_u + light.edge_v,
            light.corner + light.edge_v})
        above &= Dot(c - p, n) > 0;
      if (!above) continue;
      const double exact = LambertIrradiance(light, p, n);
      worst = std::max(worst, std::abs(QuadLightIrradiance(light, p, n).x - exact) / exact);
      ++checked;
    }
    // The atan polynomial's 1e-5 rad per edge: about 3e-4 of the irradiance at worst.
    EXPECT_LT(worst, 5e-4) << "scale " << scale;
  }
  EXPECT_GT(checked, 600);
}

TEST(QuadIrradiance, ZeroBehindTheLightOrBelowTheHorizon) {
  const QuadLight light{{-1, 2, -0.5f}, {2, 0, 0}, {0, 0, 1}, Rgb(1.0f)};
  EXPECT_EQ(QuadLightIrradiance(light, {0, 3, 0}, {0, -1, 0}), Rgb(0.0f));  // above: back side
  EXPECT_EQ(QuadLightIrradiance(light, {0, 0, 0}, {0, -1, 0}), Rgb(0.0f));  // facing away
}

}  // namespace
}  // namespace adaptrace
