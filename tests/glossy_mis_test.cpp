// Glossy reflection with the lights sampled too (render/glossy_light_sampling.h): the two
// strategies' densities are normalised, the MIS estimate of a light seen in a rough floor is
// unbiased against a quadrature of the lobe over the light, with far less noise than the
// lobe alone, and the counts say how many rays went each way.
#include <adaptrace/render/glossy_light_sampling.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/sampling.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::kSigmas;
using testing::Moments;

constexpr float kRoughness = 0.3f;
const QuadLight kSmallLight{{0.1f, 1.5f, -1.7f}, {0.4f, 0, 0}, {0, 0, 0.4f}, Rgb(20.0f)};

// A rough mirror floor (y = 0, kr 0.8, no diffuse or Blinn-Phong term, so the direct light is
// zero) under a small bright light, in a black world. The ray from (0, 1, 1) hits the floor
// at the origin.
SceneDescription GlossyFloor() {
  SceneDescription d = testing::EmptyScene(1, 1);
  d.materials = {Material{
      .name = "floor", .diffuse = Rgb(0.0f), .reflective = Rgb(0.8f), .roughness = kRoughness}};
  d.quads.push_back({{-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0});
  d.quad_lights.push_back(kSmallLight);
  return d;
}

Ray TowardsTheOrigin() {
  Ray ray;
  ray.origin = {0, 1, 1};
  ray.direction = Normalize(Vec3{0, -1, -1});
  return ray;
}

// kr times the integral over the light of L_e p_lobe(w) cos(theta_light) / r^2, by the
// midpoint rule; p_lobe the Phong lobe (e + 1) / (2 pi) cos^e around the mirror direction,
// folded above the floor.
double QuadratureOfTheLobeOverTheLight() {
  const Vec3 mirror = Normalize(Vec3{0, 1, -1});
  const double e = GlossyExponent(kRoughness);
  const auto lobe = [&](const Vec3& d) {
    const auto raw = [&](const Vec3& x) {
      const double c = Dot(x, mirror);
      return c > 0 ? (e + 1) / (2 * kPi) * std::pow(c, e) : 0.0;
    };
    return raw(d) + raw({d.x, -d.y, d.z});
  };
  constexpr int kSteps = 400;
  const double cell = kSmallLight.Area() / (kSteps * kSteps);
  double sum = 0;
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {
      const Vec3 x = QuadLightPoint(kSmallLight, (i + 0.5f) / kSteps, (j + 0.5f) / kSteps);
      const double r2 = Dot(x, x);
      const Vec3 d = x / std::sqrt(static_cast<float>(r2));
      const double cos_light = -Dot(kSmallLight.Normal(), d);
      sum += lobe(d) * cos_light / r2 * cell;
    }
  return 0.8 * kSmallLight.radiance.x * sum;
}

TEST(GlossyLights, BothDensitiesIntegrateToOne) {
  const Scene scene(GlossyFloor());
  const ShadingPoint sp{{0, 0, 0},          {0, 1, 0}, {0, 0, 0}, Normalize(Vec3{0, 1, 1}),
                        &scene.material(0), 0.0f};
  std::vector<QuadLightCorners> corners = {QuadLightCorners(kSmallLight)};
  const GlossyLights lights(scene.description().quad_lights, corners, sp, {0, 1, 0},
                            Normalize(Vec3{0, 1, -1}), GlossyExponent(kRoughness),
                            LightSampling::kSolidAngle);
  ASSERT_FALSE(lights.empty());
  // Uniform directions over the sphere: the mean of pdf * 4 pi is the pdf's integral.
  Moments lobe, light;
  const RandomStream random(3);
  for (int k = 0; k < 400000; ++k) {
    const Vec2 u = random.Uniform2D(k);
    const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z));
    const Vec3 d{r * std::cos(2 * kPi * u.y), z, r * std::sin(2 * kPi * u.y)};
    lobe.Add(4 * kPi * lights.LobePdf(d));
    light.Add(4 * kPi * lights.LightPdf(d));
  }
  EXPECT_NEAR(lobe.mean(), 1.0, kSigmas * lobe.standard_error());
  EXPECT_NEAR(light.mean(), 1.0, kSigmas * light.standard_error());
}

// The light seen in the rough floor: lobe only and MIS both converge to the quadrature (the
// furnace-style check), MIS with a fraction of the lobe's variance.
TEST(GlossyMis, ALightInARoughFloorIsUnbiasedAndFarLessNoisy) {
  const Scene scene(GlossyFloor());
  const double exact = QuadratureOfTheLobeOverTheLight();
  ASSERT_GT(exact, 0.01);
  Moments by[2];
  for (int mis = 0; mis < 2; ++mis) {
    RenderSettings settings;
    settings.glossy = {Method::kUniform, 16};
    settings.glossy_mis = mis == 1;
    settings.sampler = SampleSequence::kIndependent;
    const Integrator integrator(scene, settings);
    for (uint64_t seed = 1; seed <= 20000; ++seed) {
      PixelCounts counts;
      by[mis].Add(integrator.Li(TowardsTheOrigin(), {}, RandomStream(seed), counts).x);
    }
    EXPECT_NEAR(by[mis].mean(), exact, kSigmas * by[mis].standard_error() + 1e-3 * exact)
        << (mis ? "MIS" : "lobe only");
  }
  RecordProperty("variance", fmt::format("lobe {:.4g} MIS {:.4g} exact {:.5f}", by[0].variance(),
                                         by[1].variance(), exact));
  EXPECT_LT(by[1].variance(), 0.1 * by[0].variance());
}

TEST(GlossyMis, AdaptiveGlossyIsUnbiasedWithMisAtEpsZero) {
  const Scene scene(GlossyFloor());
  const double exact = QuadratureOfTheLobeOverTheLight();
  RenderSettings settings;
  settings.glossy = {Method::kAdaptive, 32, 0.0f};
  const Integrator integrator(scene, settings);
  Moments estimates;
  for (uint64_t seed = 1; seed <= 8000; ++seed) {
    PixelCounts counts;
    estimates.Add(integrator.Li(TowardsTheOrigin(), {}, RandomStream(seed), counts).x);
    ASSERT_EQ(counts.effect(Effect::kGlossy).points, 1u);
  }
  EXPECT_NEAR(estimates.mean(), exact, kSigmas * estimates.standard_error() + 1e-3 * exact);
}

// N glossy samples: N / 2 (rounded up) along the lobe, the rest at the lights, each with a
// shadow ray unless it could add nothing; the effect counts both.
TEST(GlossyMis, CountsSayHowManyRaysWentAlongTheLobeAndHowManyToTheLights) {
  const Scene scene(GlossyFloor());
  for (int rays : {2, 7, 16}) {
    RenderSettings settings;
    settings.glossy = {Method::kUniform, rays};
    const Integrator integrator(scene, settings);
    PixelCounts counts;
    integrator.Li(TowardsTheOrigin(), {}, RandomStream(5), counts);
    const uint32_t lobe = static_cast<uint32_t>((rays + 1) / 2);
    EXPECT_EQ(counts.rays.reflection, lobe) << rays;
    EXPECT_LE(counts.glossy_light_rays, static_cast<uint32_t>(rays / 2)) << rays;
    EXPECT_GT(counts.glossy_light_rays, 0u) << rays;
    // The floor's own (hard) shadow ray besides.
    EXPECT_EQ(counts.rays.shadow - counts.effect(Effect::kShadows).rays, counts.glossy_light_rays)
        << rays;
    EXPECT_EQ(counts.effect(Effect::kGlossy).rays, lobe + counts.glossy_light_rays) << rays;
  }
  RenderSettings off;
  off.glossy = {Method::kUniform, 16};
  off.glossy_mis = false;
  PixelCounts counts;
  Integrator(scene, off).Li(TowardsTheOrigin(), {}, RandomStream(5), counts);
  EXPECT_EQ(counts.rays.reflection, 16u);
  EXPECT_EQ(counts.glossy_light_rays, 0u);
}

}  // namespace
}  // namespace adaptrace
