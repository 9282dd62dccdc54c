// The uniform curve of `compare` and the equal-error cost read off it (uniform_curve.h):
// exact on a power law, extrapolation marked, no number where the curve cannot give one.

#include <adaptrace/report/uniform_curve.h>
#include <gtest/gtest.h>

#include <cmath>

namespace adaptrace {
namespace {

// err = a c^-b in rays, time = t0 + k * rays is not a power law; time proportional to rays is.
std::vector<CurvePoint> PowerLawCurve(double a, double b, double seconds_per_ray) {
  std::vector<CurvePoint> curve;
  for (int n : CurveLadder(256)) {
    const double rays = 1000.0 * n;
    curve.push_back({n, rays, seconds_per_ray * rays, a * std::pow(rays, -b)});
  }
  return curve;
}

TEST(UniformCurve, LadderDoublesUpToTheMaximum) {
  EXPECT_EQ(CurveLadder(1), std::vector<int>({1}));
  EXPECT_EQ(CurveLadder(16), std::vector<int>({1, 2, 4, 8, 16}));
  EXPECT_EQ(CurveLadder(24), std::vector<int>({1, 2, 4, 8, 16, 24}));
  EXPECT_EQ(CurveMethod(Effect::kAa), Method::kStratified);
  EXPECT_EQ(CurveMethod(Effect::kMotion), Method::kUniform);
  RenderSettings base;
  base.shadows = {Method::kUniform, 4, 0.01f};
  const RenderSettings s = CurveSettings(base, Effect::kAa, 8);
  EXPECT_EQ(s.aa.method, Method::kStratified);
  EXPECT_EQ(s.aa.rays, 8);
  EXPECT_EQ(s.shadows, base.shadows);
}

TEST(UniformCurve, InterpolationIsExactOnAPowerLaw) {
  const double a = 3.0, b = 0.9, k = 2e-7;
  const auto curve = PowerLawCurve(a, b, k);
  // Between ladder points, on them, at both ends.
  for (double rays : {1000.0, 1500.0, 3000.0, 5000.0, 77777.0, 200000.0, 256000.0}) {
    const double err = a * std::pow(rays, -b);
    const EqualError eq = EqualErrorCost(curve, err);
    ASSERT_EQ(eq.kind, EqualErrorKind::kInterpolated) << rays;
    EXPECT_NEAR(eq.rays / rays, 1.0, 1e-9) << rays;
    EXPECT_NEAR(eq.seconds / (k * rays), 1.0, 1e-9) << rays;
  }
}

TEST(UniformCurve, BeyondTheEndsItExtrapolatesAndSaysSo) {
  const double a = 3.0, b = 0.5, k = 1e-6;
  const auto curve = PowerLawCurve(a, b, k);
  // Below the best point (more rays than the curve has) and above its cheapest.
  for (double rays : {1e6, 1e8, 100.0}) {
    const EqualError eq = EqualErrorCost(curve, a * std::pow(rays, -b));
    ASSERT_EQ(eq.kind, EqualErrorKind::kExtrapolated) << rays;
    EXPECT_NEAR(eq.rays / rays, 1.0, 1e-9) << rays;
    EXPECT_NEAR(eq.seconds / (k * rays), 1.0, 1e-9) << rays;
  }
  EXPECT_EQ(EqualErrorKindName(EqualErrorKind::kExtrapolated), "extrapolated");
}

TEST(UniformCurve, NoNumberWhereTheCurveCannotGiveOne) {
  auto curve = PowerLawCurve(1.0, 1.0, 1e-6);
  EXPECT_EQ(EqualErrorCost(curve, 0).kind, EqualErrorKind::kNone);  // a run equal to the reference
  EXPECT_EQ(EqualErrorCost({curve[0]}, 1e-3).kind, EqualErrorKind::kNone);
  EXPECT_EQ(EqualErrorCost({}, 1e-3).kind, EqualErrorKind::kNone);
  // The last segment does not fall (the reference's own noise): nothing to extrapolate along.
  curve.back().rel_mse = curve[curve.size() - 2].rel_mse * 1.2;
  const EqualError eq = EqualErrorCost(curve, curve.back().rel_mse * 1e-3);
  EXPECT_EQ(eq.kind, EqualErrorKind::kBeyond);
  EXPECT_EQ(EqualErrorKindName(eq.kind), "beyond the curve");
}

TEST(UniformCurve, ANoisyCurveIsReadAtItsFirstCrossing) {
  // Errors 1e-2, 4e-3, 5e-3, 1e-3: 4.5e-3 is first reached between the first two points.
  std::vector<CurvePoint> curve = {
      {1, 10, 1, 1e-2}, {2, 20, 2, 4e-3}, {4, 40, 4, 5e-3}, {8, 80, 8, 1e-3}};
  const EqualError eq = EqualErrorCost(curve, 4.5e-3);
  ASSERT_EQ(eq.kind, EqualErrorKind::kInterpolated);
  EXPECT_GT(eq.rays, 10);
  EXPECT_LT(eq.rays, 20);
  // A point with zero error is left out rather than breaking the log scale.
  curve.insert(curve.begin() + 1, CurvePoint{2, 15, 1.5, 0});
  EXPECT_EQ(EqualErrorCost(curve, 4.5e-3).kind, EqualErrorKind::kInterpolated);
}

}  // namespace
}  // namespace adaptrace
