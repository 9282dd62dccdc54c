// The environment light: a constant colour on a diffuse plane gives kd L under every shadow
// method, a map's importance sampling has a density that integrates to one and an unbiased
// estimate, camera rays that escape see it, glossy MIS against it (and against triangle
// lights) stays unbiased, and the scene file's "environment" with its located errors.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/environment_light.h>
#include <adaptrace/render/glossy_light_sampling.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::EmptyScene;
using testing::kGrey;
using testing::kSigmas;
using testing::Moments;
using testing::PointAt;

// A 32 x 16 map: a dim blue sky brightening to the horizon, a dark ground, and a small
// bright sun (4 pixels) up and to one side.
EnvironmentLight TestMap(float rotation = 0) {
  EnvironmentLight light;
  light.map = "test.exr";
  light.map_width = 32, light.map_height = 16;
  light.map_pixels.resize(32 * 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) {
      Rgb c = y < 8 ? Rgb(0.2f, 0.3f, 0.6f) * (0.5f + y / 16.0f) : Rgb(0.05f, 0.04f, 0.03f);
      if ((x == 20 || x == 21) && (y == 3 || y == 4)) c = Rgb(400, 380, 300);
      light.map_pixels[static_cast<size_t>(y) * 32 + x] = c;
    }
  light.intensity = 0.5f;
  light.rotation_degrees = rotation;
  return light;
}

Vec3 UniformSphere(Vec2 u) {
  const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z));
  return {r * std::cos(2 * kPi * u.y), z, r * std::sin(2 * kPi * u.y)};
}

TEST(EnvironmentSampler, MapDensityIntegratesToOneAndMatchesItsSamples) {
  for (const float rotation : {0.0f, 130.0f}) {
    const EnvironmentSampler env(TestMap(rotation));
    ASSERT_TRUE(env.has_map());
    Moments integral;
    const RandomStream random(7);
    for (int k = 0; k < 400000; ++k)
      integral.Add(4 * kPi * env.Pdf(UniformSphere(random.Uniform2D(k)), {0, 1, 0}));
    EXPECT_NEAR(integral.mean(), 1.0, kSigmas * integral.standard_error());
    // Samples are unit and have the density Pdf gives them; most land on the sun.
    int on_sun = 0;
    for (int k = 0; k < 20000; ++k) {
      const EnvironmentSampler::Sample s = env.Draw(random.Uniform2D(k + 1000000), {0, 1, 0});
      ASSERT_NEAR(Length(s.direction), 1.0f, 1e-5f);
      ASSERT_GT(s.pdf, 0.0f);
      ASSERT_EQ(s.pdf, env.Pdf(s.direction, {0, 1, 0}));
      on_sun += env.Radiance(s.direction).x > 100;
    }
    EXPECT_GT(on_sun, 20000 * 0.9);
  }
}

// E = integral of L cos over the hemisphere: the importance-sampled estimate against a
// uniform-hemisphere one (independent streams): they agree within their standard errors.
TEST(EnvironmentSampler, ImportanceSampledIrradianceIsUnbiased) {
  const EnvironmentSampler env(TestMap(40));
  for (const Vec3 n : {Vec3{0, 1, 0}, Normalize(Vec3{0.6f, 0.3f, -0.4f})}) {
    Moments importance, uniform;
    const RandomStream a(11), b(12);
    for (int k = 0; k < 200000; ++k) {
      const EnvironmentSampler::Sample s = env.Draw(a.Uniform2D(k), n);
      const float c = Dot(s.direction, n);
      importance.Add(c > 0 && s.pdf > 0 ? env.Radiance(s.direction).x * c / s.pdf : 0.0);
    }
    for (int k = 0; k < 2000000; ++k) {
      const Vec3 d = UniformSphere(b.Uniform2D(k));
      const float c = Dot(d, n);
      uniform.Add(c > 0 ? env.Radiance(d).x * c * 4 * kPi : 0.0);
    }
    const double se = std::hypot(importance.standard_error(), uniform.standard_error());
    EXPECT_NEAR(importance.mean(), uniform.mean(), kSigmas * se);
    EXPECT_LT(importance.standard_error() * std::sqrt(200000.0),
              uniform.standard_error() * std::sqrt(2000000.0));  // per sample: less noise
  }
}

SceneDescription EnvironmentScene(EnvironmentLight light) {
  SceneDescription d = EmptyScene();
  d.materials = {kGrey};
  d.environment = std::move(light);
  return d;
}

// A constant environment L on an unoccluded diffuse point: kd L, exactly up to rounding,
// whatever the method (each samples it cosine-weighted, every sample giving kd L).
TEST(EnvironmentLight, ConstantColourOnADiffusePlaneGivesKdTimesL) {
  EnvironmentLight light;
  light.colour = Rgb(0.5f, 1.0f, 2.0f);
  const Scene scene(EnvironmentScene(light));
  for (const Method method :
       {Method::kBaseline, Method::kUniform, Method::kFpm, Method::kTpm, Method::kSqm}) {
    const DirectLighting lighting(scene, {method, 16, 0.01f});
    for (const Vec3 n : {Vec3{0, 1, 0}, Normalize(Vec3{1, 1, 0.3f})}) {
      PixelCounts counts;
      const Rgb got = lighting.Estimate(PointAt({0, 0, 0}, n, kGrey), RandomStream(3), counts);
      const Rgb expected = kGrey.diffuse * light.colour;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-5f * expected[c]);
      EXPECT_EQ(counts.rays.shadow, method == Method::kBaseline ? 1u : 16u);
      EXPECT_EQ(counts.effect(Effect::kShadows).points, 1u);
    }
  }
}

// Half the sky blocked by a wall at x = 0.01 (towards +x): the point's estimate halves on
// average, and seen from the map the mean over seeds is kd / pi times the visible irradiance.
TEST(EnvironmentLight, MapShadowsAreUnbiased) {
  SceneDescription d = EnvironmentScene(TestMap(25));
  d.quads.push_back({{0.01f, -50, -50}, {0, 100, 0}, {0, 0, 100}, 0});  // the plane x = 0.01
  const Scene scene(d);
  const EnvironmentSampler env(*d.environment);
  const Vec3 n = Normalize(Vec3{0.2f, 1, 0.1f});
  // The visible part (x < 0) of the irradiance, by uniform hemisphere sampling.
  Moments reference;
  const RandomStream b(5);
  for (int k = 0; k < 2000000; ++k) {
    const Vec3 w = UniformSphere(b.Uniform2D(k));
    const float c = Dot(w, n);
    reference.Add(c > 0 && w.x < 0 ? kGrey.diffuse.x / kPi * env.Radiance(w).x * c * 4 * kPi : 0.0);
  }
  const DirectLighting lighting(scene, {Method::kUniform, 8, 0.0f});
  Moments estimates;
  for (uint64_t seed = 1; seed <= 20000; ++seed) {
    PixelCounts counts;
    estimates.Add(lighting.Estimate(PointAt({0, 0, 0}, n, kGrey), RandomStream(seed), counts).x);
  }
  const double se = std::hypot(estimates.standard_error(), reference.standard_error());
  EXPECT_NEAR(estimates.mean(), reference.mean(), kSigmas * se);
}

TEST(EnvironmentLight, EscapingRaysSeeIt) {
  const Scene scene(EnvironmentScene(TestMap(0)));
  const Integrator integrator(scene, {});
  const EnvironmentSampler env(*scene.description().environment);
  const RandomStream random(1);
  for (int k = 0; k < 100; ++k) {
    Ray ray;
    ray.direction = UniformSphere(random.Uniform2D(k)) * 3.0f;
    PixelCounts counts;
    EXPECT_EQ(integrator.Shade(ray, nullptr, {}, random, counts),
              env.Radiance(Normalize(ray.direction)));
  }
}

// A rough mirror floor under the map, and under a small triangle light: the glossy estimate
// with MIS and with the lobe alone agree (both unbiased), MIS with less noise where the
// emitter is small and bright.
struct GlossyCase {
  const char* name;
  bool environment;
};
class GlossyMisWith : public ::testing::TestWithParam<GlossyCase> {};

TEST_P(GlossyMisWith, AgreesWithTheLobeAlone) {
  SceneDescription d = EmptyScene(1, 1);
  d.materials = {
      Material{.name = "floor", .diffuse = Rgb(0.0f), .reflective = Rgb(0.8f), .roughness = 0.3f}};
  d.quads.push_back({{-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0});
  if (GetParam().environment)
    d.environment = TestMap(56.25f);  // turns the sun into the mirror direction (0, 1, -1)
  else
    d.triangle_lights.push_back(
        {{Vec3{0.1f, 1.5f, -1.7f}, Vec3{0.5f, 1.5f, -1.7f}, Vec3{0.1f, 1.5f, -1.3f}}, Rgb(20.0f)});
  const Scene scene(d);
  Ray ray;
  ray.origin = {0, 1, 1};
  ray.direction = Normalize(Vec3{0, -1, -1});
  Moments by[2];
  for (int mis = 0; mis < 2; ++mis) {
    RenderSettings settings;
    settings.glossy = {Method::kUniform, 16};
    settings.glossy_mis = mis == 1;
    settings.sampler = SampleSequence::kIndependent;
    const Integrator integrator(scene, settings);
    for (uint64_t seed = 1; seed <= 20000; ++seed) {
      PixelCounts counts;
      by[mis].Add(integrator.Li(ray, {}, RandomStream(seed), counts).x);
      if (mis == 1 && seed == 1) {
        EXPECT_GT(counts.glossy_light_rays, 0u);
      }
    }
  }
  ASSERT_GT(by[0].mean(), 0.01);
  const double se = std::hypot(by[0].standard_error(), by[1].standard_error());
  EXPECT_NEAR(by[1].mean(), by[0].mean(), kSigmas * se);
  // A small bright triangle: the lobe rarely finds it, the light samples always do. (The
  // sun of the map is about as wide as the lobe: either strategy does well there.)
  if (!GetParam().environment) {
    EXPECT_LT(by[1].variance(), 0.5 * by[0].variance());
  }
}

INSTANTIATE_TEST_SUITE_P(Emitters, GlossyMisWith,
                         ::testing::Values(GlossyCase{"Environment", true},
                                           GlossyCase{"TriangleLight", false}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(EnvironmentLight, ReadFromASceneFile) {
  const std::filesystem::path folder = testing::FreshFolder("environment_light");
  Image map(4, 2);
  for (int i = 0; i < 8; ++i) map.pixels[i] = Rgb(0.1f * i, 0.2f, 0.3f);
  WriteExr(folder / "sky.exr", map);
  const SceneDescription scene = ParseSceneText(
      R"({"environment": {"map": "sky.exr", "intensity": 2, "rotation": 90}})", "s.json", folder);
  ASSERT_TRUE(scene.environment.has_value());
  EXPECT_EQ(scene.environment->map_width, 4);
  EXPECT_EQ(scene.environment->map_pixels[5], Rgb(0.5f, 0.2f, 0.3f));
  EXPECT_EQ(scene.environment->intensity, 2.0f);
  EXPECT_EQ(scene.environment->rotation_degrees, 90.0f);
  // Written and read back next to the map: the same scene.
  SceneDescription reread = ParseSceneText(SceneToJson(scene), "s.json", folder);
  reread.name = scene.name;
  EXPECT_TRUE(reread == scene);
  const SceneDescription constant =
      ParseSceneText(R"({"environment": {"colour": [0.1, 0.2, 0.3]}})", "c.json", ".");
  EXPECT_EQ(constant.environment->colour, Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_FALSE(constant.environment->has_map());
  SceneDescription constant_reread = ParseSceneText(SceneToJson(constant), "c.json", ".");
  constant_reread.name = constant.name;
  EXPECT_TRUE(constant_reread == constant);
}

TEST(EnvironmentLight, BadValuesAreLocated) {
  const std::filesystem::path folder = testing::FreshFolder("environment_light_errors");
  Image map(2, 1);
  map.pixels = {Rgb(1.0f), Rgb(1, -2, 0)};
  WriteExr(folder / "negative.exr", map);
  map.pixels = {Rgb(1.0f), Rgb(2.0f)};
  WriteExr(folder / "ok.exr", map);
  const struct {
    const char* marked;
    const char* keyword;
  } cases[] = {
      {R"({"environment": {"colour": 1, @"map": "sky.exr"}})", "cannot be combined"},
      {R"({"environment": @{}})", "needs either \"colour\" or \"map\""},
      {R"({"environment": {"colour": 1, @"rotation": 3}})", "applies only with a \"map\""},
      {R"({"environment": {@"color": 1}})", "unknown key \"color\" in environment"},
      {R"({"environment": {"map": @"missing.exr"}})", "cannot read environment map"},
      {R"({"environment": {"map": @"negative.exr"}})", "pixel (1, 0)"},
      {R"({"environment": {"map": "ok.exr", "intensity": @-1}})", "\"intensity\""},
      {R"({"environment": @[1, 2]})", "\"environment\" must be an object"},
  };
  for (const auto& c : cases) {
    const testing::MarkedText marked = testing::RemoveMarker(c.marked);
    testing::ExpectLocatedError(testing::SceneError(marked.text, folder), marked, {c.keyword});
  }
}

}  // namespace
}  // namespace adaptrace
