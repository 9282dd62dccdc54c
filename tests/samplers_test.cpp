// The Sobol sequence and its Owen scrambling: the direction numbers against Boost.Random's own
// engine, the net property of power-of-two prefixes (before and after scrambling), the
// scrambled points' uniformity and independence, and the convergence rate they buy.

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>
#include <adaptrace/samplers/sobol_stream.h>
#include <gtest/gtest.h>

#include <boost/random/sobol.hpp>
#include <cmath>
#include <functional>
#include <vector>

namespace adaptrace {
namespace {

TEST(Sobol, MatchesBoostEngineInEveryDimension) {
  // Boost's engine walks the sequence in Gray-code order and starts at index 1.
  boost::random::sobol_engine<uint32_t, 32> engine(kSobolDimensions);
  for (uint32_t n = 1; n <= 4096; ++n)
    for (int d = 0; d < kSobolDimensions; ++d)
      ASSERT_EQ(engine(), SobolBits(n ^ (n >> 1), d)) << "point " << n << " dimension " << d;
}

TEST(Sobol, FirstPointIsTheOriginAndDimensionZeroIsVanDerCorput) {
  for (int d = 0; d < kSobolDimensions; ++d) EXPECT_EQ(SobolBits(0, d), 0u);
  for (uint32_t i = 0; i < 1000; ++i) EXPECT_EQ(SobolBits(i, 0), ReverseBits(i));
}

// Whether points [0, 2^m) of (x, y) put exactly one point in every elementary interval
// [a 2^-i, (a+1) 2^-i) x [b 2^-j, (b+1) 2^-j) with i + j = m: a (0, m, 2)-net.
bool IsZeroNet2D(int m, const std::function<std::pair<uint32_t, uint32_t>(uint32_t)>& point) {
  const uint32_t n = 1u << m;
  for (int i = 0; i <= m; ++i) {
    const int j = m - i;
    std::vector<int> cells(n, 0);
    for (uint32_t k = 0; k < n; ++k) {
      const auto [x, y] = point(k);
      const uint32_t cx = i == 0 ? 0 : x >> (32 - i), cy = j == 0 ? 0 : y >> (32 - j);
      if (++cells[(cx << j) | cy] > 1) return false;
    }
  }
  return true;
}

// Whether points [0, 2^m) put exactly one point in every interval of length 2^-m.
bool IsZeroNet1D(int m, const std::function<uint32_t(uint32_t)>& point) {
  const uint32_t n = 1u << m;
  std::vector<int> cells(n, 0);
  for (uint32_t k = 0; k < n; ++k)
    if (++cells[m == 0 ? 0 : point(k) >> (32 - m)] > 1) return false;
  return true;
}

TEST(Sobol, PowerOfTwoPrefixesAreNets) {
  for (int m = 0; m <= 12; ++m) {
    EXPECT_TRUE(IsZeroNet2D(m,
                            [](uint32_t k) {
                              return std::pair{SobolBits(k, 0), SobolBits(k, 1)};
                            }))
        << "2^" << m;
    for (int d = 0; d < kSobolDimensions; ++d)
      EXPECT_TRUE(IsZeroNet1D(m, [d](uint32_t k) { return SobolBits(k, d); }))
          << "2^" << m << " dimension " << d;
  }
}

TEST(OwenScrambling, KeepsPrefixesNets) {
  for (uint64_t seed : {1ull, 2ull, 0x123456789abcdefull, ~0ull, 77ull}) {
    const uint64_t sx = MixBits(seed), sy = MixBits(seed + 1);
    for (int m = 0; m <= 12; ++m) {
      EXPECT_TRUE(IsZeroNet2D(
          m,
          [&](uint32_t k) {
            return std::pair{OwenScramble(SobolBits(k, 0), sx), OwenScramble(SobolBits(k, 1), sy)};
          }))
          << "seed " << seed << ", 2^" << m;
    }
  }
}

TEST(OwenScrambling, IsABijectionOfTheTopBits) {
  // Flipping bits by functions of the bits above permutes the 2^16 values of a 16-bit prefix.
  std::vector<bool> seen(1u << 16, false);
  for (uint32_t v = 0; v < (1u << 16); ++v) {
    const uint32_t top = OwenScramble(v << 16, 0x5eedull) >> 16;
    EXPECT_FALSE(seen[top]);
    seen[top] = true;
  }
}

// Chi-square of `values` in [0, 1) against 16 equal bins.
double ChiSquare16(const std::vector<float>& values) {
  std::vector<double> bins(16, 0.0);
  for (float v : values) bins[std::min(15, static_cast<int>(v * 16))] += 1;
  const double expected = static_cast<double>(values.size()) / 16;
  double chi2 = 0;
  for (double b : bins) chi2 += (b - expected) * (b - expected) / expected;
  return chi2;
}

TEST(OwenScrambling, EachPointIsUniformOverSeeds) {
  // 15 degrees of freedom: P(chi2 > 37.7) = 0.001.
  for (uint32_t index : {0u, 1u, 5u, 1000u, 65535u}) {
    std::vector<float> x, y;
    for (uint64_t seed = 0; seed < 20000; ++seed) {
      const Vec2 p = SobolStream(seed).Get2D(index);
      x.push_back(p.x), y.push_back(p.y);
    }
    EXPECT_LT(ChiSquare16(x), 37.7) << "index " << index;
    EXPECT_LT(ChiSquare16(y), 37.7) << "index " << index;
  }
}

double Correlation(const std::vector<float>& a, const std::vector<float>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= a.size(), mb /= b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(SobolStream, NestedAndNeighbouringStreamsAreUncorrelated) {
  // A parent's sample and the sample of a child stream (a shading point under camera sample
  // j) or of the neighbouring pixel: correlations within 4 standard errors of 0.
  constexpr int kCount = 20000;
  for (uint32_t index : {0u, 3u, 17u}) {
    std::vector<float> parent, child, neighbour, other_axis;
    for (int i = 0; i < kCount; ++i) {
      const RandomStream pixel = PixelStream(9, i, 0);
      const Vec2 p = SobolStream(pixel.key()).Get2D(index);
      parent.push_back(p.x), other_axis.push_back(p.y);
      child.push_back(SobolStream(pixel.Child(index).key()).Get2D(index).x);
      neighbour.push_back(SobolStream(PixelStream(9, i + 1, 0).key()).Get2D(index).x);
    }
    const double bound = 4.0 / std::sqrt(static_cast<double>(kCount));
    EXPECT_LT(std::abs(Correlation(parent, child)), bound) << index;
    EXPECT_LT(std::abs(Correlation(parent, neighbour)), bound) << index;
    EXPECT_LT(std::abs(Correlation(parent, other_axis)), bound) << index;
  }
}

// The least-squares slope of log(relMSE) against log(N) of the N-sample estimate of
// `integrand` over [0,1)^2 (exact value `exact`), N = 4 .. 1024, over 256 streams.
double ConvergenceSlope(const std::function<double(Vec2)>& integrand, double exact,
                        const std::function<Vec2(uint64_t stream, uint32_t k)>& sample) {
  std::vector<double> log_n, log_error;
  for (int n = 4; n <= 1024; n *= 2) {
    double squared = 0;
    constexpr int kStreams = 256;
    for (uint64_t s = 0; s < kStreams; ++s) {
      double sum = 0;
      for (int k = 0; k < n; ++k) sum += integrand(sample(s, static_cast<uint32_t>(k)));
      const double e = sum / n - exact;
      squared += e * e;
    }
    log_n.push_back(std::log(n));
    log_error.push_back(std::log(squared / kStreams / (exact * exact)));
  }
  double mx = 0, my = 0;
  for (size_t i = 0; i < log_n.size(); ++i) mx += log_n[i], my += log_error[i];
  mx /= log_n.size(), my /= log_n.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < log_n.size(); ++i)
    sxy += (log_n[i] - mx) * (log_error[i] - my), sxx += (log_n[i] - mx) * (log_n[i] - mx);
  return sxy / sxx;
}

const auto kSobol = [](uint64_t stream, uint32_t k) { return SobolStream(stream + 1).Get2D(k); };
const auto kIndependent = [](uint64_t stream, uint32_t k) {
  return RandomStream(stream + 1).Uniform2D(k);
};

TEST(SobolStream, SmoothIntegrandsConvergeFasterThanOneOverN) {
  // (1 + x)(1 + y^2): integral 1.5 * 4/3 = 2. Owen-scrambled nets give MSE ~ N^-3 here.
  const auto f = [](Vec2 p) { return (1.0 + p.x) * (1.0 + p.y * p.y); };
  const double sobol = ConvergenceSlope(f, 2.0, kSobol);
  const double independent = ConvergenceSlope(f, 2.0, kIndependent);
  EXPECT_LT(sobol, -2.5) << sobol;
  EXPECT_NEAR(independent, -1.0, 0.2);
}

TEST(SobolStream, EdgesConvergeFasterThanOneOverN) {
  // A shadow edge across the light: the indicator of x + y < 1 (integral 1/2). Owen-scrambled
  // nets give about N^-1.5 for such discontinuities.
  const auto f = [](Vec2 p) { return p.x + p.y < 1.0f ? 1.0 : 0.0; };
  const double sobol = ConvergenceSlope(f, 0.5, kSobol);
  EXPECT_LT(sobol, -1.3) << sobol;
  EXPECT_NEAR(ConvergenceSlope(f, 0.5, kIndependent), -1.0, 0.2);
}

}  // namespace
}  // namespace adaptrace
