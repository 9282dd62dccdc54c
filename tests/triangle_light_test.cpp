// Triangle lights: the closed form (Lambert's polygon formula) against two independent
// answers, where their samples land and what their weights average to, every shadow method
// unbiased at a penumbra point against the closed-form visible part, the scene file's
// triangle and mesh lights, and picking by power among many.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/render/triangle_light_sampling.h>
#include <adaptrace/scene/scene_file.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::BadInput;
using testing::CaseName;
using testing::EmptyScene;
using testing::ExpectLocatedError;
using testing::kSigmas;
using testing::Moments;
using testing::RemoveMarker;
using testing::SceneError;

// Faces down (its winding seen from below is clockwise: the normal is -y).
const TriangleLight kTriangle{{Vec3{-1, 2, -1}, Vec3{1.5f, 2, -0.5f}, Vec3{-0.5f, 2, 1.5f}},
                              Rgb(3, 2, 1)};

TEST(TriangleLight, FacesTheWayItsWindingSays) {
  EXPECT_NEAR(kTriangle.Normal().y, -1.0f, 1e-6f);
  const TriangleLightGeometry g(kTriangle);
  EXPECT_TRUE(TriangleLightReaches(g, {0, 0, 0}, {0, 1, 0}));
  EXPECT_FALSE(TriangleLightReaches(g, {0, 3, 0}, {0, -1, 0}));  // behind it
  EXPECT_EQ(TriangleLightIrradiance(g, {0, 3, 0}, {0, -1, 0}), Rgb(0.0f));
  EXPECT_FALSE(TriangleLightReaches(g, {0, 0, 0}, {0, -1, 0}));  // below the horizon
}

// A quad light is two triangles: their irradiances add up to the quad's, wherever the
// horizon cuts them.
TEST(TriangleLightIrradiance, TwoHalvesOfAQuadAddUpToIt) {
  const QuadLight quad{{-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, Rgb(1.0f)};
  const Vec3 c0 = quad.corner, c1 = c0 + quad.edge_u, c2 = c1 + quad.edge_v, c3 = c0 + quad.edge_v;
  // The quad's winding (c0, c1, c2, c3) faces +y? Its normal is edge_u x edge_v = -y: the same.
  const TriangleLightGeometry a(TriangleLight{{c0, c1, c2}, Rgb(1.0f)});
  const TriangleLightGeometry b(TriangleLight{{c0, c2, c3}, Rgb(1.0f)});
  const struct {
    Vec3 p, n;
  } points[] = {{{0.3f, 0, 0.2f}, {0, 1, 0}},
                {{0, 0, 0}, Normalize(Vec3{1, 0.15f, 0})},
                {{0.2f, 1.9f, -0.3f}, Normalize(Vec3{0.3f, 0.2f, -1})},
                {{3, 1, 2}, Normalize(Vec3{-1, 1, -1})}};
  for (const auto& x : points) {
    const float expected = QuadLightIrradiance(quad, x.p, x.n).x;
    ASSERT_GT(expected, 0);
    EXPECT_NEAR(TriangleLightIrradiance(a, x.p, x.n).x + TriangleLightIrradiance(b, x.p, x.n).x,
                expected, 2e-5f * expected);
  }
}

// E = L * integral of cos(theta) cos(theta_light) / r^2 over the triangle's area, by many
// uniform area samples (independent: a plain mean with its standard error).
TEST(TriangleLightIrradiance, EqualsTheAreaIntegralOfTheIntegrand) {
  const TriangleLightGeometry g(kTriangle);
  for (const Vec3 n :
       {Vec3{0, 1, 0}, Normalize(Vec3{1, 0.3f, 0.2f}), Normalize(Vec3{0, 0.2f, 1})}) {
    const Vec3 p{0.1f, 0.5f, -0.2f};
    const TriangleLightSamples samples(g, p, n, LightSampling::kArea);
    Moments m;
    const RandomStream random(17);
    for (int k = 0; k < 200000; ++k) m.Add(samples.At(random.Uniform2D(k)).weight * g.area);
    const double exact = TriangleLightIrradiance(g, p, n).x / kTriangle.radiance.x;
    ASSERT_GT(exact, 0);
    EXPECT_NEAR(m.mean(), exact, kSigmas * m.standard_error());
  }
}

// Solid angle samples lie on the triangle above the horizon; both samplings' weights average
// to E / (L A).
TEST(TriangleLightSamples, BothSamplingsAverageToTheIrradianceOverTheArea) {
  const TriangleLightGeometry g(kTriangle);
  const Vec3 p{0, 0, 0};
  for (const Vec3 n : {Vec3{0, 1, 0}, Normalize(Vec3{1, 0.15f, 0})}) {
    const double expected = TriangleLightIrradiance(g, p, n).x / kTriangle.radiance.x / g.area;
    for (const LightSampling sampling : {LightSampling::kArea, LightSampling::kSolidAngle}) {
      const TriangleLightSamples samples(g, p, n, sampling);
      EXPECT_EQ(samples.by_solid_angle(), sampling == LightSampling::kSolidAngle);
      Moments m;
      const RandomStream random(23);
      for (int k = 0; k < 100000; ++k) {
        const LightTarget t = samples.At(random.Uniform2D(k));
        m.Add(t.weight);
        if (sampling != LightSampling::kSolidAngle) continue;
        ASSERT_NEAR(t.point.y, 2.0f, 1e-4f);
        ASSERT_GE(Dot(t.point - p, n), -1e-5f) << "below the horizon";
        ASSERT_TRUE(TriangleLightFrontHit(g, p, Normalize(t.point - p)).has_value()) << k;
      }
      EXPECT_NEAR(m.mean(), expected, kSigmas * m.standard_error());
    }
  }
}

// The quadtree map is uniform by area, its quadrants the midpoint sub-triangles.
TEST(TriangleQuadtreePoint, QuadrantsAreTheMidpointSubTriangles) {
  const std::array<Vec3, 3> t = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}};
  const RandomStream random(3);
  int in_corner_a = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 u = random.Uniform2D(k);
    const Vec3 q = TriangleQuadtreePoint(t, {0.5f * u.x, 0.5f * u.y});  // quadrant 0
    ASSERT_LE(q.x + q.y, 0.5f + 1e-6f);                                 // the sub-triangle at a
    const Vec3 m = TriangleQuadtreePoint(t, {0.5f + 0.5f * u.x, 0.5f + 0.5f * u.y});
    ASSERT_GE(m.x + m.y, 0.5f - 1e-6f);  // the middle one
    ASSERT_LE(m.x, 0.5f + 1e-6f);
    ASSERT_LE(m.y, 0.5f + 1e-6f);
    const Vec3 w = TriangleQuadtreePoint(t, u);
    in_corner_a += w.x + w.y < 0.5f;
  }
  EXPECT_NEAR(in_corner_a / 4000.0, 0.25, kSigmas * std::sqrt(0.25 * 0.75 / 4000));
}

// A penumbra point: a half-plane occluder hides the part x >= 0.5 of a triangle light 10
// above the origin. The closed form of the visible part is the irradiance of the triangle
// clipped to x < 0.5 (two triangles); each method's mean over seeds must meet it.
struct MethodCase {
  const char* name;
  Method method;
  LightSampling sampling = LightSampling::kSolidAngle;
};
void PrintTo(const MethodCase& c, std::ostream* out) { *out << c.name; }
class TriangleShadow : public ::testing::TestWithParam<MethodCase> {};

TEST_P(TriangleShadow, MeanOverSeedsIsTheVisiblePartsClosedForm) {
  const TriangleLight light{{Vec3{-1, 10, -1}, Vec3{1, 10, -1}, Vec3{-1, 10, 1}}, Rgb(3.0f)};
  SceneDescription d = EmptyScene();
  d.materials = {Material{.name = "grey", .diffuse = Rgb(0.8f)}};
  d.triangle_lights.push_back(light);
  d.quads.push_back({{0.25f, 5, -20}, {0, 0, 40}, {20, 0, 0}, 0});
  const Scene scene(d);
  const Vec3 p{0, 0, 0}, n{0, 1, 0};
  const ShadingPoint sp{p, n, p, n, &scene.material(0), 0.0f};
  // The triangle cut at x = 0.5: vertices (-1,-1), (0.5,-1), (0.5,-0.5) ... in x, z, with
  // the hypotenuse x + z = 0: (0.5, -0.5); the kept part is (-1,-1), (0.5,-1), (0.5,-0.5), (-1,1).
  const auto at = [](float x, float z) { return Vec3{x, 10, z}; };
  const TriangleLightGeometry part1(
      TriangleLight{{at(-1, -1), at(0.5f, -1), at(0.5f, -0.5f)}, Rgb(3.0f)});
  const TriangleLightGeometry part2(
      TriangleLight{{at(-1, -1), at(0.5f, -0.5f), at(-1, 1)}, Rgb(3.0f)});
  const double unoccluded = TriangleLightIrradiance(TriangleLightGeometry(light), p, n).x;
  const double fraction =
      (TriangleLightIrradiance(part1, p, n).x + TriangleLightIrradiance(part2, p, n).x) /
      unoccluded;
  ASSERT_GT(fraction, 0.5);
  ASSERT_LT(fraction, 0.95);
  const double radiance_scale = 0.8 / kPi * unoccluded;
  constexpr int kRays = 64, kSeeds = 600;
  EffectSettings shadows{GetParam().method, kRays, 0.0f};
  shadows.sqm_depth = 2;
  const DirectLighting lighting(scene, shadows, GetParam().sampling);
  Moments estimates;
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    PixelCounts counts;
    estimates.Add(lighting.Estimate(sp, RandomStream(seed, SampleSequence::kSobol), counts).x /
                  radiance_scale);
    ASSERT_EQ(counts.effect(Effect::kShadows).points, 1u);
    ASSERT_GT(counts.rays.shadow, 0u);
  }
  // The ratio estimator's bias (Hartley and Ross): g varies by under 5% over the light.
  const double ratio_bias = std::sqrt(estimates.variance()) * 0.05 / std::sqrt(double(kRays));
  EXPECT_NEAR(estimates.mean(), fraction, kSigmas * estimates.standard_error() + ratio_bias)
      << "closed form " << fraction;
  EXPECT_GT(std::sqrt(estimates.variance()), 0);  // a sampled estimate, not a constant
}

INSTANTIATE_TEST_SUITE_P(
    Methods, TriangleShadow,
    ::testing::Values(MethodCase{"UniformSolidAngle", Method::kUniform},
                      MethodCase{"UniformArea", Method::kUniform, LightSampling::kArea},
                      MethodCase{"Fpm", Method::kFpm}, MethodCase{"Tpm", Method::kTpm}),
    CaseName);

// SQM stops where its four samples agree, as the paper's method does: with binary visibility
// and a diffuse point, four lit samples end it with the light fully lit, which is biased. With
// a Blinn-Phong lobe every sample's colour differs, so at eps 0 it recurses to the full depth:
// one sample per sub-triangle at the leaves, a stratified estimator whose mean must meet the
// uniform method's converged mean at the same penumbra point.
TEST(TriangleShadow, SqmAtFullDepthMeetsUniformsConvergedMean) {
  const TriangleLight light{{Vec3{-1, 10, -1}, Vec3{1, 10, -1}, Vec3{-1, 10, 1}}, Rgb(3.0f)};
  SceneDescription d = EmptyScene();
  d.materials = {
      Material{.name = "shiny", .diffuse = Rgb(0.6f), .specular = Rgb(0.4f), .shininess = 8}};
  d.triangle_lights.push_back(light);
  d.quads.push_back({{0.25f, 5, -20}, {0, 0, 40}, {20, 0, 0}, 0});
  const Scene scene(d);
  const Vec3 p{0, 0, 0}, n{0, 1, 0};
  const ShadingPoint sp{p, n, p, n, &scene.material(0), 0.0f};
  ShadingPoint viewed = sp;
  viewed.wo = Normalize(Vec3{0.3f, 1, 0.2f});
  EffectSettings sqm_settings{Method::kSqm, 64, 0.0f};
  sqm_settings.sqm_depth = 2;
  const DirectLighting sqm(scene, sqm_settings, LightSampling::kArea);
  const DirectLighting uniform(scene, {Method::kUniform, 1024, 0.0f}, LightSampling::kArea);
  Moments by_sqm, by_uniform;
  for (uint64_t seed = 1; seed <= 1500; ++seed) {
    PixelCounts counts;
    by_sqm.Add(sqm.Estimate(viewed, RandomStream(seed), counts).x);
    ASSERT_EQ(counts.rays.shadow, 4u + 16u + 64u) << "the full recursion";
    ASSERT_TRUE(counts.effect(Effect::kShadows).refined);
  }
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    PixelCounts counts;
    by_uniform.Add(uniform.Estimate(viewed, RandomStream(seed + 5000), counts).x);
  }
  const double se = std::hypot(by_sqm.standard_error(), by_uniform.standard_error());
  // Plus the ratio estimator's bias, as above (84 samples).
  const double ratio_bias = std::sqrt(by_sqm.variance()) * 0.05 / std::sqrt(84.0);
  EXPECT_NEAR(by_sqm.mean(), by_uniform.mean(), kSigmas * se + ratio_bias);
}

// Hard shadows: the centroid decides for all the light; fully lit points get the closed
// form, the corner test's umbra gives zero.
TEST(TriangleShadow, HardAndCornerTestAtLitAndUmbraPoints) {
  SceneDescription d = EmptyScene();
  d.materials = {Material{.name = "grey", .diffuse = Rgb(0.8f)}};
  d.triangle_lights.push_back(kTriangle);
  d.quads.push_back({{1, 1, -1}, {0, 0, 2}, {2, 0, 0}, 0});  // hides the light from (4, 0, 0)
  const Scene scene(d);
  const TriangleLightGeometry g(kTriangle);
  for (const Method method : {Method::kBaseline, Method::kFpm, Method::kTpm, Method::kUniform}) {
    const DirectLighting lighting(scene, {method, 16, 0.01f});
    const Vec3 lit{0.2f, 0, 0.1f}, n{0, 1, 0};
    PixelCounts counts;
    const Rgb got =
        lighting.Estimate(testing::PointAt(lit, n, scene.material(0)), RandomStream(5), counts);
    const Rgb expected = scene.material(0).diffuse / kPi * TriangleLightIrradiance(g, lit, n);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-5f * expected[c]);
    const Vec3 under{4, 0, 0};
    const Rgb dark =
        lighting.Estimate(testing::PointAt(under, n, scene.material(0)), RandomStream(5), counts);
    EXPECT_EQ(dark, Rgb(0.0f)) << static_cast<int>(method);
  }
}

// Camera rays see a triangle light's radiance from its front, nothing from its back, and
// hit it as the area light after the quad lights.
TEST(TriangleLight, IsSeenFromItsFrontOnly) {
  SceneDescription d = EmptyScene();
  d.quad_lights.push_back({{10, 5, 10}, {1, 0, 0}, {0, 0, 1}, Rgb(1.0f)});  // out of the way
  d.triangle_lights.push_back(kTriangle);
  const Scene scene(d);
  const Integrator integrator(scene, {});
  Ray up, down;
  up.origin = {0, 0, 0}, up.direction = {0, 1, 0};
  down.origin = {0, 4, 0}, down.direction = {0, -1, 0};
  SurfaceHit hit;
  ASSERT_TRUE(scene.accelerator().Intersect(up, &hit));
  EXPECT_EQ(hit.light, 1);
  EXPECT_NEAR(hit.point.y, 2.0f, 1e-6f);
  PixelCounts counts;
  EXPECT_EQ(integrator.Li(up, {}, RandomStream(1), counts), kTriangle.radiance);
  EXPECT_EQ(integrator.Li(down, {}, RandomStream(1), counts), Rgb(0.0f));
}

// Many triangle lights: one picked per point by power, divided by its probability; the
// mean over seeds is the sum over the lights.
TEST(TriangleLights, PickingByPowerIsUnbiased) {
  SceneDescription d = EmptyScene();
  d.materials = {Material{.name = "grey", .diffuse = Rgb(0.8f)}};
  for (int i = 0; i < 20; ++i) {
    const float x = -3 + 0.3f * i;
    d.triangle_lights.push_back(
        {{Vec3{x, 3, -0.5f}, Vec3{x + 0.25f, 3, -0.5f}, Vec3{x, 3, 0.5f}}, Rgb(1.0f + i % 3)});
  }
  const Scene scene(d);
  const DirectLighting lighting(scene, {Method::kUniform, 4, 0.0f});
  ASSERT_TRUE(lighting.PicksTriangleLights());
  const Vec3 p{0.3f, 0, 0}, n{0, 1, 0};
  double exact = 0;
  for (const TriangleLightGeometry& g : lighting.triangle_lights())
    exact += 0.8 / kPi * TriangleLightIrradiance(g, p, n).x;
  Moments m;
  for (uint64_t seed = 1; seed <= 20000; ++seed) {
    PixelCounts counts;
    m.Add(
        lighting.Estimate(testing::PointAt(p, n, scene.material(0)), RandomStream(seed), counts).x);
    ASSERT_LE(counts.rays.shadow, 4u);  // one light's rays, not twenty's
  }
  EXPECT_NEAR(m.mean(), exact, kSigmas * m.standard_error());
}

TEST(TriangleLights, ReadFromASceneFileAndWriteBack) {
  const std::string text = R"({"lights": [
    {"type": "triangle", "vertices": [[0, 2, 0], [0, 2, 1], [1, 2, 0]], "radiance": 5},
    {"type": "mesh", "positions": [[0, 3, 0], [1, 3, 0], [1, 3, 1], [0, 3, 1], [2, 3, 0]],
     "triangles": [[0, 2, 1], [0, 3, 2], [0, 1, 4]], "transform": {"translate": [0, 1, 0]},
     "radiance": [1, 2, 3]}]})";
  const SceneDescription scene = ParseSceneText(text, "lights.json", ".");
  // The mesh's third triangle is collinear: left out.
  ASSERT_EQ(scene.triangle_lights.size(), 3u);
  EXPECT_EQ(scene.triangle_lights[0].radiance, Rgb(5.0f));
  EXPECT_EQ(scene.triangle_lights[1].vertices[1], Vec3(1, 4, 1));
  EXPECT_EQ(scene.triangle_lights[2].radiance, Rgb(1, 2, 3));
  EXPECT_TRUE(scene.materials.empty());  // a mesh light has no material
  SceneDescription reread = ParseSceneText(SceneToJson(scene), "written.json", ".");
  reread.name = scene.name;
  EXPECT_TRUE(reread == scene) << SceneToJson(reread);
}

class BadTriangleLight : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadTriangleLight, IsRejectedAtTheRightPlace) {
  const testing::MarkedText marked = RemoveMarker(GetParam().marked_text);
  ExpectLocatedError(SceneError(marked.text), marked, GetParam().keywords);
}

const BadInput kBadLights[] = {
    {"Collinear",
     R"({"lights": [{"type": "triangle", "vertices": @[[0, 0, 0], [1, 1, 1], [2, 2, 2]]}]})",
     {"triangle light is degenerate"}},
    {"TwoVertices",
     R"({"lights": [{"type": "triangle", "vertices": @[[0, 0, 0], [1, 1, 1]]}]})",
     {"\"vertices\" must be an array of 3"}},
    {"UnknownKey",
     R"({"lights": [{"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                     @"material": "m"}]})",
     {"unknown key \"material\" in triangle light"}},
    {"MeshLightMaterial",
     R"({"lights": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                     "triangles": [[0, 1, 2]], @"material": "m"}]})",
     {"unknown key \"material\" in mesh light"}},
    {"MeshLightIndexOutOfRange",
     R"({"lights": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                     "triangles": [[0, 1, @3]]}]})",
     {"out of range"}},
    {"MeshLightWithoutArea",
     R"({"lights": [@{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [2, 0, 0]],
                     "triangles": [[0, 1, 2]]}]})",
     {"mesh light has no triangle with a non-zero area"}},
    {"MeshLightNegativeRadiance",
     R"({"lights": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                     "triangles": [[0, 1, 2]], "radiance": [1, @-1, 0]}]})",
     {"\"radiance\""}},
};
INSTANTIATE_TEST_SUITE_P(All, BadTriangleLight, ::testing::ValuesIn(kBadLights), CaseName);

}  // namespace
}  // namespace adaptrace
