#include <adaptrace/accel/accelerator.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

Ray MakeRay(Vec3 origin, Vec3 direction, float time = 0) {
  Ray r;
  r.origin = origin;
  r.direction = direction;
  r.time = time;
  return r;
}

TEST(Accelerator, SphereHitMatchesHandComputedDistanceAndNormal) {
  SceneDescription scene = testing::EmptyScene();
  scene.spheres.push_back({{0, 0, -5}, 2.0f, 0});
  const Accelerator accelerator(scene);
  SurfaceHit hit;
  ASSERT_TRUE(accelerator.Intersect(MakeRay({0, 0, 0}, {0, 0, -1}), &hit));
  EXPECT_NEAR(hit.t, 3.0f, 1e-5f);
  EXPECT_NEAR(hit.point.z, -3.0f, 1e-5f);
  EXPECT_NEAR(hit.geometric_normal.z, 1.0f, 1e-5f);  // outward, towards the viewer
  // Off-centre ray: x = 1 meets the sphere where z = -5 + sqrt(4 - 1).
  ASSERT_TRUE(accelerator.Intersect(MakeRay({1, 0, 0}, {0, 0, -1}), &hit));
  EXPECT_NEAR(hit.t, 5.0f - std::sqrt(3.0f), 1e-4f);
  EXPECT_NEAR(hit.geometric_normal.x, 0.5f, 1e-4f);
  EXPECT_FALSE(accelerator.Intersect(MakeRay({2.1f, 0, 0}, {0, 0, -1}), &hit));
}

TEST(Accelerator, QuadHitInsideAndMissOutside) {
  SceneDescription scene = testing::EmptyScene();
  scene.quads.push_back({{-1, -1, -4}, {2, 0, 0}, {0, 2, 0}, 0});  // normal +z
  const Accelerator accelerator(scene);
  SurfaceHit hit;
  ASSERT_TRUE(accelerator.Intersect(MakeRay({0.5f, 0.5f, 0}, {0, 0, -1}), &hit));
  EXPECT_NEAR(hit.t, 4.0f, 1e-5f);
  EXPECT_NEAR(hit.geometric_normal.z, 1.0f, 1e-6f);
  EXPECT_FALSE(accelerator.Intersect(MakeRay({1.1f, 0, 0}, {0, 0, -1}), &hit));
  // Diagonal ray towards the quad's corner region (0.9, 0.9, -4).
  const Vec3 d = Normalize(Vec3(0.9f, 0.9f, -4));
  ASSERT_TRUE(accelerator.Intersect(MakeRay({0, 0, 0}, d), &hit));
  EXPECT_NEAR(hit.t, Length(Vec3(0.9f, 0.9f, -4)), 1e-4f);
}

TEST(Accelerator, TriangleHitAndInterpolatedNormal) {
  SceneDescription scene = testing::EmptyScene();
  TriangleMesh mesh;
  mesh.source = "test";
  mesh.positions = {{0, 0, -2}, {1, 0, -2}, {0, 1, -2}};
  mesh.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}};
  scene.meshes.push_back(mesh);
  const Accelerator accelerator(scene);
  SurfaceHit hit;
  ASSERT_TRUE(accelerator.Intersect(MakeRay({0.25f, 0.25f, 0}, {0, 0, -1}), &hit));
  EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
  EXPECT_NEAR(hit.geometric_normal.z, 1.0f, 1e-6f);
  // Barycentric (u, v) = (0.25, 0.25): n = 0.75 z + 0.25 x, normalised.
  const Vec3 expected = Normalize(Vec3(0.25f, 0, 0.75f));
  EXPECT_NEAR(hit.shading_normal.x, expected.x, 1e-4f);
  EXPECT_NEAR(hit.shading_normal.z, expected.z, 1e-4f);
  EXPECT_FALSE(accelerator.Intersect(MakeRay({0.6f, 0.6f, 0}, {0, 0, -1}), &hit));
}

TEST(Accelerator, OcclusionRespectsSegmentEnd) {
  SceneDescription scene = testing::EmptyScene();
  scene.spheres.push_back({{0, 0, -5}, 1.0f, 0});
  const Accelerator accelerator(scene);
  Ray r = MakeRay({0, 0, 0}, {0, 0, -1});
  r.tmax = 3.9f;  // stops short of the sphere (front at t = 4)
  EXPECT_FALSE(accelerator.Occluded(r));
  r.tmax = 4.1f;
  EXPECT_TRUE(accelerator.Occluded(r));
}

TEST(Accelerator, MovingSphereIsWhereItsVelocityPutsItAtEachTime) {
  SceneDescription scene = testing::EmptyScene();
  scene.camera.shutter_open = 0;
  scene.camera.shutter_close = 1;
  scene.spheres.push_back({{0, 0, -5}, 0.5f, 0, {4, 0, 0}});  // moves x: 0 -> 4
  const Accelerator accelerator(scene);
  SurfaceHit hit;
  EXPECT_TRUE(accelerator.Intersect(MakeRay({0, 0, 0}, {0, 0, -1}, 0.0f), &hit));
  EXPECT_FALSE(accelerator.Intersect(MakeRay({0, 0, 0}, {0, 0, -1}, 0.5f), &hit));
  EXPECT_TRUE(accelerator.Intersect(MakeRay({2, 0, 0}, {0, 0, -1}, 0.5f), &hit));
  EXPECT_TRUE(accelerator.Intersect(MakeRay({4, 0, 0}, {0, 0, -1}, 1.0f), &hit));
}

TEST(Accelerator, PacketAgreesWithSingleRays) {
  SceneDescription scene = testing::EmptyScene();
  scene.spheres.push_back({{0, 0, -5}, 1.0f, 0});
  scene.quads.push_back({{-5, -5, -8}, {10, 0, 0}, {0, 10, 0}, 0});
  const Accelerator accelerator(scene);
  Ray rays[Accelerator::kPacketSize];
  for (int i = 0; i < Accelerator::kPacketSize; ++i)
    rays[i] = MakeRay({0, 0, 0}, Normalize(Vec3(-0.35f + 0.1f * i, 0.05f, -1)));
  HitPacket packet;
  for (int count : {8, 5}) {
    accelerator.IntersectPacket(rays, count, &packet);
    for (int i = 0; i < Accelerator::kPacketSize; ++i) {
      if (i >= count) {  // no ray: no hit
        EXPECT_FALSE(packet.found[i]) << i;
        continue;
      }
      SurfaceHit single;
      ASSERT_EQ(packet.found[i], accelerator.Intersect(rays[i], &single)) << i;
      EXPECT_EQ(packet.direction[i], rays[i].direction) << i;
      EXPECT_EQ(packet.time[i], rays[i].time) << i;
      if (packet.found[i]) {
        const SurfaceHit hit = packet[i];
        EXPECT_EQ(hit.t, single.t) << i;
        EXPECT_EQ(hit.material, single.material) << i;
        EXPECT_EQ(hit.light, single.light) << i;
        EXPECT_EQ(hit.scale, single.scale) << i;
      }
    }
  }
}

// Shading loads a packet's lanes as whole vectors, so IntersectPacket writes every lane: the
// lanes that missed and those past the rays get finite stand-ins, with unit normals, no light
// and a positive scale.
TEST(Accelerator, PacketLanesWithoutAHitHoldFiniteStandIns) {
  SceneDescription scene = testing::EmptyScene();
  scene.spheres.push_back({{0, 0, -5}, 1.0f, 0});
  const Accelerator accelerator(scene);
  Ray rays[Accelerator::kPacketSize];
  for (int i = 0; i < Accelerator::kPacketSize; ++i)  // even lanes hit, odd ones look away
    rays[i] = MakeRay({0, 0, 0}, i % 2 == 0 ? Vec3(0, 0, -1) : Vec3(0, 0, 1));
  HitPacket packet;
  // Garbage first, so a lane left unwritten shows.
  std::fill_n(reinterpret_cast<unsigned char*>(&packet), sizeof packet, 0xff);
  accelerator.IntersectPacket(rays, 5, &packet);
  for (int i = 0; i < Accelerator::kPacketSize; ++i) {
    EXPECT_EQ(packet.found[i], i < 5 && i % 2 == 0) << i;
    const SurfaceHit hit = packet[i];
    for (float v : {hit.t, hit.point.x, hit.point.y, hit.point.z, hit.scale, packet.time[i],
                    packet.direction.x[i], packet.direction.y[i], packet.direction.z[i]})
      EXPECT_TRUE(std::isfinite(v)) << i;
    EXPECT_FLOAT_EQ(Length(hit.geometric_normal), 1.0f) << i;
    EXPECT_FLOAT_EQ(Length(hit.shading_normal), 1.0f) << i;
    EXPECT_GT(hit.scale, 0) << i;
    if (!packet.found[i]) {
      EXPECT_EQ(hit.light, -1) << i;
      EXPECT_EQ(hit.material, 0) << i;
    }
  }
}

}  // namespace
}  // namespace adaptrace
