// Spot and directional lights: KHR_lights_punctual's falloff, their closed forms at a point
// (one shadow ray each, like point lights), occlusion, the scene file's keys and errors, and
// writing them back.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::BadInput;
using testing::CaseName;
using testing::EmptyScene;
using testing::ExpectLocatedError;
using testing::kGrey;
using testing::PointAt;
using testing::RemoveMarker;
using testing::SceneError;

constexpr float kRadians = kPi / 180;

TEST(SpotFalloff, IsFullInsideTheInnerConeAndNoneOutsideTheOuter) {
  const SpotLight spot{{0, 0, 0}, {0, -1, 0}, Rgb(1.0f), 20, 40};
  EXPECT_EQ(SpotFalloff(spot, 1.0f), 1.0f);
  EXPECT_EQ(SpotFalloff(spot, std::cos(19.9f * kRadians)), 1.0f);
  EXPECT_EQ(SpotFalloff(spot, std::cos(40.1f * kRadians)), 0.0f);
  EXPECT_EQ(SpotFalloff(spot, -1.0f), 0.0f);
  // Between, glTF's ((cos - cos_outer) / (cos_inner - cos_outer))^2.
  const float c = std::cos(30 * kRadians);
  const float t =
      (c - std::cos(40 * kRadians)) / (std::cos(20 * kRadians) - std::cos(40 * kRadians));
  EXPECT_NEAR(SpotFalloff(spot, c), t * t, 1e-6f);
  // Monotonic across the edge.
  float previous = 1;
  for (float a = 20; a <= 40; a += 0.5f) {
    const float f = SpotFalloff(spot, std::cos(a * kRadians));
    EXPECT_LE(f, previous);
    previous = f;
  }
}

TEST(SpotFalloff, EqualConesGiveAHardEdge) {
  // glTF allows inner == outer only through its max(0.001, ...); ours refuses it in files,
  // but importers may pass a tiny difference: the edge is then a step.
  const SpotLight spot = MakeSpotLight({0, 0, 0}, {0, 0, -3}, Rgb(1.0f), 0.5f, 0.5001f);
  EXPECT_NEAR(Length(spot.direction), 1.0f, 1e-6f);
  EXPECT_NEAR(spot.outer_cone_degrees, 0.5001f / kRadians, 1e-3f);
  EXPECT_EQ(SpotFalloff(spot, std::cos(0.49f)), 1.0f);
  EXPECT_EQ(SpotFalloff(spot, std::cos(0.51f)), 0.0f);
}

SceneDescription PunctualScene() {
  SceneDescription d = EmptyScene();
  d.materials = {kGrey};
  return d;
}

// kd / pi * I * falloff * cos / r^2 at points on a floor under a tilted spot.
TEST(SpotLight, GivesTheClosedFormWhereNothingBlocksIt) {
  SceneDescription d = PunctualScene();
  const Vec3 position{0.5f, 3, -0.25f};
  d.spot_lights.push_back({position, Normalize(Vec3{0.2f, -1, 0.1f}), Rgb(9, 6, 3), 15, 35});
  const Scene scene(d);
  const DirectLighting lighting(scene, {});
  const SpotCone cone(d.spot_lights[0]);
  int lit = 0, dark = 0;
  for (float x = -3; x <= 3; x += 0.25f) {
    for (float z = -3; z <= 3; z += 0.5f) {
      const Vec3 p{x, 0, z};
      PixelCounts counts;
      const Rgb got = lighting.Estimate(PointAt(p, {0, 1, 0}, kGrey), RandomStream(1), counts);
      const Vec3 to_light = position - p;
      const float r2 = Dot(to_light, to_light);
      const Vec3 wi = Normalize(to_light);
      const float falloff = cone.Falloff(-Dot(d.spot_lights[0].direction, wi));
      const Rgb expected = kGrey.diffuse / kPi * d.spot_lights[0].intensity * (falloff * wi.y / r2);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-6f) << x << " " << z;
      // A ray only inside the cone.
      EXPECT_EQ(counts.rays.shadow, falloff > 0 ? 1u : 0u);
      (falloff > 0 ? lit : dark)++;
    }
  }
  EXPECT_GT(lit, 10);
  EXPECT_GT(dark, 10);
}

TEST(DirectionalLight, GivesKdOverPiTimesIrradianceTimesCosine) {
  SceneDescription d = PunctualScene();
  const Vec3 direction = Normalize(Vec3{1, -2, 0.5f});
  d.directional_lights.push_back({direction, Rgb(2, 3, 4)});
  const Scene scene(d);
  const DirectLighting lighting(scene, {});
  for (const Vec3 n : {Vec3{0, 1, 0}, Normalize(Vec3{-1, 1, 0}), Normalize(Vec3{1, 0.1f, 0})}) {
    PixelCounts counts;
    const Rgb got = lighting.Estimate(PointAt({0, 0, 0}, n, kGrey), RandomStream(1), counts);
    const float cos_theta = std::max(0.0f, -Dot(n, direction));
    const Rgb expected = kGrey.diffuse / kPi * Rgb(2, 3, 4) * cos_theta;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-6f);
    EXPECT_EQ(counts.rays.shadow, cos_theta > 0 ? 1u : 0u);
  }
}

TEST(PunctualLights, CastHardShadows) {
  SceneDescription d = PunctualScene();
  d.spot_lights.push_back({{0, 3, 0}, {0, -1, 0}, Rgb(5.0f), 30, 60});
  d.directional_lights.push_back({Normalize(Vec3{0.3f, -1, 0}), Rgb(1.0f)});
  d.spheres.push_back({{0, 1, 0}, 0.5f, 0});  // over the origin, for both lights
  const Scene scene(d);
  const DirectLighting lighting(scene, {});
  PixelCounts counts;
  const Rgb under =
      lighting.Estimate(PointAt({0, 0, 0}, {0, 1, 0}, kGrey), RandomStream(1), counts);
  EXPECT_EQ(under, Rgb(0.0f));
  EXPECT_EQ(counts.rays.shadow, 2u);
  // Far to the side the directional light is seen, the spot (cone 60 degrees) not.
  const Rgb aside =
      lighting.Estimate(PointAt({8, 0, 0}, {0, 1, 0}, kGrey), RandomStream(1), counts);
  EXPECT_GT(aside.x, 0.0f);
}

TEST(PunctualLights, ReadFromASceneFileAndWriteBack) {
  const std::string text = R"({"lights": [
    {"type": "spot", "position": [0, 4, 0], "direction": [0, -2, 0], "intensity": [10, 9, 8],
     "inner_cone_angle": 10, "outer_cone_angle": 30},
    {"type": "spot", "position": [1, 2, 3], "direction": [1, 0, 0]},
    {"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 2}]})";
  const SceneDescription scene = ParseSceneText(text, "lights.json", ".");
  ASSERT_EQ(scene.spot_lights.size(), 2u);
  ASSERT_EQ(scene.directional_lights.size(), 1u);
  EXPECT_EQ(scene.spot_lights[0].direction, Vec3(0, -1, 0));  // stored unit
  EXPECT_EQ(scene.spot_lights[0].intensity, Rgb(10, 9, 8));
  EXPECT_EQ(scene.spot_lights[0].inner_cone_degrees, 10.0f);
  EXPECT_EQ(scene.spot_lights[0].outer_cone_degrees, 30.0f);
  EXPECT_EQ(scene.spot_lights[1].inner_cone_degrees, SpotLight{}.inner_cone_degrees);
  EXPECT_EQ(scene.spot_lights[1].outer_cone_degrees, SpotLight{}.outer_cone_degrees);
  EXPECT_NEAR(Length(scene.directional_lights[0].direction), 1.0f, 1e-6f);
  EXPECT_EQ(scene.directional_lights[0].irradiance, Rgb(2.0f));
  SceneDescription reread = ParseSceneText(SceneToJson(scene), "written.json", ".");
  reread.name = scene.name;
  EXPECT_TRUE(reread == scene) << SceneToJson(reread);
}

class BadPunctualLight : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadPunctualLight, IsRejectedAtTheRightPlace) {
  const testing::MarkedText marked = RemoveMarker(GetParam().marked_text);
  ExpectLocatedError(SceneError(marked.text), marked, GetParam().keywords);
}

const BadInput kBadLights[] = {
    {"SpotUnknownKey",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], @"cone": 3}]})",
     {"unknown key \"cone\" in spot light"}},
    {"SpotWithoutDirection",
     R"({"lights": [@{"type": "spot", "position": [0, 1, 0]}]})",
     {"missing required key \"direction\""}},
    {"SpotZeroDirection",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": @[0, 0, 0]}]})",
     {"\"direction\" must be a non-zero vector"}},
    {"SpotOuterPast90",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                     "outer_cone_angle": @95}]})",
     {"\"outer_cone_angle\" must be at most 90 degrees, got 95"}},
    {"SpotInnerNotInsideOuter",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                     "inner_cone_angle": @50, "outer_cone_angle": 40}]})",
     {"\"inner_cone_angle\" (50) must be less than \"outer_cone_angle\" (40)"}},
    {"SpotInnerDefaultOuterTooSmall",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                     "outer_cone_angle": @0}]})",
     {"\"outer_cone_angle\""}},
    {"SpotNegativeIntensity",
     R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                     "intensity": @-1}]})",
     {"\"intensity\""}},
    {"DirectionalUnknownKey",
     R"({"lights": [{"type": "directional", "direction": [0, -1, 0], @"intensity": 1}]})",
     {"unknown key \"intensity\" in directional light", "\"irradiance\""}},
    {"DirectionalOverflowingDirection",
     R"({"lights": [{"type": "directional", "direction": @[3e38, 3e38, 0]}]})",
     {"\"direction\" must be a non-zero vector of finite length"}},
    {"UnknownLightTypeSuggestsSpot",
     R"({"lights": [{"type": @"spto"}]})",
     {"unknown light type \"spto\"", "\"spot\""}},
};
INSTANTIATE_TEST_SUITE_P(All, BadPunctualLight, ::testing::ValuesIn(kBadLights), CaseName);

}  // namespace
}  // namespace adaptrace
