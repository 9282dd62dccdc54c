// Stratification of every sampler's power-of-two prefixes, through RandomStream as the
// renderer reads it: a stratified stream's first 4^j samples are a jittered 2^j x 2^j grid
// and its first 2 4^j split each cell in two; a Sobol stream's prefixes are (0, m, 2)-nets
// (every elementary interval, not only squares); 1D domains put one sample in each interval
// of length 2^-m. Independent streams fail the same checks, which shows they can fail.

#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace adaptrace {
namespace {

constexpr SampleSequence kIndependent = SampleSequence::kIndependent;
constexpr SampleSequence kStratified = SampleSequence::kStratified;
constexpr SampleSequence kSobol = SampleSequence::kSobol;

// The streams a render reads: a pixel's film and lens streams, a shading point's light
// stream two levels down, a plain key.
std::vector<RandomStream> Streams(SampleSequence sequence) {
  std::vector<RandomStream> out;
  for (int p = 0; p < 4; ++p) {
    const RandomStream pixel = PixelStream(11, 3 * p, 7 - p, sequence);
    out.push_back(pixel.Child(streams::kFilm));
    out.push_back(pixel.Child(streams::kLens).WithDimensions(2));
    out.push_back(pixel.Child(streams::kPath + p).Child(streams::kShadow + 1));
  }
  out.push_back(RandomStream(0, sequence));
  return out;
}

// Samples [0, n) of a stream's 2D domain `dimension` as 24-bit integers (the floats are
// multiples of 2^-24, so the cell of a point is exact).
struct Cell {
  uint32_t x, y;
};
std::vector<Cell> Points2D(const RandomStream& stream, uint32_t n, uint32_t dimension) {
  std::vector<Cell> out;
  for (uint32_t k = 0; k < n; ++k) {
    const Vec2 u = stream.Uniform2D(k, dimension);
    out.push_back({static_cast<uint32_t>(u.x * 0x1p24f), static_cast<uint32_t>(u.y * 0x1p24f)});
  }
  return out;
}

// Whether every box of the 2^i x 2^j grid holds exactly `share` points (share 2^(i+j) points).
bool SharePerBox(const std::vector<Cell>& points, int i, int j, int share) {
  std::vector<int> count(size_t{1} << (i + j), 0);
  for (const Cell& p : points)
    if (++count[((p.x >> (24 - i)) << j) | (p.y >> (24 - j))] > share) return false;
  return true;
}
bool OnePerBox(const std::vector<Cell>& points, int i, int j) {
  return SharePerBox(points, i, j, 1);
}

// Jittered stratification of a prefix of 2^m points: one per cell of the 2^(m/2) square grid
// for even m; for odd m two per such cell, one in each half (x halves or y halves).
bool SquareStrata(const std::vector<Cell>& points, int m) {
  const int j = m / 2;
  if (m % 2 == 0) return OnePerBox(points, j, j);
  return OnePerBox(points, j + 1, j) || OnePerBox(points, j, j + 1);
}

// A (t, m, 2)-net: every elementary interval of area 2^(t-m) holds 2^t of the 2^m points.
bool ElementaryIntervals(const std::vector<Cell>& points, int m, int t = 0) {
  for (int i = 0; i <= m - t; ++i)
    if (!SharePerBox(points, i, m - t - i, 1 << t)) return false;
  return true;
}

// Samples [0, 2^m) of a 1D domain: one in each interval of length 2^-m.
bool Strata1D(const RandomStream& stream, int m, uint32_t dimension) {
  std::vector<int> count(size_t{1} << m, 0);
  for (uint32_t k = 0; k < (1u << m); ++k) {
    const uint32_t v = static_cast<uint32_t>(stream.Uniform(k, dimension) * 0x1p24f);
    if (++count[v >> (24 - m)] > 1) return false;
  }
  return true;
}

constexpr int kMaxLog = 12;  // prefixes up to 4096 samples

TEST(SamplerStratification, StratifiedPrefixesAreJitteredGrids) {
  for (const RandomStream& stream : Streams(kStratified)) {
    for (uint32_t dimension : {0u, 2u, 5u}) {
      const std::vector<Cell> points = Points2D(stream, 1u << kMaxLog, dimension);
      for (int m = 0; m <= kMaxLog; ++m) {
        const std::vector<Cell> prefix(points.begin(), points.begin() + (1u << m));
        EXPECT_TRUE(SquareStrata(prefix, m)) << "2^" << m << ", dimension " << dimension;
      }
    }
  }
}

TEST(SamplerStratification, StratifiedOddPrefixesSplitAlongBothAxesOverLevels) {
  // The axis that the first 2 4^j samples split is chosen per level: over levels and streams
  // both occur.
  int along_x = 0, along_y = 0;
  for (const RandomStream& stream : Streams(kStratified)) {
    const std::vector<Cell> points = Points2D(stream, 1u << kMaxLog, 0);
    for (int m = 1; m <= kMaxLog; m += 2) {
      const std::vector<Cell> prefix(points.begin(), points.begin() + (1u << m));
      along_x += OnePerBox(prefix, m / 2 + 1, m / 2);
      along_y += OnePerBox(prefix, m / 2, m / 2 + 1);
    }
  }
  EXPECT_GT(along_x, 10);
  EXPECT_GT(along_y, 10);
}

TEST(SamplerStratification, StratifiedIsNotANet) {
  // Only square (and 2:1) strata: 16 samples put 4 in each column of a 4 x 4 grid, and those
  // 4 fall in distinct sixteenths of it with probability 4!/4^4, so the 16 strips of width
  // 1/16 are not each hit once.
  int nets = 0;
  for (const RandomStream& stream : Streams(kStratified))
    nets += ElementaryIntervals(Points2D(stream, 16, 0), 4);
  EXPECT_EQ(nets, 0);
}

TEST(SamplerStratification, SobolPrefixesAreNets) {
  // Dimensions 0-1 (film, light, lobe) are a (0, 2)-sequence: every elementary interval.
  // Dimensions 2-3 (the lens) are a (t, m, 2)-net with t up to 2 for m <= 12 (t = 2 at 8
  // points: only the quarters hold their share), as the Joe-Kuo numbers make them.
  for (const RandomStream& stream : Streams(kSobol)) {
    const std::vector<Cell> film = Points2D(stream.WithDimensions(0), 1u << kMaxLog, 0);
    const std::vector<Cell> lens = Points2D(stream.WithDimensions(2), 1u << kMaxLog, 0);
    for (int m = 0; m <= kMaxLog; ++m) {
      const std::vector<Cell> prefix(film.begin(), film.begin() + (1u << m));
      const std::vector<Cell> lens_prefix(lens.begin(), lens.begin() + (1u << m));
      EXPECT_TRUE(ElementaryIntervals(prefix, m)) << "2^" << m;
      EXPECT_TRUE(SquareStrata(prefix, m)) << "2^" << m;
      EXPECT_TRUE(ElementaryIntervals(lens_prefix, m, std::min(m, 2))) << "lens, 2^" << m;
    }
    EXPECT_FALSE(ElementaryIntervals({lens.begin(), lens.begin() + 8}, 3, 1));
  }
}

TEST(SamplerStratification, IndependentPrefixesAreNotStratified) {
  // 2^m independent points fill 2^m cells one each with probability (2^m)!/(2^m)^(2^m):
  // 1e-6 at 16 points. The checks above can fail.
  for (const RandomStream& stream : Streams(kIndependent)) {
    const std::vector<Cell> points = Points2D(stream, 1u << kMaxLog, 0);
    for (int m = 4; m <= kMaxLog; ++m) {
      const std::vector<Cell> prefix(points.begin(), points.begin() + (1u << m));
      EXPECT_FALSE(SquareStrata(prefix, m)) << "2^" << m;
      EXPECT_FALSE(Strata1D(stream, m, 0)) << "2^" << m;
    }
  }
}

TEST(SamplerStratification, OneDimensionalPrefixesAreStratified) {
  // The time domain (dimension 4 of a pixel's stream) and other 1D domains; Sobol in its
  // tabulated dimensions (the lens stream starts at 2).
  for (SampleSequence sequence : {kStratified, kSobol}) {
    for (const RandomStream& stream : Streams(sequence)) {
      for (uint32_t dimension = 0; dimension < 14; ++dimension)
        for (int m = 0; m <= kMaxLog; ++m)
          EXPECT_TRUE(Strata1D(stream, m, dimension))
              << static_cast<int>(sequence) << ": 2^" << m << ", dimension " << dimension;
    }
  }
}

// Chi-square of points in [0, 1)^2 against an 8 x 8 grid.
double ChiSquare64(const std::vector<Vec2>& points) {
  std::vector<double> bins(64, 0.0);
  for (Vec2 p : points)
    bins[std::min(7, static_cast<int>(p.x * 8)) * 8 + std::min(7, static_cast<int>(p.y * 8))] += 1;
  const double expected = static_cast<double>(points.size()) / 64;
  double chi2 = 0;
  for (double b : bins) chi2 += (b - expected) * (b - expected) / expected;
  return chi2;
}

TEST(SamplerStratification, EachStratifiedSampleIsUniformOverStreams) {
  // Sample k of many streams, in 2D and 1D: uniform. 63 degrees of freedom: P(chi2 > 110) is
  // about 2e-4. Indices past 2^16 take their low bits from the jitter alone.
  for (uint32_t index : {0u, 1u, 2u, 7u, 1000u, 65535u, 70000u}) {
    std::vector<Vec2> plane, line;
    for (uint64_t key = 0; key < 20000; ++key) {
      const RandomStream stream(key, kStratified);
      plane.push_back(stream.Uniform2D(index, 2));
      line.push_back({stream.Uniform(index, 4), stream.Uniform(index, 6)});
    }
    EXPECT_LT(ChiSquare64(plane), 110) << index;
    EXPECT_LT(ChiSquare64(line), 110) << index;
  }
}

TEST(SamplerStratification, StratifiedValuesAreInTheUnitInterval) {
  for (const RandomStream& stream : Streams(kStratified)) {
    for (uint64_t k : {0ull, 1ull, 4095ull, 65535ull, 0xffffffffull}) {
      const Vec2 u = stream.Uniform2D(k);
      EXPECT_GE(u.x, 0.0f);
      EXPECT_LT(u.x, 1.0f);
      EXPECT_GE(u.y, 0.0f);
      EXPECT_LT(u.y, 1.0f);
      EXPECT_LT(stream.Uniform(k), 1.0f);
    }
  }
}

}  // namespace
}  // namespace adaptrace
