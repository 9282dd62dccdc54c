// Solid-angle sampling of rectangles: the solid angle against closed forms, the samples on the
// light, equal (u, v) areas to equal solid angles, and irradiance estimated from the samples
// against Lambert's closed form.

#include <adaptrace/render/lights.h>
#include <adaptrace/render/spherical_rectangle.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::kSigmas;
using testing::Moments;
using testing::SolidAngleIrradiance;

// A rectangle of sides a x b centred on the axis at distance d: 4 asin(ab / sqrt((a^2+4d^2)
// (b^2+4d^2))).
double OnAxisSolidAngle(double a, double b, double d) {
  return 4 * std::asin(a * b / std::sqrt((a * a + 4 * d * d) * (b * b + 4 * d * d)));
}

TEST(SphericalRectangle, SolidAngleOnAxisMatchesTheClosedForm) {
  for (double d : {0.01, 0.5, 1.0, 3.0, 100.0, 1e4}) {
    const SphericalRectangle rect({0, 0, 0}, {-1, -0.5f, static_cast<float>(d)}, {2, 0, 0},
                                  {0, 1, 0});
    const double expected = OnAxisSolidAngle(2, 1, d);
    EXPECT_NEAR(rect.solid_angle(), expected, 1e-4 * expected) << "distance " << d;
  }
}

TEST(SphericalRectangle, EitherSideAndEitherWindingSeeTheSameSolidAngle) {
  const Vec3 corner{-0.3f, 0.2f, 2}, u{1.5f, 0, 0}, v{0, 0.7f, 0};
  const double front = SphericalRectangle({0, 0, 0}, corner, u, v).solid_angle();
  EXPECT_NEAR(SphericalRectangle({0, 0, 0}, corner, v, u).solid_angle(), front, 1e-6);
  EXPECT_NEAR(SphericalRectangle({0, 0, 4}, corner, u, v).solid_angle(), front, 1e-6);
  EXPECT_EQ(SphericalRectangle({5, 5, 2}, corner, u, v).solid_angle(), 0.0);  // in its plane
}

// A tilted, off-axis rectangle and a point that sees it obliquely.
struct ObliqueRectangle {
  Vec3 origin{0.3f, -0.2f, 0.1f};
  Vec3 corner{-1, 0.5f, 1.5f};
  Vec3 edge_u = Vec3{1.6f, 0, 0.8f};
  Vec3 edge_v = Vec3{0, 1.1f, 0};
};

TEST(SphericalRectangle, SamplesLieOnTheRectangleAndCornersMapToCorners) {
  const ObliqueRectangle s;
  const SphericalRectangle rect(s.origin, s.corner, s.edge_u, s.edge_v);
  const Vec3 normal = Normalize(Cross(s.edge_u, s.edge_v));
  RandomStream random(3);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p = rect.Sample(random.Uniform2D(k));
    const Vec3 d = p - s.corner;
    EXPECT_NEAR(Dot(d, normal), 0, 1e-5);
    const float su = Dot(d, s.edge_u) / Dot(s.edge_u, s.edge_u);
    const float sv = Dot(d, s.edge_v) / Dot(s.edge_v, s.edge_v);
    EXPECT_GE(su, -1e-5f);
    EXPECT_LE(su, 1 + 1e-5f);
    EXPECT_GE(sv, -1e-5f);
    EXPECT_LE(sv, 1 + 1e-5f);
  }
  const auto near = [](const Vec3& a, const Vec3& b) { return Length(a - b) < 1e-4f; };
  EXPECT_TRUE(near(rect.Sample({0, 0}), s.corner));
  EXPECT_TRUE(near(rect.Sample({1, 0}), s.corner + s.edge_u));
  EXPECT_TRUE(near(rect.Sample({0, 1}), s.corner + s.edge_v));
  EXPECT_TRUE(near(rect.Sample({1, 1}), s.corner + s.edge_u + s.edge_v));
}

TEST(SphericalRectangle, EqualAreasOfTheSquareGoToEqualSolidAngles) {
  // Cell (i, j) of an 8 x 8 grid over (u, v): the solid angle of the patch of the light its
  // four corners map to (a quadrilateral close to a rectangle) is 1/64 of the total.
  const ObliqueRectangle s;
  const SphericalRectangle rect(s.origin, s.corner, s.edge_u, s.edge_v);
  constexpr int kCells = 8;
  const auto direction = [&](float u, float v) {
    return Normalize(rect.Sample({u, v}) - s.origin);
  };
  // The solid angle of a spherical triangle (Van Oosterom and Strackee).
  const auto triangle = [](Vec3 a, Vec3 b, Vec3 c) {
    const double numerator = Dot(a, Cross(b, c));
    const double denominator = 1 + Dot(a, b) + Dot(b, c) + Dot(c, a);
    return 2 * std::atan2(std::abs(numerator), denominator);
  };
  double total = 0;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const float u0 = static_cast<float>(i) / kCells, u1 = static_cast<float>(i + 1) / kCells;
      const float v0 = static_cast<float>(j) / kCells, v1 = static_cast<float>(j + 1) / kCells;
      const Vec3 a = direction(u0, v0), b = direction(u1, v0), c = direction(u1, v1),
                 d = direction(u0, v1);
      const double cell = triangle(a, b, c) + triangle(a, c, d);
      total += cell;
      EXPECT_NEAR(cell, rect.solid_angle() / (kCells * kCells), 2e-3 * rect.solid_angle())
          << "cell " << i << ", " << j;
    }
  EXPECT_NEAR(total, rect.solid_angle(), 1e-3 * rect.solid_angle());
}

TEST(SphericalRectangle, EstimatesIrradianceWithoutBias) {
  // E = integral of L cos(theta) over the solid angle: (solid angle / N) sum L cos(theta_k)
  // against Lambert's formula, for points that see the light at every angle.
  QuadLight light;
  light.corner = {-1, 2, -0.5f};
  light.edge_u = {2, 0, 0};
  light.edge_v = {0, 0, 1.2f};
  light.radiance = {1, 1, 1};
  RandomStream random(11);
  for (const Vec3 normal :
       {Vec3{0, 1, 0}, Normalize(Vec3{1, 1, 0}), Normalize(Vec3{0.2f, 1, -0.7f})})
    for (const Vec3 point : {Vec3{0, 0, 0}, Vec3{1.5f, 1.2f, 0.3f}, Vec3{-3, 0, 2}}) {
      const double exact = QuadLightIrradiance(light, point, normal).x;
      const SphericalRectangle rect(point, light.corner, light.edge_u, light.edge_v);
      const Moments estimate = SolidAngleIrradiance(rect, point, normal, random, 20000);
      EXPECT_NEAR(estimate.mean(), exact, kSigmas * estimate.standard_error() + 1e-6)
          << "point " << point.x << " " << point.y;
    }
}

TEST(SphericalRectangle, FarSmallLightsStayFiniteAndOnTheLight) {
  const SphericalRectangle rect({0, 0, 0}, {5000, -0.05f, 20000}, {0.1f, 0, 0}, {0, 0.1f, 0});
  const double expected = 0.01 * 20000 / std::pow(5000.0 * 5000 + 20000.0 * 20000, 1.5);
  EXPECT_NEAR(rect.solid_angle(), expected, 0.02 * expected);
  RandomStream random(5);
  for (int k = 0; k < 100; ++k) {
    const Vec3 p = rect.Sample(random.Uniform2D(k));
    EXPECT_NEAR(p.z, 20000, 0.01);
    EXPECT_GE(p.x, 5000 - 1e-3);
    EXPECT_LE(p.x, 5000.1 + 1e-3);
  }
}

TEST(SphericalRectangle, RecognisesRectangles) {
  EXPECT_TRUE(IsRectangle({2, 0, 0}, {0, 0, 3}));
  EXPECT_FALSE(IsRectangle({2, 0, 0}, {1, 0, 3}));
}

}  // namespace
}  // namespace adaptrace
