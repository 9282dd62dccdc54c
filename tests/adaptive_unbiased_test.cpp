// What the adaptive methods converge to on scenes whose answers are known in closed form:
// the mean over many seeds of TUM, adaptive glossy, TPM and SQM against the exact answer
// (FPM's counterpart: FpmVersusUniform in adaptive_refinement_test.cpp).
//
//   - Where the method must take all its samples (eps = 0 and a test that always fires;
//     SQM's full recursion), it is the uniform (or stratified) estimator: unbiased.
//   - TUM and adaptive glossy on scenes where every sample is 0 or 1 (an edge, an emitter
//     over a quadrant of the sky): the exact law of the method, eps > 0 included, follows
//     by enumerating the doubling's counts (DoublingLaw, with the method's float arithmetic).
//     Its mean minus the closed form is the bias the test and the stopping rule are allowed.
//   - TPM and SQM with eps > 0 have no such law here; their mean is allowed to be off by at
//     most eps (the difference the method accepts), plus the statistical tolerance.
//
// Statistics: fixed seeds, not tuned; tolerances are kSigmas standard errors, from the
// exact variance where the law is known, else from the sample.

#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/render/camera.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/pixel_estimator.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

constexpr double kSigmas = 4;
constexpr double kPiDouble = 3.14159265358979323846;

class Moments {
 public:
  void Add(double v) { sum_ += v, sum2_ += v * v, ++n_; }
  double mean() const { return sum_ / n_; }
  double standard_deviation() const {
    return std::sqrt(std::max(0.0, (sum2_ - sum_ * sum_ / n_) / (n_ - 1)));
  }
  double standard_error() const { return standard_deviation() / std::sqrt(double(n_)); }

 private:
  double sum_ = 0, sum2_ = 0;
  int64_t n_ = 0;
};

double Binomial(int n, int k, double p) {
  return std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)) *
         std::pow(p, k) * std::pow(1 - p, n - k);
}

struct Law {
  double mean = 0, variance = 0;
};

// The exact law of an estimate whose samples are Rgb(1) (or their red channel alone) with
// probability p, else 0, drawn as the doubling methods draw them: 4 test samples, then, if
// refines(ones among the 4), doubling to n with eps (RefineByDoubling's rule on the mean
// Rgb(ones) / count); value(ones, count) is the estimate where it stops.
Law DoublingLaw(double p, int n, float eps, const std::function<bool(int)>& refines,
                const std::function<double(int ones, int count)>& value) {
  double mean = 0, second = 0;
  const auto stop = [&](double probability, int ones, int count) {
    const double v = value(ones, count);
    mean += probability * v, second += probability * v * v;
  };
  const auto estimate = [](int ones, int count) {
    return Rgb(static_cast<float>(ones)) / static_cast<float>(count);
  };
  for (int s4 = 0; s4 <= 4; ++s4) {
    const double p4 = Binomial(4, s4, p);
    if (!refines(s4)) {
      stop(p4, s4, 4);
      continue;
    }
    std::vector<double> states(n + 1, 0.0);  // probability of `ones` at `count`, going on
    states[s4] = p4;
    for (int count = 4; count < n;) {
      const int next = std::min(2 * count, n);
      std::vector<double> going(n + 1, 0.0);
      for (int s = 0; s <= count; ++s) {
        if (states[s] == 0) continue;
        for (int k = 0; k <= next - count; ++k) {
          const double q = states[s] * Binomial(next - count, k, p);
          if (next == n || ColourDifference(estimate(s + k, next), estimate(s, count)) < eps)
            stop(q, s + k, next);
          else
            going[s + k] += q;
        }
      }
      states = going;
      count = next;
    }
  }
  return {mean, second - mean * mean};
}

// ----------------------------------------------------------------------------------------
// TUM and adaptive glossy: samples of 0 or 1, the exact law.

// Where the pinhole ray through `film` meets the plane z = -depth (test camera).
Vec3 FilmToPlane(const Camera& camera, Vec2 film, float depth) {
  const Ray r = camera.GenerateRay({film});
  return r.origin + r.direction * (depth / -r.direction.z);
}

// One pixel: a red emitter right of film x = 0.6 (covering 0.4 of the pixel) on black,
// and a tiny blue emitter (1e-6 of the pixel) around the centre. The centre sees blue and a
// random sample (almost surely) does not, so TUM's test always fires; a sample's red is 1
// with probability 0.4.
constexpr double kRedCoverage = 0.4;
SceneDescription EdgeWithSpeckScene() {
  SceneDescription d = testing::EmptyScene(1, 1);
  d.materials = {Material{.name = "red", .diffuse = Rgb(0.0f), .emission = {1, 0, 0}},
                 Material{.name = "blue", .diffuse = Rgb(0.0f), .emission = {0, 0, 1}}};
  const Camera camera(d.camera, 1, 1);
  const Vec3 corner = FilmToPlane(camera, {0.6f, -1}, 1);
  d.quads.push_back({corner, FilmToPlane(camera, {3, -1}, 1) - corner,
                     FilmToPlane(camera, {0.6f, 2}, 1) - corner, 0});
  constexpr float kHalf = 0.001f;  // off-centre: the quad's diagonal misses the centre ray
  d.quads.push_back({{-kHalf, -1.2f * kHalf, -0.5f}, {2 * kHalf, 0, 0}, {0, 2 * kHalf, 0}, 1});
  return d;
}

// A glossy floor (kr, no diffuse) seen straight down at the origin, the mirror direction
// straight up, and an emitter (radiance 1) over the quadrant x, z >= 0 of the sky: the Phong
// lobe is symmetric about the vertical, so a lobe sample sees it with probability 1/4.
const Rgb kKr{0.7f, 0.5f, 0.3f};
constexpr double kQuadrantOfTheSky = 0.25;
SceneDescription GlossyQuadrantScene() {
  SceneDescription d = testing::EmptyScene();
  d.materials = {
      Material{.name = "glossy", .diffuse = Rgb(0.0f), .reflective = kKr, .roughness = 0.5f},
      Material{.name = "sky", .diffuse = Rgb(0.0f), .emission = Rgb(1.0f)}};
  d.quads.push_back({{-50, 0, -53}, {0, 0, 100}, {100, 0, 0}, 0});  // diagonal off the origin
  constexpr float kFar = 1e4f;  // the lobe's mass beyond 89.97 degrees is negligible
  d.quads.push_back({{0, 5, 0}, {kFar, 0, 0}, {0, 0, kFar}, 1});
  return d;
}

struct LawCase {
  std::string name;
  bool glossy;  // adaptive glossy, else TUM
  float eps;
};
void PrintTo(const LawCase& c, std::ostream* os) { *os << c.name; }

class ExactLaw : public ::testing::TestWithParam<LawCase> {};

TEST_P(ExactLaw, MeanOverSeedsIsTheMethodsExactExpectation) {
  const LawCase& c = GetParam();
  constexpr int kRays = 32, kSeeds = 4000;
  const Scene scene(c.glossy ? GlossyQuadrantScene() : EdgeWithSpeckScene());
  RenderSettings settings;
  settings.sampler = SampleSequence::kIndependent;  // the exact law assumes independent samples
  Law law;
  double exact;
  if (c.glossy) {
    settings.glossy = {Method::kAdaptive, kRays, c.eps};
    exact = kKr.x * kQuadrantOfTheSky;
    const auto value = [](int ones, int count) {
      return (kKr * Rgb(static_cast<float>(ones)) / static_cast<float>(count)).x;
    };
    const float eps = c.eps;
    const auto refines = [eps](int ones) {
      std::array<Rgb, 4> test;
      for (int k = 0; k < 4; ++k) test[k] = Rgb(k < ones ? 1.0f : 0.0f);
      return AnyDiffersFromMean(test, eps);
    };
    law = DoublingLaw(kQuadrantOfTheSky, kRays, c.eps, refines, value);
  } else {
    settings.aa = {Method::kTum, kRays, c.eps};
    exact = kRedCoverage;
    law = DoublingLaw(
        kRedCoverage, kRays, c.eps, [](int) { return true; },
        [](int ones, int count) {
          return (Rgb(static_cast<float>(ones)) / static_cast<float>(count)).x;
        });
  }
  Moments estimates;
  int refined = 0;
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    PixelCounts counts;
    double v;
    if (c.glossy) {
      Ray ray;
      ray.origin = {0, 1, 0};
      ray.direction = {0, -1, 0};
      v = Integrator(scene, settings).Li(ray, {}, RandomStream(seed), counts).x;
      refined += counts.effect(Effect::kGlossy).refined;
    } else {
      v = PixelEstimator(scene, settings, seed).Estimate(0, 0, counts).x;
      refined += counts.effect(Effect::kAa).refined;
    }
    estimates.Add(v);
  }
  if (!c.glossy) {
    EXPECT_EQ(refined, kSeeds) << "the speck makes TUM's test fire every time";
  }
  EXPECT_NEAR(estimates.mean(), law.mean, kSigmas * std::sqrt(law.variance / kSeeds))
      << "exact law mean " << law.mean << ", closed form " << exact;
  EXPECT_NEAR(estimates.standard_deviation(), std::sqrt(law.variance),
              0.1 * std::sqrt(law.variance));
  if (!c.glossy && c.eps == 0) {
    EXPECT_NEAR(law.mean, exact, 1e-6) << "all N samples: unbiased";
  }
  RecordProperty("mean",
                 fmt::format("{:.5f} +- {:.5f}, exact law {:.5f}, closed form {:.5f}",
                             estimates.mean(), estimates.standard_error(), law.mean, exact));
  RecordProperty("allowed_bias", fmt::format("{:.5f}", law.mean - exact));
}

INSTANTIATE_TEST_SUITE_P(Cases, ExactLaw,
                         ::testing::Values(LawCase{"TumEps0", false, 0.0f},
                                           LawCase{"TumEps5", false, 0.05f},
                                           LawCase{"TumEps20", false, 0.2f},
                                           LawCase{"AdaptiveGlossyEps0", true, 0.0f},
                                           LawCase{"AdaptiveGlossyEps10", true, 0.1f}),
                         [](const auto& info) { return info.param.name; });

// The law is not that of uniform sampling: the stopping rule and, for glossy, 4 test samples
// that agree bias it (by what DoublingLaw says), so the check above can tell them apart.
TEST(ExactLaw, DoublingBiasesWhereTheTestOrTheStopCanCutTheSamplesShort) {
  const auto mean = [](int ones, int count) { return double(ones) / count; };
  const Law tum = DoublingLaw(
      0.4, 32, 0.2f, [](int) { return true; }, mean);
  EXPECT_GT(std::abs(tum.mean - 0.4), 1e-3);
  const Law all = DoublingLaw(
      0.4, 32, 0.0f, [](int) { return true; }, mean);
  EXPECT_NEAR(all.mean, 0.4, 1e-12);
  EXPECT_NEAR(all.variance, 0.4 * 0.6 / 32, 1e-12);
}

// ----------------------------------------------------------------------------------------
// TPM at a penumbra point: with eps = 0 the doubling never settles, so it draws all N
// samples of the uniform pattern. The estimate is the ratio (sum V g) / (sum g) of the
// visible fraction; its bias is at most sd(estimate) * cv(mean g) (Hartley and Ross), tiny
// here: the light (2 x 2) is 10 above the point, so g varies by 4%.

TEST(Tpm, PenumbraMeanIsTheClosedFormVisibleFraction) {
  const QuadLight light{{-1, 10, -1}, {2, 0, 0}, {0, 0, 2}, Rgb(3.0f)};  // faces down
  SceneDescription d = testing::EmptyScene();
  d.materials = {Material{.name = "grey", .diffuse = Rgb(0.8f)}};
  d.quad_lights.push_back(light);
  // An occluder at y = 5 over x >= 0.25 hides the part x >= 0.5 of the light from the origin.
  d.quads.push_back({{0.25f, 5, -20}, {0, 0, 40}, {20, 0, 0}, 0});
  const Scene scene(d);
  const Vec3 p{0, 0, 0}, n{0, 1, 0};
  const ShadingPoint sp{p, n, p, n, &scene.material(0), 0.0f};
  QuadLight visible_part = light;
  visible_part.edge_u.x = 1.5f;
  const double unoccluded = QuadLightIrradiance(light, p, n).x;
  const double fraction = QuadLightIrradiance(visible_part, p, n).x / unoccluded;
  const double radiance_scale = 0.8 / kPiDouble * unoccluded;
  // g = h^2 / r^4 over the light: largest at its centre, smallest at its corners.
  const double g_max = 1 / 100.0, g_min = 100 / ((100 + 2.0) * (100 + 2.0));
  const double cv_g1 = (g_max - g_min) / (2 * g_min);

  constexpr int kRays = 64, kSeeds = 1000;
  for (float eps_fraction : {0.0f, 0.1f}) {
    const float eps = static_cast<float>(eps_fraction * radiance_scale);
    const DirectLighting tpm(scene, {Method::kTpm, kRays, eps});
    Moments estimates;
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      PixelCounts counts;
      estimates.Add(tpm.Estimate(sp, RandomStream(seed), counts).x / radiance_scale);
      ASSERT_EQ(counts.effect(Effect::kShadows).refined, 1u);
      if (eps == 0) {
        ASSERT_EQ(counts.rays.shadow, 4u + kRays) << "eps 0: the corners and all N";
      }
    }
    const double ratio_bias = estimates.standard_deviation() * cv_g1 / std::sqrt(double(kRays));
    const double allowed = eps_fraction + ratio_bias;
    EXPECT_NEAR(estimates.mean(), fraction, kSigmas * estimates.standard_error() + allowed)
        << "eps " << eps_fraction << " of the unoccluded radiance";
    RecordProperty(fmt::format("eps{}", eps_fraction),
                   fmt::format("mean {:.5f} +- {:.5f}, closed form {:.5f}", estimates.mean(),
                               estimates.standard_error(), fraction));
  }
}

// ----------------------------------------------------------------------------------------
// SQM on a pixel whose colour varies everywhere: a diffuse wall (kd 1/2) at z = -1 filling
// the pixel [-1, 1]^2, lit by a point light 1/2 in front of it. With eps = 0 no quadrant
// equals its mean, so the recursion goes to the full depth: one uniform sample in each leaf,
// the stratified estimator of the pixel's mean radiance
//     kd I / (4 pi) * Omega,   Omega = the solid angle of the wall square seen from the light.

double RectangleSolidAngle(double x0, double x1, double y0, double y1, double h) {
  const auto corner = [h](double a, double b) {
    return std::atan(a * b / (h * std::sqrt(h * h + a * a + b * b)));
  };
  return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
}

class SqmPixel : public ::testing::TestWithParam<bool> {};

TEST_P(SqmPixel, FullRecursionIsUnbiasedAndEpsBoundsTheBias) {
  const bool reuse = GetParam();
  SceneDescription d = testing::EmptyScene(1, 1);  // material 0: white, kd 0.5
  d.quads.push_back({{-10, -10.3f, -1}, {20, 0, 0}, {0, 20, 0}, 0});
  const Vec3 light{0.3f, 0.2f, -0.5f};
  d.point_lights.push_back({light, Rgb(1.0f)});
  const Scene scene(d);
  const double h = 0.5;
  const double exact = 0.5 / (4 * kPiDouble) *
                       RectangleSolidAngle(-1 - light.x, 1 - light.x, -1 - light.y, 1 - light.y, h);
  constexpr int kDepth = 2, kSeeds = 1000;
  for (const auto& [method, eps] :
       {std::pair{Method::kUniform, 0.0f}, std::pair{Method::kSqm, 0.0f},
        std::pair{Method::kSqm, 0.05f}}) {
    RenderSettings settings;
    settings.aa = {method, 64, eps, kDepth, reuse};
    Moments estimates;
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      PixelCounts counts;
      estimates.Add(PixelEstimator(scene, settings, seed).Estimate(0, 0, counts).x);
      if (method == Method::kSqm && eps == 0) {
        ASSERT_EQ(counts.rays.camera, static_cast<uint32_t>(SqmMaxSamples(kDepth, reuse)));
      }
    }
    const std::string what = fmt::format("{} eps {}", MethodName(Effect::kAa, method), eps);
    EXPECT_NEAR(estimates.mean(), exact, kSigmas * estimates.standard_error() + eps) << what;
    RecordProperty(what, fmt::format("mean {:.5f} +- {:.5f}, closed form {:.5f}", estimates.mean(),
                                     estimates.standard_error(), exact));
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, SqmPixel, ::testing::Bool(), [](const auto& info) {
  return std::string(info.param ? "Reuse" : "Discard");
});

}  // namespace
}  // namespace adaptrace
