// The certificate of --shadows auto: the pyramid of a point's shadow rays to a quad light,
// and the separating-plane tests that say a primitive cannot block any of them. A wrong
// "separate" would lose a shadow, so the random test checks every such answer by tracing
// segments through the pyramid.

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/accel/light_volume.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <cmath>

namespace adaptrace {
namespace {

// A 1 x 1 light at height 4 above the origin, facing down.
const std::array<Vec3, 4> kLight = {Vec3(-0.5f, 4, -0.5f), Vec3(0.5f, 4, -0.5f),
                                    Vec3(0.5f, 4, 0.5f), Vec3(-0.5f, 4, 0.5f)};
const Vec3 kUp(0, 1, 0);

LightPyramid FromFloor(const Vec3& point) {
  const Vec3 origin = point + kUp * 2e-5f;  // off the floor, as OffsetRayOrigin puts it
  return MakeLightPyramid(origin, kUp, kLight, 1.0f - 1e-4f);
}

TEST(LightVolume, FloorAroundThePointDoesNotBlockButTheLightMustBeAbove) {
  const LightPyramid p = FromFloor(Vec3(0, 0, 0));
  const Vec3 floor[4] = {Vec3(-10, 0, -10), Vec3(10, 0, -10), Vec3(10, 0, 10), Vec3(-10, 0, 10)};
  EXPECT_FALSE(PolygonMayTouch(p, floor, 4));
  EXPECT_TRUE(LightAbovePlane(p.apex, kUp, kLight));
  EXPECT_FALSE(LightAbovePlane(Vec3(0, 5, 0), kUp, kLight));  // above the light
}

TEST(LightVolume, OccludersInsideOrAcrossThePyramidTouchIt) {
  const LightPyramid p = FromFloor(Vec3(0, 0, 0));
  // A thin wire across the middle of the pyramid, at height 2.
  const Vec3 wire[4] = {Vec3(-3, 2, -0.001f), Vec3(3, 2, -0.001f), Vec3(3, 2, 0.001f),
                        Vec3(-3, 2, 0.001f)};
  EXPECT_TRUE(PolygonMayTouch(p, wire, 4));
  // A tiny triangle wholly inside it.
  const Vec3 speck[3] = {Vec3(0, 1, 0), Vec3(0.01f, 1, 0), Vec3(0, 1, 0.01f)};
  EXPECT_TRUE(PolygonMayTouch(p, speck, 3));
  EXPECT_TRUE(SphereMayTouch(p, Vec3(0.1f, 3, 0), 0.01f));
  // A sphere beside a side of the pyramid (at height 3.9 the side is at x = 0.4875).
  EXPECT_TRUE(SphereMayTouch(p, Vec3(0.6f, 3.9f, 0), 0.13f));
  EXPECT_FALSE(SphereMayTouch(p, Vec3(0.6f, 3.9f, 0), 0.1f));
}

TEST(LightVolume, PrimitivesBesideThePyramidAreSeparated) {
  const LightPyramid p = FromFloor(Vec3(0, 0, 0));
  const Vec3 beside[3] = {Vec3(2, 1, 0), Vec3(3, 1, 0), Vec3(2, 3, 1)};
  EXPECT_FALSE(PolygonMayTouch(p, beside, 3));
  EXPECT_FALSE(SphereMayTouch(p, Vec3(2, 2, 0), 0.5f));
  EXPECT_FALSE(SphereMayTouch(p, Vec3(0, 5, 0), 0.5f));     // behind the light
  EXPECT_FALSE(SphereMayTouch(p, Vec3(0, -1, 0), 0.999f));  // under the floor
  // The light itself, where the rays stop short of it.
  EXPECT_FALSE(PolygonMayTouch(p, kLight.data(), 4));
}

// Whether segment a -> b crosses triangle t (Moller-Trumbore, double precision).
bool SegmentHitsTriangle(const Vec3& a, const Vec3& b, const Vec3* t) {
  const double ox = a.x, oy = a.y, oz = a.z, dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  const double e1x = t[1].x - t[0].x, e1y = t[1].y - t[0].y, e1z = t[1].z - t[0].z;
  const double e2x = t[2].x - t[0].x, e2y = t[2].y - t[0].y, e2z = t[2].z - t[0].z;
  const double px = dy * e2z - dz * e2y, py = dz * e2x - dx * e2z, pz = dx * e2y - dy * e2x;
  const double det = e1x * px + e1y * py + e1z * pz;
  if (std::abs(det) < 1e-18) return false;
  const double sx = ox - t[0].x, sy = oy - t[0].y, sz = oz - t[0].z;
  const double u = (sx * px + sy * py + sz * pz) / det;
  if (u < 0 || u > 1) return false;
  const double qx = sy * e1z - sz * e1y, qy = sz * e1x - sx * e1z, qz = sx * e1y - sy * e1x;
  const double v = (dx * qx + dy * qy + dz * qz) / det;
  if (v < 0 || u + v > 1) return false;
  const double s = (e2x * qx + e2y * qy + e2z * qz) / det;
  return s >= 0 && s <= 1;
}

// Random triangles around the pyramid: every one called separate is crossed by none of
// 400 segments from the apex to the (pulled-in) light, and a good share of those that
// such segments do cross are called touching (all of them, since a crossing is a touch).
TEST(LightVolume, NoSegmentCrossesATriangleCalledSeparate) {
  const RandomStream random(42);  // independent samples
  const LightPyramid p = FromFloor(Vec3(0.3f, 0, -0.2f));
  int separate = 0, crossed = 0;
  for (uint64_t i = 0; i < 3000; ++i) {
    const RandomStream r = random.Child(i);
    const Vec3 centre(r.Uniform(0) * 4 - 2, r.Uniform(1) * 4.5f, r.Uniform(2) * 4 - 2);
    const float size = 0.02f + r.Uniform(3) * 0.8f;
    Vec3 t[3];
    for (int c = 0; c < 3; ++c)
      t[c] = centre + Vec3(r.Uniform(4 + 3 * c) - 0.5f, r.Uniform(5 + 3 * c) - 0.5f,
                           r.Uniform(6 + 3 * c) - 0.5f) *
                          size;
    const bool touch = PolygonMayTouch(p, t, 3);
    bool hit = false;
    for (uint64_t k = 0; k < 400 && !hit; ++k) {
      const Vec2 st = r.Uniform2D(100 + k);
      const Vec3 target = p.corners[0] + (p.corners[1] - p.corners[0]) * st.x +
                          (p.corners[3] - p.corners[0]) * st.y;
      hit = SegmentHitsTriangle(p.apex, target, t);
    }
    if (hit) ++crossed;
    if (!touch) {
      ++separate;
      EXPECT_FALSE(hit) << "triangle " << i << " was called separate but a ray crosses it";
    }
  }
  EXPECT_GT(separate, 1000);  // the test says something about many triangles
  EXPECT_GT(crossed, 30);
}

// Through Embree: a floor, the light and a sphere over part of the floor.
TEST(LightVolume, AcceleratorCertifiesOnlyPointsThatNothingShades) {
  SceneDescription scene;
  scene.materials.push_back({});
  scene.quads.push_back({Vec3(-10, 0, 10), Vec3(20, 0, 0), Vec3(0, 0, -20), 0});
  scene.quad_lights.push_back({Vec3(-0.5f, 4, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), Rgb(1.0f)});
  scene.spheres.push_back({Vec3(0, 1, 0), 0.5f, 0, Vec3(0.0f)});
  const Accelerator accelerator(scene);
  const std::array<Vec3, 4> light = {Vec3(-0.5f, 4, -0.5f), Vec3(0.5f, 4, -0.5f),
                                     Vec3(0.5f, 4, 0.5f), Vec3(-0.5f, 4, 0.5f)};
  const auto may_block = [&](const Vec3& point) {
    const Vec3 origin = point + kUp * 2e-5f;
    return accelerator.MayBlock(MakeLightPyramid(origin, kUp, light, 1.0f - 1e-4f), 0, 0);
  };
  EXPECT_TRUE(may_block(Vec3(0, 0, 0)));      // under the sphere
  EXPECT_TRUE(may_block(Vec3(0.7f, 0, 0)));   // in its penumbra
  EXPECT_FALSE(may_block(Vec3(0.9f, 0, 0)));  // just outside it (by 0.02)
  EXPECT_FALSE(may_block(Vec3(6, 0, 0)));     // far to the side
  EXPECT_FALSE(may_block(Vec3(-5, 0, -5)));
}

// A random pyramid: an apex anywhere in a box, a random planar quad light (a rectangle of
// random orientation and size) in front of it, and the apex's "surface" normal pointing
// at the light.
LightPyramid RandomPyramid(const RandomStream& r) {
  const Vec3 apex(r.Uniform(0) * 6 - 3, r.Uniform(1) * 6 - 3, r.Uniform(2) * 6 - 3);
  const Vec3 centre =
      apex + Vec3(r.Uniform(3) - 0.5f, r.Uniform(4) - 0.5f, r.Uniform(5) - 0.5f) * 8;
  const Vec3 u = Normalize(Vec3(r.Uniform(6) - 0.5f, r.Uniform(7) - 0.5f, r.Uniform(8) - 0.5f));
  const Vec3 v = Normalize(Cross(u, centre - apex));
  const float a = 0.05f + r.Uniform(9) * 2, b = 0.05f + r.Uniform(10) * 2;
  const std::array<Vec3, 4> light = {centre - u * a - v * b, centre + u * a - v * b,
                                     centre + u * a + v * b, centre - u * a + v * b};
  return MakeLightPyramid(apex, Normalize(centre - apex), light, 1.0f - 1e-4f);
}

// BoxMayTouch is a filter before the exact tests: a box it rules out must hold nothing the
// exact tests would call touching, so every random triangle and sphere near random
// pyramids that they call touching has its bounding box called touching too. The tester's
// answers are the free functions' (same arithmetic, worked out once).
TEST(LightVolume, BoxFilterNeverRulesOutWhatTheExactTestsKeep) {
  const RandomStream random(7);
  int touching = 0, ruled_out = 0;
  for (uint64_t i = 0; i < 300; ++i) {
    const RandomStream rp = random.Child(i);
    const LightPyramid p = RandomPyramid(rp);
    const PyramidTester tester(p);
    for (uint64_t k = 0; k < 100; ++k) {
      const RandomStream r = rp.Child(1000 + k);
      // Around the pyramid: between the apex and the light, spread by up to its size.
      const float s = r.Uniform(0);
      const Vec3 along = p.apex + ((p.corners[0] + p.corners[2]) * 0.5f - p.apex) * s;
      const Vec3 centre =
          along + Vec3(r.Uniform(1) - 0.5f, r.Uniform(2) - 0.5f, r.Uniform(3) - 0.5f) * 3;
      const float size = 0.01f + r.Uniform(4) * r.Uniform(5) * 2;
      Vec3 t[4];
      for (int c = 0; c < 3; ++c)
        t[c] = centre + Vec3(r.Uniform(6 + 3 * c) - 0.5f, r.Uniform(7 + 3 * c) - 0.5f,
                             r.Uniform(8 + 3 * c) - 0.5f) *
                            size;
      t[3] = t[2] + (t[0] - t[1]);  // a parallelogram's fourth corner
      for (const int count : {3, 4}) {
        const bool touch = tester.PolygonMayTouch(t, count);
        ASSERT_EQ(touch, PolygonMayTouch(p, t, count));
        Vec3 lo = t[0], hi = t[0];
        for (int c = 1; c < count; ++c) lo = Min(lo, t[c]), hi = Max(hi, t[c]);
        const bool box = tester.BoxMayTouch(lo, hi);
        touching += touch;
        ruled_out += !box;
        if (touch) {
          EXPECT_TRUE(box) << "pyramid " << i << ", polygon " << k;
        }
      }
      const float radius = size * 0.5f;
      const bool touch = tester.SphereMayTouch(centre, radius);
      ASSERT_EQ(touch, SphereMayTouch(p, centre, radius));
      const bool box = tester.BoxMayTouch(centre - Vec3(radius), centre + Vec3(radius));
      if (touch) {
        EXPECT_TRUE(box) << "pyramid " << i << ", sphere " << k;
      }
    }
  }
  EXPECT_GT(touching, 3000);  // both kinds of answer are common
  EXPECT_GT(ruled_out, 20000);
}

// Through the accelerator's BoxTree: with many triangles (a mesh) near a light, MayBlock
// says what testing every triangle one by one says, for points all over the floor.
TEST(LightVolume, MayBlockOverATreeAgreesWithTestingEveryPrimitive) {
  SceneDescription scene;
  scene.materials.push_back({});
  scene.quads.push_back({Vec3(-10, 0, 10), Vec3(20, 0, 0), Vec3(0, 0, -20), 0});
  scene.quad_lights.push_back({Vec3(-0.5f, 4, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), Rgb(1.0f)});
  TriangleMesh mesh;
  mesh.source = "specks";
  const RandomStream random(11);
  for (uint32_t i = 0; i < 400; ++i) {  // small triangles scattered over the space below
    const RandomStream r = random.Child(i);
    const Vec3 c(r.Uniform(0) * 12 - 6, 0.2f + r.Uniform(1) * 3.6f, r.Uniform(2) * 12 - 6);
    for (int k = 0; k < 3; ++k)
      mesh.positions.push_back(c + Vec3(r.Uniform(3 + 3 * k) - 0.5f, r.Uniform(4 + 3 * k) - 0.5f,
                                        r.Uniform(5 + 3 * k) - 0.5f) *
                                       0.05f);
    mesh.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  scene.meshes.push_back(mesh);
  scene.spheres.push_back({Vec3(2, 1, 2), 0.3f, 0, Vec3(0.0f)});
  const Accelerator accelerator(scene);
  int blocked = 0, certified = 0;
  for (uint64_t k = 0; k < 400; ++k) {
    const Vec2 st = random.Child(5000 + k).Uniform2D(0);
    const Vec3 point(st.x * 16 - 8, 0, st.y * 16 - 8);
    const LightPyramid p = MakeLightPyramid(point + kUp * 2e-5f, kUp, kLight, 1.0f - 1e-4f);
    const PyramidTester tester(p);
    int touching = 0;
    for (const auto& tri : mesh.triangles) {
      const Vec3 v[3] = {mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]};
      touching += tester.PolygonMayTouch(v, 3);
    }
    touching += tester.SphereMayTouch(scene.spheres[0].center, scene.spheres[0].radius);
    const bool may_block = accelerator.MayBlock(p, 0, 0);
    if (touching > 0) {
      EXPECT_TRUE(may_block) << "point " << k;
    }
    // Without any primitive near (the floor is behind the surface), it certifies.
    if (touching == 0) {
      EXPECT_FALSE(may_block) << "point " << k;
    }
    blocked += touching > 0, certified += !may_block;
  }
  EXPECT_GT(blocked, 50);
  EXPECT_GT(certified, 50);
}

}  // namespace
}  // namespace adaptrace
