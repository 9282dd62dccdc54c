#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace adaptrace {
namespace {

TEST(RandomStream, UniformIsInUnitInterval) {
  RandomStream stream(42);
  for (int i = 0; i < 1000; ++i) {
    const float u = stream.Uniform(i);
    EXPECT_GE(u, 0.0f);
    EXPECT_LT(u, 1.0f);
  }
}

// Uniform2D takes both numbers from one hash: they must still be uniform and independent.
TEST(RandomStream, Uniform2DIsUniformAndUncorrelated) {
  const RandomStream stream(7);
  constexpr int kSamples = 200000, kCells = 16;
  std::array<int, kCells * kCells> cells{};
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec2 u = stream.Uniform2D(i);
    ASSERT_GE(u.x, 0.0f);
    ASSERT_LT(u.x, 1.0f);
    ASSERT_GE(u.y, 0.0f);
    ASSERT_LT(u.y, 1.0f);
    sx += u.x, sy += u.y, sxx += u.x * u.x, syy += u.y * u.y, sxy += u.x * u.y;
    ++cells[static_cast<int>(u.y * kCells) * kCells + static_cast<int>(u.x * kCells)];
  }
  const double n = kSamples;
  const double mx = sx / n, my = sy / n;
  const double vx = sxx / n - mx * mx, vy = syy / n - my * my;
  // Standard errors: mean 0.29/sqrt(n) = 6.5e-4, variance ~4e-4 of 1/12, correlation 2.2e-3.
  EXPECT_NEAR(mx, 0.5, 0.003);
  EXPECT_NEAR(my, 0.5, 0.003);
  EXPECT_NEAR(vx, 1.0 / 12, 0.002);
  EXPECT_NEAR(vy, 1.0 / 12, 0.002);
  EXPECT_NEAR((sxy / n - mx * my) / std::sqrt(vx * vy), 0.0, 0.011);
  // Chi-square over 256 cells (255 degrees of freedom): mean 255, sd 22.6; 360 is p < 1e-4.
  const double expected = n / (kCells * kCells);
  double chi2 = 0;
  for (int c : cells) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 360.0);
  EXPECT_GT(chi2, 170.0);  // too even is as suspicious as too uneven
}

TEST(RandomStream, Uniform2DDimensionsAreDistinctStreams) {
  const RandomStream stream(11);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec2 a = stream.Uniform2D(i, 0), b = stream.Uniform2D(i, 2);
    equal += a.x == b.x || a.y == b.y;
  }
  EXPECT_LE(equal, 2);
}

}  // namespace
}  // namespace adaptrace
