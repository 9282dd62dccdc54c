// Decorrelation of nested and padded domains under every sampler: the light sample of the
// shading point that camera sample j reaches is not correlated with camera sample j's film
// position, lens or time, and the domains of one pixel (film 0-1, lens 2-3, time 4) are not
// correlated with each other. Each correlation is over many pixels, one pair per pixel, so the
// pairs are independent and a correlation of 0 has standard error 1/sqrt(pixels).

#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace adaptrace {
namespace {

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= static_cast<double>(a.size()), mb /= static_cast<double>(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

constexpr int kPixels = 40000;
// 5 standard errors: each check is a false alarm with odds 6e-7, the 900 or so below together
// about 5e-4 (and the seeds are fixed, so a pass is repeatable).
const double kBound = 5.0 / std::sqrt(static_cast<double>(kPixels));

class SamplerDecorrelation : public ::testing::TestWithParam<SampleSequence> {};

// Coordinate c (0 x, 1 y) of a 2D sample.
double Coordinate(Vec2 v, int c) { return c == 0 ? v.x : v.y; }

TEST_P(SamplerDecorrelation, NestedDomainsAreUncorrelatedWithTheirParents) {
  // Camera sample j of a pixel (film, lens, time), then the light samples k of the shading
  // point its path reaches and the lobe samples of a glossy point there, as the renderer
  // derives their streams (render/sample_streams.h).
  for (uint32_t j : {0u, 1u, 5u, 16u}) {
    for (uint32_t k : {0u, j, 3u}) {
      std::vector<double> film[2], lens[2], time, light[2], lobe[2];
      for (int p = 0; p < kPixels; ++p) {
        const RandomStream pixel = PixelStream(5, p % 200, p / 200, GetParam());
        const Vec2 f = pixel.Child(streams::kFilm).Uniform2D(j);
        const Vec2 l = pixel.Child(streams::kLens).WithDimensions(2).Uniform2D(j);
        time.push_back(pixel.Child(streams::kTime).WithDimensions(4).Uniform(j));
        const RandomStream path = pixel.Child(streams::kPath + j);
        const Vec2 s = path.Child(streams::kShadow + 0).Uniform2D(k);
        const Vec2 g = path.Child(streams::kGlossy).Uniform2D(k);
        for (int c = 0; c < 2; ++c) {
          film[c].push_back(Coordinate(f, c)), lens[c].push_back(Coordinate(l, c));
          light[c].push_back(Coordinate(s, c)), lobe[c].push_back(Coordinate(g, c));
        }
      }
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          const std::string where = "j " + std::to_string(j) + ", k " + std::to_string(k) +
                                    ", coordinates " + std::to_string(a) + std::to_string(b);
          EXPECT_LT(std::abs(Correlation(film[a], light[b])), kBound) << "film-light " << where;
          EXPECT_LT(std::abs(Correlation(lens[a], light[b])), kBound) << "lens-light " << where;
          EXPECT_LT(std::abs(Correlation(film[a], lobe[b])), kBound) << "film-lobe " << where;
          EXPECT_LT(std::abs(Correlation(light[a], lobe[b])), kBound) << "light-lobe " << where;
        }
        EXPECT_LT(std::abs(Correlation(time, light[a])), kBound) << "time-light " << j;
      }
    }
  }
}

TEST_P(SamplerDecorrelation, PaddedDomainsOfOneStreamAreUncorrelated) {
  // One stream's 2D domains 0-1, 2-3, 6-7 and its 1D domain 4, sample j of each.
  for (uint32_t j : {0u, 1u, 2u, 3u, 10u, 100u}) {
    std::vector<double> d0[2], d2[2], d6[2], d4;
    for (int p = 0; p < kPixels; ++p) {
      const RandomStream stream = PixelStream(8, p, 0, GetParam()).Child(streams::kFilm);
      const Vec2 a = stream.Uniform2D(j, 0), b = stream.Uniform2D(j, 2), c = stream.Uniform2D(j, 6);
      d4.push_back(stream.Uniform(j, 4));
      for (int i = 0; i < 2; ++i)
        d0[i].push_back(Coordinate(a, i)), d2[i].push_back(Coordinate(b, i)),
            d6[i].push_back(Coordinate(c, i));
    }
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        EXPECT_LT(std::abs(Correlation(d0[a], d2[b])), kBound) << j << ": 0-1 against 2-3";
        EXPECT_LT(std::abs(Correlation(d0[a], d6[b])), kBound) << j << ": 0-1 against 6-7";
        EXPECT_LT(std::abs(Correlation(d2[a], d6[b])), kBound) << j << ": 2-3 against 6-7";
      }
      EXPECT_LT(std::abs(Correlation(d0[a], d4)), kBound) << j << ": 0-1 against 4";
    }
    EXPECT_LT(std::abs(Correlation(d0[0], d0[1])), kBound) << j << ": x against y";
  }
}

TEST_P(SamplerDecorrelation, NeighbouringPixelsAreUncorrelated) {
  for (uint32_t j : {0u, 7u}) {
    std::vector<double> here, right, below;
    for (int p = 0; p < kPixels; ++p) {
      const int x = p % 200, y = p / 200;
      const auto film = [&](int px, int py) {
        return PixelStream(2, px, py, GetParam()).Child(streams::kFilm).Uniform2D(j).x;
      };
      here.push_back(film(x, y)), right.push_back(film(x + 1, y)), below.push_back(film(x, y + 1));
    }
    EXPECT_LT(std::abs(Correlation(here, right)), kBound) << j;
    EXPECT_LT(std::abs(Correlation(here, below)), kBound) << j;
  }
}

TEST(SamplerDecorrelation, TheBoundDetectsAWeakCorrelation) {
  // A parent's sample mixed one part in ten into its child's: correlation about 0.1, twenty
  // times the bound, so the checks above can fail.
  std::vector<double> parent, child;
  for (int p = 0; p < kPixels; ++p) {
    const RandomStream pixel = PixelStream(5, p, 0, SampleSequence::kStratified);
    parent.push_back(pixel.Uniform2D(0).x);
    child.push_back(0.9 * pixel.Child(1).Uniform2D(0).x + 0.1 * parent.back());
  }
  EXPECT_GT(std::abs(Correlation(parent, child)), 4 * kBound);
}

INSTANTIATE_TEST_SUITE_P(Samplers, SamplerDecorrelation,
                         ::testing::Values(SampleSequence::kIndependent,
                                           SampleSequence::kStratified, SampleSequence::kSobol),
                         [](const auto& info) {
                           switch (info.param) {
                             case SampleSequence::kIndependent:
                               return std::string("independent");
                             case SampleSequence::kStratified:
                               return std::string("stratified");
                             default:
                               return std::string("sobol");
                           }
                         });

}  // namespace
}  // namespace adaptrace
