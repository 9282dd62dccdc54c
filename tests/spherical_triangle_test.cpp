// Solid-angle sampling of triangles: the solid angle against an independent formula, the
// samples on the triangle, equal (u, v) areas to equal solid angles, and irradiance estimated
// from the samples against Lambert's closed form for a polygon.

#include <adaptrace/render/spherical_triangle.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::kSigmas;
using testing::Moments;
using testing::SolidAngleIrradiance;

constexpr double kPi = 3.14159265358979323846;

// The angle excess of the spherical triangle, in double: an independent check of the solid
// angle for triangles that are not too small.
double AngleExcess(Vec3 o, Vec3 a, Vec3 b, Vec3 c) {
  const auto unit = [&](Vec3 p) {
    const double x = p.x - o.x, y = p.y - o.y, z = p.z - o.z, l = std::sqrt(x * x + y * y + z * z);
    return std::array<double, 3>{x / l, y / l, z / l};
  };
  const auto cross = [](std::array<double, 3> p, std::array<double, 3> q) {
    return std::array<double, 3>{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                                 p[0] * q[1] - p[1] * q[0]};
  };
  const auto dot = [](std::array<double, 3> p, std::array<double, 3> q) {
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
  };
  const auto angle = [&](std::array<double, 3> p, std::array<double, 3> q,
                         std::array<double, 3> r) {
    const auto n1 = cross(p, q), n2 = cross(p, r);
    return std::acos(std::clamp(dot(n1, n2) / std::sqrt(dot(n1, n1) * dot(n2, n2)), -1.0, 1.0));
  };
  const auto A = unit(a), B = unit(b), C = unit(c);
  return angle(A, B, C) + angle(B, C, A) + angle(C, A, B) - kPi;
}

struct Triangle {
  Vec3 origin, a, b, c;
};
const Triangle kTriangles[] = {
    {{0, 0, 0}, {-1, 2, -1}, {1.5f, 2.2f, -0.5f}, {0.2f, 1.8f, 1.4f}},
    {{0.3f, -0.1f, 0.2f}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}},  // an octant, seen obliquely
    {{0, 0, 0}, {-0.2f, 1, -0.2f}, {0.2f, 1, -0.2f}, {0, 1, 0.3f}},
};

TEST(SphericalTriangle, SolidAngleMatchesTheAngleExcessEitherWindingAndSide) {
  for (const Triangle& t : kTriangles) {
    const double expected = AngleExcess(t.origin, t.a, t.b, t.c);
    EXPECT_NEAR(SphericalTriangle(t.origin, t.a, t.b, t.c).solid_angle(), expected, 1e-5);
    EXPECT_NEAR(SphericalTriangle(t.origin, t.a, t.c, t.b).solid_angle(), expected, 1e-5);
  }
  // An octant of the sphere from its centre: pi / 2.
  EXPECT_NEAR(SphericalTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}).solid_angle(), kPi / 2,
              1e-6);
  EXPECT_EQ(SphericalTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}).solid_angle(), 0.0);
}

TEST(SphericalTriangle, SamplesLieOnTheTriangle) {
  RandomStream random(2);
  for (const Triangle& t : kTriangles) {
    const SphericalTriangle tri(t.origin, t.a, t.b, t.c);
    const Vec3 n = Cross(t.b - t.a, t.c - t.a);
    for (int k = 0; k < 1000; ++k) {
      const Vec3 p = tri.Sample(random.Uniform2D(k));
      // Barycentric coordinates (of b and c) all within [0, 1].
      const Vec3 e0 = t.b - t.a, e1 = t.c - t.a, d = p - t.a;
      const float d00 = Dot(e0, e0), d01 = Dot(e0, e1), d11 = Dot(e1, e1);
      const float det = d00 * d11 - d01 * d01;
      const float beta = (d11 * Dot(d, e0) - d01 * Dot(d, e1)) / det;
      const float gamma = (d00 * Dot(d, e1) - d01 * Dot(d, e0)) / det;
      EXPECT_NEAR(Dot(d, n) / Length(n), 0, 1e-4);
      EXPECT_GE(beta, -1e-4f);
      EXPECT_GE(gamma, -1e-4f);
      EXPECT_LE(beta + gamma, 1 + 1e-4f);
    }
  }
}

TEST(SphericalTriangle, EqualAreasOfTheSquareGoToEqualSolidAngles) {
  // The image of each cell of an 8 x 8 grid over (u, v), a curved quadrilateral on the
  // sphere, measured as two spherical triangles of its corners' directions (cells are small,
  // so that is close): 1/64 of the whole each.
  for (const Triangle& t : kTriangles) {
    const SphericalTriangle tri(t.origin, t.a, t.b, t.c);
    constexpr int kCells = 8;
    const auto point = [&](int i, int j) {
      return tri.Sample({static_cast<float>(i) / kCells, static_cast<float>(j) / kCells});
    };
    for (int i = 0; i < kCells; ++i)
      for (int j = 0; j < kCells; ++j) {
        const Vec3 p00 = point(i, j), p10 = point(i + 1, j), p11 = point(i + 1, j + 1),
                   p01 = point(i, j + 1);
        double cell = 0;
        if (j == 0)  // the cells along v = 0 all share the vertex b: triangles
          cell = SphericalTriangle(t.origin, p00, p11, p01).solid_angle();
        else
          cell = SphericalTriangle(t.origin, p00, p10, p11).solid_angle() +
                 SphericalTriangle(t.origin, p00, p11, p01).solid_angle();
        EXPECT_NEAR(cell, tri.solid_angle() / (kCells * kCells), 0.01 * tri.solid_angle())
            << "cell " << i << ", " << j;
      }
  }
}

// Irradiance from a triangle of unit radiance at `origin` with normal `n`: Lambert's formula,
// E = 1/2 sum over edges of the edge's angle times the edge plane's unit normal, dotted with
// n (the triangle entirely above the horizon).
double LambertIrradiance(const Triangle& t, const Vec3& n) {
  const Vec3 v[3] = {Normalize(t.a - t.origin), Normalize(t.b - t.origin),
                     Normalize(t.c - t.origin)};
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 p = v[i], q = v[(i + 1) % 3];
    const double angle = std::acos(std::clamp(static_cast<double>(Dot(p, q)), -1.0, 1.0));
    sum += angle * Dot(Normalize(Cross(p, q)), n);
  }
  return std::abs(sum) / 2;
}

TEST(SphericalTriangle, EstimatesIrradianceWithoutBias) {
  RandomStream random(7);
  const Vec3 up{0, 1, 0};
  for (const Triangle& t : kTriangles) {
    if (t.a.y <= t.origin.y || t.b.y <= t.origin.y || t.c.y <= t.origin.y) continue;
    const SphericalTriangle tri(t.origin, t.a, t.b, t.c);
    const Moments estimate = SolidAngleIrradiance(tri, t.origin, up, random, 20000);
    EXPECT_NEAR(estimate.mean(), LambertIrradiance(t, up),
                kSigmas * estimate.standard_error() + 1e-6);
  }
}

TEST(SphericalTriangle, FarSmallTrianglesStayOnTheTriangle) {
  const Vec3 a{3000, 0, 10000}, b{3000.1f, 0, 10000}, c{3000, 0.1f, 10000};
  const SphericalTriangle tri({0, 0, 0}, a, b, c);
  const double expected = 0.005 * 10000 / std::pow(3000.0 * 3000 + 10000.0 * 10000, 1.5);
  EXPECT_NEAR(tri.solid_angle(), expected, 0.02 * expected);
  RandomStream random(1);
  for (int k = 0; k < 100; ++k) {
    const Vec3 p = tri.Sample(random.Uniform2D(k));
    EXPECT_NEAR(p.z, 10000, 0.01);
    EXPECT_GE(p.x, 3000 - 1e-2);
    EXPECT_LE(p.x, 3000.1 + 1e-2);
  }
}

}  // namespace
}  // namespace adaptrace
