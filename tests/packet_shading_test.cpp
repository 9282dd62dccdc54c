// Packet shading (Integrator::ShadePacket, DirectLighting::EstimatePacket,
// QuadLightIrradiancePacket, Accelerator::OccludedPacket) must give what the one-at-a-time
// code gives, bit for bit and count for count: the renderer uses the packets for camera rays,
// and the tests of everything else rest on the scalar code.

#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/gltf_materials.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/texture_loading.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

constexpr int kLanes = Accelerator::kPacketSize;

using testing::ExpectSameCounts;
using testing::SameBits;

// The default scene with what it lacks for this test: a point light, a second quad light
// tilted so that many points see it partly or wholly below their horizon, and a glass ball.
SceneDescription MixedScene() {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.point_lights.push_back({{2.5f, 3.0f, 2.0f}, Rgb(6.0f)});
  scene.quad_lights.push_back({{3.0f, 0.2f, -2.0f}, {0, 2.5f, 0}, {0, 0, 2.5f}, Rgb(4.0f)});
  const int glass = scene.AddMaterial(
      {.name = "glass", .diffuse = Rgb(0.0f), .transmissive = Rgb(0.9f), .ior = 1.5f});
  scene.spheres.push_back({{0.2f, 0.45f, 1.8f}, 0.45f, glass});
  return scene;
}

// MixedScene with a spot and a directional light (one shadow ray each, like point lights).
SceneDescription PunctualScene() {
  SceneDescription scene = MixedScene();
  scene.spot_lights.push_back(
      {{-1.0f, 3.5f, 1.5f}, Normalize(Vec3{0.3f, -1, -0.4f}), Rgb(20.0f), 15, 40});
  scene.directional_lights.push_back({Normalize(Vec3{-0.5f, -1, -0.3f}), Rgb(0.8f, 0.7f, 0.6f)});
  return scene;
}

// PunctualScene with triangle lights (a tilted one that many points see cut by their
// horizon) and a constant environment; ManyTriangles with more than DirectLighting
// picks among (a strip of 12 over the floor).
SceneDescription TriangleScene() {
  SceneDescription scene = PunctualScene();
  scene.triangle_lights.push_back(
      {{Vec3{-2.0f, 3.8f, -1.0f}, Vec3{-1.0f, 3.8f, 0.5f}, Vec3{-2.5f, 3.8f, 0.8f}}, Rgb(9.0f)});
  scene.triangle_lights.push_back(
      {{Vec3{2.8f, 0.3f, 0.5f}, Vec3{2.8f, 2.0f, 1.5f}, Vec3{2.8f, 0.5f, 2.5f}}, Rgb(5.0f)});
  EnvironmentLight sky;
  sky.colour = Rgb(0.1f, 0.12f, 0.2f);
  scene.environment = sky;
  return scene;
}
SceneDescription ManyTriangles() {
  SceneDescription scene = MakeBuiltinScene("default");
  for (int i = 0; i < 12; ++i) {
    const float x = -2.5f + 0.4f * static_cast<float>(i);
    scene.triangle_lights.push_back(
        {{Vec3{x, 3.5f, -0.5f}, Vec3{x + 0.3f, 3.5f, -0.5f}, Vec3{x, 3.5f, 0.5f}}, Rgb(6.0f)});
  }
  return scene;
}

// MixedScene with textures: a filtered checker on the floor and on a sphere, an image
// texture on the back wall's colour and a glTF-style metallic-roughness material whose
// roughness and metal vary per texel (some points mirror, some do not).
SceneDescription TexturedScene() {
  SceneDescription scene = MixedScene();
  scene.textures.push_back(MakeCheckerTexture(6, Rgb(0.1f, 0.2f, 0.8f), Rgb(0.9f, 0.8f, 0.2f)));
  std::vector<Rgb> texels;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      texels.push_back(Rgb(float(x) / 7, float(y) / 7, float((x + y) % 2)));
  scene.textures.push_back(MakeImageTexture(8, 8, texels, "gradient"));
  for (Material& m : scene.materials) m.textures.diffuse = 0;  // every material checkered
  Material metal;
  metal.name = "textured metal";
  metal.metallic_roughness = {
      .used = true, .base_colour = Rgb(0.9f, 0.7f, 0.5f), .metallic = 1, .roughness = 1};
  ApplyMetallicRoughness(metal.metallic_roughness, metal);
  metal.textures.diffuse = 1;
  metal.textures.metallic_roughness = 1;
  const int textured_metal = scene.AddMaterial(metal);
  scene.spheres.push_back({{-1.2f, 0.6f, 1.0f}, 0.6f, textured_metal});
  scene.quads.push_back({{-3, 0, -3.5f}, {6, 0, 0}, {0, 4, 0}, textured_metal});
  return scene;
}

struct PacketCase {
  std::string name;
  SceneDescription (*scene)();
  Method shadows;
  int shadow_rays = 8;
  int glossy_rays = 0;  // > 0: uniform glossy reflection (with MIS, the default)
};
void PrintTo(const PacketCase& c, std::ostream* out) { *out << c.name; }

class PacketShading : public ::testing::TestWithParam<PacketCase> {};

// Random camera rays, packets of every size from 1 to 8, some lanes aimed past the scene:
// each lane's colour and counts from ShadePacket equal Shade's for that lane alone, and a
// packet whose lanes share one PixelCounts (as a pixel's samples do) sums the same.
TEST_P(PacketShading, EqualsShadingEachRayAlone) {
  SceneDescription description = GetParam().scene();
  description.image = {64, 48};
  description.render = {};  // the case's shadows only (builtin:default turns on more)
  description.render.shadows.method = GetParam().shadows;
  description.render.shadows.rays = GetParam().shadow_rays;
  if (GetParam().glossy_rays > 0)
    description.render.glossy = {Method::kUniform, GetParam().glossy_rays};
  const Scene scene(description);
  const Integrator integrator(scene, description.render);
  const RandomStream random(0x5eed);
  int lanes_checked = 0, surface_lanes = 0;
  for (int packet = 0; packet < 120; ++packet) {
    const int count = 1 + packet % kLanes;
    Ray rays[kLanes];
    HitPacket hits;
    for (int i = 0; i < count; ++i) {
      const Vec2 u = random.Uniform2D(static_cast<uint64_t>(packet * kLanes + i));
      // Film positions a little beyond the image too: rays that miss everything.
      const CameraSample sample{{(1.2f * u.x - 0.1f) * 64, (1.2f * u.y - 0.1f) * 48}};
      scene.camera().GenerateRay(sample, rays[i]);
    }
    scene.accelerator().IntersectPacket(rays, count, &hits);
    SurfaceHit lane_hits[kLanes];
    const SurfaceHit* hit_of[kLanes];
    RandomStream paths[kLanes];
    PixelCounts lane_counts[kLanes], shared_counts, scalar_sum;
    PixelCounts* lane_pointers[kLanes];
    PixelCounts* shared_pointers[kLanes];
    for (int i = 0; i < count; ++i) {
      lane_hits[i] = hits[i];
      hit_of[i] = hits.found[i] ? &lane_hits[i] : nullptr;
      paths[i] = random.Child(static_cast<uint64_t>(1000 + packet * kLanes + i));
      lane_pointers[i] = &lane_counts[i];
      shared_pointers[i] = &shared_counts;
    }
    Rgb packet_colours[kLanes], shared_colours[kLanes];
    integrator.ShadePacket(rays, hits, count, paths, lane_pointers, packet_colours);
    integrator.ShadePacket(rays, hits, count, paths, shared_pointers, shared_colours);
    for (int i = 0; i < count; ++i) {
      PixelCounts scalar_counts;
      const Rgb scalar = integrator.Shade(rays[i], hit_of[i], {}, paths[i], scalar_counts);
      const std::string where = "packet " + std::to_string(packet) + " lane " + std::to_string(i);
      EXPECT_TRUE(SameBits(packet_colours[i], scalar)) << where;
      EXPECT_TRUE(SameBits(shared_colours[i], scalar)) << where;
      ExpectSameCounts(lane_counts[i], scalar_counts, where);
      scalar_sum += scalar_counts;
      ++lanes_checked;
      surface_lanes += hits.found[i] && hits.light[i] < 0;
    }
    ExpectSameCounts(shared_counts, scalar_sum, "shared, packet " + std::to_string(packet));
  }
  EXPECT_EQ(lanes_checked, 120 * (1 + kLanes) / 2);
  EXPECT_GT(surface_lanes, lanes_checked / 2);  // most lanes shade a surface
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, PacketShading,
    ::testing::Values(
        PacketCase{"DefaultHard", [] { return MakeBuiltinScene("default"); }, Method::kBaseline},
        PacketCase{"MixedHard", MixedScene, Method::kBaseline},
        PacketCase{"MixedUniform", MixedScene, Method::kUniform},
        // Fewer rays than a packet: several points' rays share packets, and with 3 a point's
        // rays straddle two.
        PacketCase{"MixedUniform4", MixedScene, Method::kUniform, 4},
        PacketCase{"MixedUniform3", MixedScene, Method::kUniform, 3},
        PacketCase{"MixedTpm", MixedScene, Method::kTpm},
        PacketCase{"PunctualHard", PunctualScene, Method::kBaseline},
        PacketCase{"PunctualUniform4", PunctualScene, Method::kUniform, 4},
        PacketCase{"TriangleHard", TriangleScene, Method::kBaseline},
        PacketCase{"TriangleUniform3", TriangleScene, Method::kUniform, 3},
        PacketCase{"TriangleTpm", TriangleScene, Method::kTpm},
        PacketCase{"TriangleSqm", TriangleScene, Method::kSqm},
        PacketCase{"ManyTrianglesHard", ManyTriangles, Method::kBaseline},
        // The glossy sphere's lobe and light samples (MIS with triangle lights and the sky).
        PacketCase{"TriangleGlossyMis", TriangleScene, Method::kBaseline, 8, 6},
        PacketCase{"ManyTrianglesUniform4", ManyTriangles, Method::kUniform, 4},
        PacketCase{"BuiltinLights", [] { return MakeBuiltinScene("lights"); }, Method::kBaseline},
        PacketCase{"Fig8Hard", [] { return MakeBuiltinScene("fig8"); }, Method::kBaseline},
        PacketCase{"TexturedHard", TexturedScene, Method::kBaseline},
        PacketCase{"TexturedUniform", TexturedScene, Method::kUniform}),
    [](const auto& info) { return info.param.name; });

// The irradiance at packets of points equals the scalar closed form's bits, including
// points where it must fall back to clipping (light partly below the horizon) or to the
// scalar formula (behind the light, too near).
TEST(QuadIrradiancePacket, EqualsTheScalarClosedFormBitForBit) {
  const QuadLight light{{-1, 2, -0.5f}, {2, 0, 0}, {0, 0, 1}, Rgb(3.0f, 2.0f, 1.0f)};
  const QuadLightCorners corners(light);
  const RandomStream random(0x1ab);
  int partly_below = 0, behind = 0;
  for (int packet = 0; packet < 300; ++packet) {
    const int count = 1 + packet % 9;  // also 9: two groups of four and a remainder
    float px[9], py[9], pz[9], nx[9], ny[9], nz[9];
    for (int i = 0; i < count; ++i) {
      const Vec2 u = random.Uniform2D(static_cast<uint64_t>(4 * (packet * 9 + i)));
      const Vec2 w = random.Uniform2D(static_cast<uint64_t>(4 * (packet * 9 + i) + 1));
      Vec3 p(6 * u.x - 3, 3.0f * u.y - 0.5f, 4 * w.x - 2);
      if (i == 3) p = light.Centre() + Vec3(1e-5f, -1e-5f, 0);  // nearer than the fast range
      const Vec3 n = Normalize(Vec3(w.y - 0.5f, 0.6f, u.x - 0.5f));
      px[i] = p.x, py[i] = p.y, pz[i] = p.z, nx[i] = n.x, ny[i] = n.y, nz[i] = n.z;
      partly_below += Dot(light.corner - p, n) < 0 && Dot(light.Centre() - p, n) > 0;
      behind += p.y > 2;
    }
    Rgb packet_irradiance[9];
    QuadLightIrradiancePacket(corners, count, px, py, pz, nx, ny, nz, packet_irradiance);
    for (int i = 0; i < count; ++i) {
      const Rgb scalar = QuadLightIrradiance(corners, {px[i], py[i], pz[i]}, {nx[i], ny[i], nz[i]});
      EXPECT_TRUE(SameBits(packet_irradiance[i], scalar)) << "packet " << packet << " lane " << i;
    }
  }
  EXPECT_GT(partly_below, 50);
  EXPECT_GT(behind, 50);
}

// Shadow rays traced as a packet are occluded exactly where single rays are.
TEST(OccludedPacket, AgreesWithSingleRays) {
  const Scene scene(MakeBuiltinScene("default"));
  const RandomStream random(0x0cc);
  int occluded_count = 0, checked = 0;
  for (int packet = 0; packet < 200; ++packet) {
    Ray rays[kLanes];
    RayPacket packet_rays;
    bool active[kLanes];
    for (int i = 0; i < kLanes; ++i) {
      const Vec2 u = random.Uniform2D(static_cast<uint64_t>(2 * (packet * kLanes + i)));
      const Vec2 w = random.Uniform2D(static_cast<uint64_t>(2 * (packet * kLanes + i) + 1));
      rays[i].origin = Vec3(8 * u.x - 4, 2.5f * u.y, 4 * w.x - 3);  // over the floor, by objects
      rays[i].direction = Vec3(0, 4.5f, 0.5f) - rays[i].origin;     // to the light
      rays[i].tmax = 0.999f;
      rays[i].time = w.y;
      packet_rays.origin_x[i] = rays[i].origin.x, packet_rays.origin_y[i] = rays[i].origin.y;
      packet_rays.origin_z[i] = rays[i].origin.z;
      packet_rays.direction_x[i] = rays[i].direction.x;
      packet_rays.direction_y[i] = rays[i].direction.y;
      packet_rays.direction_z[i] = rays[i].direction.z;
      packet_rays.tmin[i] = rays[i].tmin, packet_rays.tmax[i] = rays[i].tmax;
      packet_rays.time[i] = rays[i].time;
      active[i] = (packet + i) % 5 != 0;  // some lanes off
    }
    bool occluded[kLanes];
    scene.accelerator().OccludedPacket(packet_rays, active, occluded);
    for (int i = 0; i < kLanes; ++i) {
      if (!active[i]) {
        EXPECT_FALSE(occluded[i]);
        continue;
      }
      EXPECT_EQ(occluded[i], scene.accelerator().Occluded(rays[i])) << packet << " " << i;
      occluded_count += occluded[i];
      ++checked;
    }
  }
  EXPECT_GT(occluded_count, checked / 20);
  EXPECT_LT(occluded_count, checked - checked / 20);
}

// The packet's finite check (before lane by lane Finite): any NaN or infinity in any channel
// of any of the first `count` colours, and nothing past them, makes it false.
TEST(AllFinite, FindsEveryNonFiniteChannel) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (int count = 0; count <= kLanes; ++count) {
    Rgb colours[kLanes + 1];
    for (int i = 0; i <= kLanes; ++i) colours[i] = Rgb(1e30f * static_cast<float>(i), -1.0f, 0.5f);
    colours[count] = Rgb(bad[0]);  // past the end: not looked at
    EXPECT_TRUE(AllFinite(colours, count)) << count;
    for (int i = 0; i < count; ++i)
      for (int channel = 0; channel < 3; ++channel)
        for (float value : bad) {
          Rgb with_bad[kLanes + 1];
          std::copy(colours, colours + kLanes + 1, with_bad);
          (channel == 0 ? with_bad[i].x : channel == 1 ? with_bad[i].y : with_bad[i].z) = value;
          EXPECT_FALSE(AllFinite(with_bad, count)) << count << " " << i << " " << channel;
        }
  }
}

}  // namespace
}  // namespace adaptrace
