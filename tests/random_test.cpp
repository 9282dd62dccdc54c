#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace adaptrace {
namespace {

// Chi-square of n pairs (a(i), b(i)) over 16 x 16 equal cells of the unit square: for
// independent uniform a and b it has 255 degrees of freedom (mean 255, sd 22.6).
template <class A, class B>
double PairChiSquare(int n, A a, B b) {
  constexpr int kCells = 16;
  std::array<int, kCells * kCells> cells{};
  for (int i = 0; i < n; ++i) {
    const float u = a(i), v = b(i);
    ++cells.at(static_cast<size_t>(v * kCells) * kCells + static_cast<size_t>(u * kCells));
  }
  const double expected = static_cast<double>(n) / (kCells * kCells);
  double chi2 = 0;
  for (int c : cells) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

// Uniform draws, at a fixed key, from every stream a render uses: across sample indices,
// dimensions, child streams and neighbouring pixels' streams, each pair must look like two
// independent uniform numbers. A stream that ignored its index, dimension, tag or pixel
// would give the same or a correlated number on both sides, and a biased mixer uneven cells.
TEST(RandomStream, UniformIsUniformAndIndependentAcrossIndicesDimensionsAndStreams) {
  constexpr int kSamples = 100000;
  const RandomStream stream(42);
  const RandomStream child1 = stream.Child(1), child2 = stream.Child(2);
  const RandomStream pixel = PixelStream(3, 10, 20), right = PixelStream(3, 11, 20),
                     below = PixelStream(3, 10, 21), reseeded = PixelStream(4, 10, 20);

  // The mean and variance of one dimension: 1/2 and 1/12, with standard errors
  // 0.289 / sqrt(n) = 9.1e-4 and 0.0745 / sqrt(n) = 2.4e-4; 5 of them as the tolerance.
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double u = stream.Uniform(i);
    sum += u, sum2 += u * u;
  }
  const double mean = sum / kSamples, variance = sum2 / kSamples - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * 9.1e-4);
  EXPECT_NEAR(variance, 1.0 / 12, 5 * 2.4e-4);

  // Chi-square bounds at p = 1e-5 on either side for 255 degrees of freedom (Wilson-Hilferty):
  // too even is as suspicious as too uneven.
  const auto expect_independent = [&](const char* what, auto a, auto b) {
    const double chi2 = PairChiSquare(kSamples, a, b);
    EXPECT_LT(chi2, 363.0) << what;
    EXPECT_GT(chi2, 170.0) << what;
  };
  expect_independent(
      "dimensions 0 and 1 of one sample", [&](int i) { return stream.Uniform(i, 0); },
      [&](int i) { return stream.Uniform(i, 1); });
  expect_independent(
      "consecutive samples", [&](int i) { return stream.Uniform(2 * i); },
      [&](int i) { return stream.Uniform(2 * i + 1); });
  expect_independent(
      "a stream and its child", [&](int i) { return stream.Uniform(i); },
      [&](int i) { return child1.Uniform(i); });
  expect_independent(
      "two children", [&](int i) { return child1.Uniform(i); },
      [&](int i) { return child2.Uniform(i); });
  expect_independent(
      "horizontally neighbouring pixels", [&](int i) { return pixel.Uniform(i); },
      [&](int i) { return right.Uniform(i); });
  expect_independent(
      "vertically neighbouring pixels", [&](int i) { return pixel.Uniform(i); },
      [&](int i) { return below.Uniform(i); });
  expect_independent(
      "one pixel under two seeds", [&](int i) { return pixel.Uniform(i); },
      [&](int i) { return reseeded.Uniform(i); });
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
