#include <adaptrace/render/camera.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace adaptrace {
namespace {

CameraDescription LookDownMinusZ(float fov) {
  CameraDescription d;
  d.eye = {1, 2, 3};
  d.target = {1, 2, -7};
  d.up = {0, 1, 0};
  d.vertical_fov_degrees = fov;
  return d;
}

TEST(Camera, CentreRayPointsAtTarget) {
  const Camera camera(LookDownMinusZ(60), 200, 100);
  const Ray r = camera.GenerateRay({{100, 50}});
  EXPECT_EQ(r.origin, Vec3(1, 2, 3));
  EXPECT_NEAR(r.direction.x, 0, 1e-6f);
  EXPECT_NEAR(r.direction.y, 0, 1e-6f);
  EXPECT_NEAR(r.direction.z, -1, 1e-6f);
}

TEST(Camera, EdgeRaysSpanTheFieldOfView) {
  const Camera camera(LookDownMinusZ(90), 200, 100);
  // Top edge centre: 45 degrees up. Right edge centre: atan(2 * tan 45) to the right.
  const Ray top = camera.GenerateRay({{100, 0}});
  EXPECT_NEAR(top.direction.y, std::sin(kPi / 4), 1e-5f);
  EXPECT_NEAR(top.direction.z, -std::cos(kPi / 4), 1e-5f);
  const Ray right = camera.GenerateRay({{200, 50}});
  EXPECT_NEAR(right.direction.x / -right.direction.z, 2.0f, 1e-5f);
  const Ray bottom_left = camera.GenerateRay({{0, 100}});
  EXPECT_LT(bottom_left.direction.x, 0);
  EXPECT_LT(bottom_left.direction.y, 0);
}

TEST(Camera, ZeroApertureLensSampleEqualsPinhole) {
  CameraDescription d = LookDownMinusZ(50);
  const Camera pinhole(d, 64, 48);
  d.aperture_radius = 0;
  d.focus_distance = 3;
  const Camera lens(d, 64, 48);
  const Ray a = pinhole.GenerateRay({{10.5f, 20.25f}, {0.9f, 0.1f}, 0.3f});
  const Ray b = lens.GenerateRay({{10.5f, 20.25f}, {0.9f, 0.1f}, 0.3f});
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.direction, b.direction);
  EXPECT_EQ(b.time, 0.3f);
}

// A pixel's lens samples are made four at a time; one sample alone is a lane of that, and
// a pinhole's batch is its rays one by one: the same bits either way, the disc centre too.
TEST(Camera, RaysMadeTogetherHaveTheBitsOfRaysMadeAlone) {
  CameraDescription d = LookDownMinusZ(50);
  d.aperture_radius = 0.3f;
  d.focus_distance = 5;
  for (const float aperture : {0.3f, 0.0f}) {
    d.aperture_radius = aperture;
    const Camera camera(d, 64, 48);
    for (int count = 1; count <= 9; ++count) {
      std::vector<CameraSample> samples(count);
      for (int k = 0; k < count; ++k)
        samples[k] = {{3.5f * k, 47.0f - 5 * k}, {0.11f * k, 0.9f - 0.1f * k}, 0.1f * k};
      samples[0].lens = {0.5f, 0.5f};  // the disc's centre
      std::vector<Ray> batch(count);
      camera.GenerateRays(samples.data(), count, batch.data());
      for (int k = 0; k < count; ++k) {
        const Ray alone = camera.GenerateRay(samples[k]);
        EXPECT_EQ(alone.origin, batch[k].origin) << "lane " << k << " of " << count;
        EXPECT_EQ(alone.direction, batch[k].direction) << "lane " << k << " of " << count;
        EXPECT_EQ(alone.time, batch[k].time);
        EXPECT_NEAR(Length(batch[k].direction), 1.0f, 1e-6f);
      }
    }
  }
}

TEST(Camera, ThinLensRaysMeetOnThePlaneOfFocus) {
  CameraDescription d = LookDownMinusZ(50);
  d.aperture_radius = 0.5f;
  d.focus_distance = 4;
  const Camera camera(d, 64, 48);
  const Vec2 film{40.0f, 10.0f};
  Vec3 first_point;
  for (int i = 0; i < 4; ++i) {
    const Ray r = camera.GenerateRay({film, {0.1f + 0.25f * i, 0.8f - 0.2f * i}});
    const float t = (-1.0f - r.origin.z) / r.direction.z;  // plane of focus: z = 3 - 4
    const Vec3 p = r.origin + r.direction * t;
    if (i == 0) first_point = p;
    EXPECT_NEAR(p.x, first_point.x, 1e-4f);
    EXPECT_NEAR(p.y, first_point.y, 1e-4f);
  }
}

TEST(Camera, UnitDiscMapStaysInsideTheDisc) {
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const Vec2 p = SampleUnitDisc({i / 10.0f, j / 10.0f});
      EXPECT_LE(p.x * p.x + p.y * p.y, 1.0f + 1e-5f);
    }
}

// The concentric map with its sines and cosines from libm, in double precision.
TEST(Camera, UnitDiscMapMatchesTheConcentricMapExactly) {
  double worst = 0;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) {
      const Vec2 u{i / 200.0f, j / 200.0f};
      const double a = 2.0 * u.x - 1, b = 2.0 * u.y - 1;
      double r = 0, phi = 0;
      if (std::abs(a) > std::abs(b)) {
        r = a, phi = (M_PI / 4) * (b / a);
      } else if (b != 0) {
        r = b, phi = M_PI / 2 - (M_PI / 4) * (a / b);
      }
      const Vec2 p = SampleUnitDisc(u);
      worst =
          std::max({worst, std::abs(p.x - r * std::cos(phi)), std::abs(p.y - r * std::sin(phi))});
    }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace adaptrace
