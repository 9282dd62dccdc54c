// Convergence rate of every sampler on analytic integrands: relMSE of the N-sample estimate
// against N = 16 .. 4096 (each power of two: the prefixes the doubling methods consume), over
// 256 streams, and its least-squares slope in log-log. Independent samples give slope -1
// exactly in expectation; stratified and Sobol ones fall faster: smooth integrands about
// -2 (jittered grid, 2D) or -3 (Sobol 2D, either in 1D), edges and discs about -1.5 (2D) or
// -2 (1D). Tolerances come from the estimate's own variance: the covariance over streams of
// the squared errors at the different N (they share prefixes) gives the slope's standard
// error by the delta method.

#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

namespace adaptrace {
namespace {

struct Integrand {
  const char* name;
  int dimensions;  // 1: f(t, 0) from a 1D domain; 2: f(x, y) from a 2D domain
  std::function<double(double, double)> f;
  double exact;
};

// The integral of exp(-4 (x - a)^2) over [0, 1].
double GaussianIntegral(double a) {
  return std::sqrt(std::numbers::pi) / 4 * (std::erf(2 * (1 - a)) + std::erf(2 * a));
}

const Integrand kBump{"bump", 2,
                      [](double x, double y) {
                        return std::exp(-4 * ((x - 0.3) * (x - 0.3) + (y - 0.6) * (y - 0.6)));
                      },
                      GaussianIntegral(0.3) * GaussianIntegral(0.6)};
const Integrand kPolynomial{"polynomial", 2,
                            [](double x, double y) { return (1 + x) * (1 + y * y); }, 2.0};
const Integrand kDisc{"disc", 2,
                      [](double x, double y) {
                        return (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) < 0.16 ? 1.0 : 0.0;
                      },
                      0.16 * std::numbers::pi};
// A shadow edge at a slant across the light.
const Integrand kEdge{"edge", 2, [](double x, double y) { return x + 0.3 * y < 0.6 ? 1.0 : 0.0; },
                      0.45};
const Integrand kExp1D{"exp", 1, [](double t, double) { return std::exp(t); }, std::numbers::e - 1};
const Integrand kStep1D{"step", 1, [](double t, double) { return t < 1.0 / 3 ? 1.0 : 0.0; },
                        1.0 / 3};

struct Slope {
  double slope, standard_error;
};

// relMSE against N of `integrand` estimated from samples [0, N) of 256 light streams (a
// shading point's, two levels below its pixel), in the 2D or 1D domain `dimension`.
Slope MeasureSlope(SampleSequence sequence, const Integrand& integrand, uint32_t dimension) {
  constexpr int kStreams = 256, kMinLog = 4, kMaxLog = 12, kCounts = kMaxLog - kMinLog + 1;
  std::vector<std::vector<double>> squared(kStreams, std::vector<double>(kCounts));
  for (int s = 0; s < kStreams; ++s) {
    const RandomStream stream =
        PixelStream(17, s, 3, sequence).Child(streams::kPath + 2).Child(streams::kShadow);
    double sum = 0;
    int next = 0;
    for (uint32_t k = 0; k < (1u << kMaxLog); ++k) {
      if (integrand.dimensions == 2) {
        const Vec2 u = stream.Uniform2D(k, dimension);
        sum += integrand.f(u.x, u.y);
      } else {
        sum += integrand.f(stream.Uniform(k, dimension), 0);
      }
      if (k + 1 == (1u << (kMinLog + next))) {
        const double e = (sum / (k + 1) - integrand.exact) / integrand.exact;
        squared[s][next++] = e * e;
      }
    }
  }
  // relMSE at each N, and the covariance of those means (shared prefixes correlate them).
  std::vector<double> mse(kCounts, 0.0), x(kCounts), y(kCounts);
  for (int i = 0; i < kCounts; ++i) {
    for (int s = 0; s < kStreams; ++s) mse[i] += squared[s][i];
    mse[i] /= kStreams;
    x[i] = (kMinLog + i) * std::log(2.0), y[i] = std::log(mse[i]);
  }
  double mx = 0, my = 0;
  for (int i = 0; i < kCounts; ++i) mx += x[i], my += y[i];
  mx /= kCounts, my /= kCounts;
  double sxx = 0, slope = 0;
  for (int i = 0; i < kCounts; ++i) sxx += (x[i] - mx) * (x[i] - mx);
  std::vector<double> w(kCounts);
  for (int i = 0; i < kCounts; ++i) w[i] = (x[i] - mx) / sxx, slope += w[i] * (y[i] - my);
  // Var(slope) = w' C w with C_ij = Cov(log mse_i, log mse_j) ~ Cov(sq_i, sq_j) / (S mse_i mse_j).
  double variance = 0;
  for (int i = 0; i < kCounts; ++i)
    for (int j = 0; j < kCounts; ++j) {
      double c = 0;
      for (int s = 0; s < kStreams; ++s) c += (squared[s][i] - mse[i]) * (squared[s][j] - mse[j]);
      c /= (kStreams - 1.0) * kStreams * mse[i] * mse[j];
      variance += w[i] * w[j] * c;
    }
  return {slope, std::sqrt(variance)};
}

struct ConvergenceCase {
  SampleSequence sequence;
  const Integrand* integrand;
  uint32_t dimension;
  double steeper_than;  // the slope must be below this by 4 standard errors (0: about -1)
};

std::string CaseName(const ConvergenceCase& c) {
  const char* sampler = c.sequence == SampleSequence::kIndependent  ? "independent"
                        : c.sequence == SampleSequence::kStratified ? "stratified"
                                                                    : "sobol";
  return std::string(sampler) + "_" + c.integrand->name + "_dimension" +
         std::to_string(c.dimension);
}

void PrintTo(const ConvergenceCase& c, std::ostream* out) { *out << CaseName(c); }

class SequenceConvergence : public ::testing::TestWithParam<ConvergenceCase> {};

TEST_P(SequenceConvergence, SlopeOfRelMseAgainstN) {
  const ConvergenceCase& c = GetParam();
  const Slope s = MeasureSlope(c.sequence, *c.integrand, c.dimension);
  RecordProperty("slope", std::to_string(s.slope));
  RecordProperty("standard_error", std::to_string(s.standard_error));
  if (c.steeper_than == 0) {
    EXPECT_NEAR(s.slope, -1.0, 4 * s.standard_error) << "standard error " << s.standard_error;
  } else {
    EXPECT_LT(s.slope + 4 * s.standard_error, c.steeper_than)
        << "slope " << s.slope << ", standard error " << s.standard_error;
  }
}

constexpr SampleSequence kIndependent = SampleSequence::kIndependent;
constexpr SampleSequence kStratified = SampleSequence::kStratified;
constexpr SampleSequence kSobol = SampleSequence::kSobol;

INSTANTIATE_TEST_SUITE_P(
    Integrands, SequenceConvergence,
    ::testing::Values(
        // Independent: -1 whatever the integrand.
        ConvergenceCase{kIndependent, &kBump, 0, 0}, ConvergenceCase{kIndependent, &kDisc, 0, 0},
        ConvergenceCase{kIndependent, &kExp1D, 4, 0}, ConvergenceCase{kIndependent, &kStep1D, 4, 0},
        // Stratified: a jittered grid, N^-2 on smooth 2D integrands, N^-1.5 on edges; 1D
        // N^-3 and N^-2. The lens domain (2-3) as the film's (0-1).
        ConvergenceCase{kStratified, &kBump, 0, -1.8},
        ConvergenceCase{kStratified, &kPolynomial, 0, -1.8},
        ConvergenceCase{kStratified, &kBump, 2, -1.8},
        ConvergenceCase{kStratified, &kDisc, 0, -1.3},
        ConvergenceCase{kStratified, &kEdge, 0, -1.3},
        ConvergenceCase{kStratified, &kDisc, 2, -1.3},
        ConvergenceCase{kStratified, &kExp1D, 4, -2.6},
        ConvergenceCase{kStratified, &kStep1D, 4, -1.8},
        // Sobol: an Owen-scrambled (0, 2)-sequence in dimensions 0-1, N^-3 on smooth
        // integrands; dimensions 2-3 (the lens) are a (t, 2)-sequence with t up to 2, and fall
        // as about N^-2.5 (measured -2.47 +- 0.02).
        ConvergenceCase{kSobol, &kBump, 0, -2.6}, ConvergenceCase{kSobol, &kPolynomial, 0, -2.6},
        ConvergenceCase{kSobol, &kBump, 2, -2.2}, ConvergenceCase{kSobol, &kDisc, 0, -1.3},
        ConvergenceCase{kSobol, &kEdge, 0, -1.3}, ConvergenceCase{kSobol, &kDisc, 2, -1.3},
        ConvergenceCase{kSobol, &kExp1D, 4, -2.6}, ConvergenceCase{kSobol, &kStep1D, 4, -1.8}),
    [](const auto& info) { return CaseName(info.param); });

}  // namespace
}  // namespace adaptrace
