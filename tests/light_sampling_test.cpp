// Quad lights sampled by area and by solid angle (render/quad_light_sampling.h): where the
// samples land, that their weights have the same expectation (the irradiance over L A), that
// the shadow estimates stay unbiased with less noise, and that solid angle needs no extra
// ray below the horizon.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/quad_light_sampling.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::kGrey;
using testing::kLight;
using testing::kSigmas;
using testing::LightScene;
using testing::Moments;
using testing::PointAt;

struct Viewpoint {
  const char* name;
  QuadLight light;
  Vec3 point, normal;
};

// kLight (a 2 x 2 rectangle facing down at y = 2) from below; the same light from a point
// whose horizon cuts it; a parallelogram.
const Viewpoint kViews[] = {
    {"RectangleAbove", kLight, {0.3f, 0, 0.2f}, {0, 1, 0}},
    {"RectangleNear", kLight, {0.2f, 1.7f, -0.1f}, {0, 1, 0}},
    {"CutByTheHorizon", kLight, {0, 0, 0}, Normalize(Vec3{1, 0.15f, 0})},
    {"Parallelogram", {{-1, 2, -1}, {2, 0, 0}, {1, 0, 2}, Rgb(1.0f)}, {0, 0.5f, 0}, {0, 1, 0}},
};

class LightSamplingAt : public ::testing::TestWithParam<Viewpoint> {};

TEST_P(LightSamplingAt, SolidAngleSamplesLieOnTheLightAboveTheHorizon) {
  const Viewpoint& v = GetParam();
  const QuadLightSamples samples(v.light, v.light.Normal(), v.point, v.normal,
                                 LightSampling::kSolidAngle);
  ASSERT_TRUE(samples.by_solid_angle());
  const Vec3 n = Cross(v.light.edge_u, v.light.edge_v);
  const RandomStream random(11, SampleSequence::kSobol);
  for (int k = 0; k < 1024; ++k) {
    const LightTarget t = samples.At(random.Uniform2D(k));
    const Vec3 d = t.point - v.light.corner;
    // Light coordinates (s, t) of the point, and its distance off the light's plane.
    const float uu = Dot(v.light.edge_u, v.light.edge_u), uv = Dot(v.light.edge_u, v.light.edge_v);
    const float vv = Dot(v.light.edge_v, v.light.edge_v);
    const float du = Dot(d, v.light.edge_u), dv = Dot(d, v.light.edge_v);
    const float det = uu * vv - uv * uv;
    const float s = (du * vv - dv * uv) / det, tt = (dv * uu - du * uv) / det;
    ASSERT_NEAR(Dot(d, n) / Length(n), 0.0f, 1e-4f) << k;
    ASSERT_GE(s, -1e-4f) << k;
    ASSERT_LE(s, 1 + 1e-4f) << k;
    ASSERT_GE(tt, -1e-4f) << k;
    ASSERT_LE(tt, 1 + 1e-4f) << k;
    ASSERT_GE(Dot(t.point - v.point, v.normal), -1e-5f) << k << ": below the horizon";
    ASSERT_GE(t.weight, 0.0f);
    ASSERT_NEAR(t.inverse_distance, 1.0f / Length(t.point - v.point), 1e-5f);
  }
}

// Both samplings' weights average to E / (L A): the irradiance of a light of radiance 1 over
// its area. Solid angle's spread is smaller where the distance and the light's cosine vary
// over the light (near it).
TEST_P(LightSamplingAt, WeightsAverageToTheIrradianceOverTheAreaEitherWay) {
  const Viewpoint& v = GetParam();
  QuadLight unit = v.light;
  unit.radiance = Rgb(1.0f);
  const double expected = QuadLightIrradiance(unit, v.point, v.normal).x / unit.Area();
  ASSERT_GT(expected, 0);
  Moments by[2];
  for (int mode = 0; mode < 2; ++mode) {
    const LightSampling sampling = mode == 0 ? LightSampling::kArea : LightSampling::kSolidAngle;
    const QuadLightSamples samples(unit, unit.Normal(), v.point, v.normal, sampling);
    const RandomStream random(5);  // independent samples: a plain mean and standard error
    for (int k = 0; k < 200000; ++k) by[mode].Add(samples.At(random.Uniform2D(k)).weight);
    EXPECT_NEAR(by[mode].mean(), expected, kSigmas * by[mode].standard_error() + 1e-5 * expected)
        << LightSamplingName(sampling);
  }
  RecordProperty("spread",
                 fmt::format("area {:.4g} solid angle {:.4g}", by[0].variance(), by[1].variance()));
  if (std::string(v.name) == "RectangleNear") {
    EXPECT_LT(by[1].variance(), 0.5 * by[0].variance());
  }
}

INSTANTIATE_TEST_SUITE_P(Views, LightSamplingAt, ::testing::ValuesIn(kViews),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(LightSampling, AFarLightTooSmallToMeasureGoesByArea) {
  const QuadLight tiny{{-1e-4f, 1000, -1e-4f}, {2e-4f, 0, 0}, {0, 0, 2e-4f}, Rgb(1.0f)};
  const QuadLightSamples samples(tiny, tiny.Normal(), {0, 0, 0}, {0, 1, 0},
                                 LightSampling::kSolidAngle);
  EXPECT_FALSE(samples.by_solid_angle());
  const LightTarget t = samples.At({0.5f, 0.5f});
  EXPECT_GT(t.weight, 0.0f);
}

TEST(LightSampling, NamesRoundTrip) {
  for (LightSampling s : {LightSampling::kArea, LightSampling::kSolidAngle})
    EXPECT_EQ(ParseLightSampling(LightSamplingName(s)), s);
  EXPECT_EQ(ParseLightSampling("solid_angle"), std::nullopt);
}

// Points in the penumbra of testing::LightScene, far from the light and close under it.
struct PenumbraPoint {
  const char* name;
  Vec3 point;
};
class LightSamplingPenumbra : public ::testing::TestWithParam<PenumbraPoint> {};

// Both samplings are unbiased for the visible fraction (up to the ratio estimator's O(1/N)).
TEST_P(LightSamplingPenumbra, EstimatesAreUnbiasedEitherWay) {
  const Scene scene(LightScene(true));
  const Vec3 n = Normalize(Vec3{-0.3f, 1, 0.2f});
  const ShadingPoint sp = PointAt(GetParam().point, n, scene.material(0));
  // The occluder's edge (x = 0, y = 1) seen from the point: the light is visible where
  // x < edge, a quad of its own.
  const Vec3 p = sp.point;
  const float edge = p.x - p.x * (2 - p.y) / (1 - p.y);
  QuadLight visible_part = kLight;
  visible_part.edge_u.x = edge - kLight.corner.x;
  const double unoccluded = (kGrey.diffuse / kPi * QuadLightIrradiance(kLight, sp.point, n)).x;
  const double exact =
      QuadLightIrradiance(visible_part, sp.point, n).x / QuadLightIrradiance(kLight, sp.point, n).x;
  constexpr int kRays = 16, kSeeds = 4000;
  Moments error[2], squared[2];
  for (int mode = 0; mode < 2; ++mode) {
    const LightSampling sampling = mode == 0 ? LightSampling::kArea : LightSampling::kSolidAngle;
    const DirectLighting direct(scene, {Method::kUniform, kRays}, sampling);
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      PixelCounts counts;
      const double e = direct.Estimate(sp, RandomStream(seed), counts).x / unoccluded - exact;
      error[mode].Add(e);
      squared[mode].Add(e * e);
      ASSERT_EQ(counts.rays.shadow, uint32_t(kRays));
    }
    // The ratio estimator's bias is O(1/N): allow 1 / N^2 of it beyond the noise.
    EXPECT_NEAR(error[mode].mean(), 0.0,
                kSigmas * error[mode].standard_error() + 1.0 / (kRays * kRays))
        << LightSamplingName(sampling);
  }
  RecordProperty(
      "mse", fmt::format("area {:.4g} solid angle {:.4g}", squared[0].mean(), squared[1].mean()));
  // Not less noisy: the diffuse estimate already uses the exact unoccluded irradiance, so
  // only the visible fraction's noise is left, and that depends on where the shadow's edge
  // falls, not on the light's distance and cosine (docs/benchmarks.md).
}

INSTANTIATE_TEST_SUITE_P(Points, LightSamplingPenumbra,
                         ::testing::Values(PenumbraPoint{"Far", {0.3f, 0, 0.1f}},
                                           PenumbraPoint{"Near", {0.05f, 0.9f, 0.1f}}),
                         [](const auto& info) { return std::string(info.param.name); });

// A point whose horizon leaves only a sliver of the light above it: area samples fall below
// the horizon and need the extra ray to the sliver's centre; by solid angle every sample
// counts, so N rays are exactly N, for every method that samples the light.
TEST(LightSampling, SolidAngleTracesExactlyNRaysWhereTheHorizonCutsTheLight) {
  const Scene scene(LightScene(false));
  const ShadingPoint sp = PointAt({0, 0, 0}, Normalize(Vec3{1, 0.05f, 0}), scene.material(0));
  ASSERT_TRUE(QuadLightReaches(kLight, sp.point, sp.normal));
  for (int rays : {1, 2, 5, 8}) {
    int extra_by_area = 0;
    for (uint64_t seed = 1; seed <= 200; ++seed) {
      for (LightSampling sampling : {LightSampling::kArea, LightSampling::kSolidAngle}) {
        const DirectLighting direct(scene, {Method::kUniform, rays}, sampling);
        PixelCounts counts;
        const Rgb lit = direct.Estimate(sp, RandomStream(seed, SampleSequence::kSobol), counts);
        EXPECT_GT(lit.x, 0.0f) << LightSamplingName(sampling) << " " << rays << " seed " << seed;
        if (sampling == LightSampling::kSolidAngle)
          ASSERT_EQ(counts.rays.shadow, uint32_t(rays)) << rays << " rays, seed " << seed;
        else
          extra_by_area += static_cast<int>(counts.rays.shadow) - rays;
      }
    }
    if (rays == 1) {  // (two Sobol samples always put one on each side of the cut)
      EXPECT_GT(extra_by_area, 0) << "the case the test is about never arose";
    }
  }
}

// The glossy highlight of a light in a Blinn-Phong lobe: A / N sum f L V g by area,
// Omega / N sum f L V cos by solid angle: the same expectation, and less noise close under
// the light.
TEST(LightSampling, SpecularHighlightHasTheSameExpectationEitherWay) {
  SceneDescription d = LightScene(false);
  d.materials = {
      Material{.name = "shiny", .diffuse = Rgb(0.0f), .specular = Rgb(0.5f), .shininess = 20}};
  const Scene scene(d);
  const ShadingPoint sp{{0.4f, 1.2f, 0},    {0, 1, 0},
                        {0.4f, 1.2f, 0},    Normalize(Vec3{-1, 1, 0.3f}),
                        &scene.material(0), 0.0f};
  Moments by[2];
  for (int mode = 0; mode < 2; ++mode) {
    const LightSampling sampling = mode == 0 ? LightSampling::kArea : LightSampling::kSolidAngle;
    const DirectLighting direct(scene, {Method::kUniform, 4}, sampling);
    for (uint64_t seed = 1; seed <= 20000; ++seed) {
      PixelCounts counts;
      by[mode].Add(direct.Estimate(sp, RandomStream(seed), counts).x);
    }
  }
  ASSERT_GT(by[0].mean(), 0.01);
  const double tolerance = kSigmas * std::sqrt(by[0].standard_error() * by[0].standard_error() +
                                               by[1].standard_error() * by[1].standard_error());
  EXPECT_NEAR(by[1].mean(), by[0].mean(), tolerance);
  RecordProperty("variance",
                 fmt::format("area {:.4g} solid angle {:.4g}", by[0].variance(), by[1].variance()));
  // Near the light, the r^2 and cosine factors that solid angle leaves out dominate.
  EXPECT_LT(by[1].variance(), 0.8 * by[0].variance());
}

}  // namespace
}  // namespace adaptrace
