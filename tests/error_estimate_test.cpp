// The stopping rule's pieces: the schedule's exact counts, and the blocked variance
// estimate: unbiased for independent samples, conservative for Owen-scrambled Sobol ones.

#include <adaptrace/adaptive/error_estimate.h>
#include <adaptrace/samplers/sobol_stream.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace adaptrace {
namespace {

TEST(StoppingSchedule, ChecksAtPowersOfTwoFromTheMinimumToTheMaximum) {
  const StoppingSchedule schedule(12, 200);
  std::vector<int> counts{schedule.first()};
  while (counts.back() < schedule.max()) counts.push_back(schedule.Next(counts.back()));
  EXPECT_EQ(counts, (std::vector<int>{16, 32, 64, 128, 200}));
  EXPECT_EQ(schedule.Next(200), 200);
  EXPECT_EQ(StoppingSchedule(16, 8).first(), 8);  // the maximum wins
  EXPECT_EQ(StoppingSchedule(0, 8).first(), 1);
}

// Samples 0 .. n-1 of `value(k)` through BlockedMean, doubling from `first`.
template <class Value>
BlockedMean Accumulate(int first, int n, Value&& value) {
  BlockedMean mean;
  int k = 0;
  for (int target = first; target <= n; target *= 2) {
    mean.Grow(target);
    for (; k < target; ++k) mean.Add(value(k));
  }
  return mean;
}

TEST(BlockedMean, MeanIsTheMeanOfAllSamples) {
  const BlockedMean mean = Accumulate(4, 64, [](int k) { return Rgb(static_cast<float>(k)); });
  EXPECT_EQ(mean.count(), 64);
  EXPECT_FLOAT_EQ(mean.Mean().x, 31.5f);
}

TEST(BlockedMean, VarianceEstimateIsUnbiasedForIndependentSamples) {
  // Uniform samples in [0, 1): the variance of a mean of n is 1 / (12 n). The average of the
  // estimate over 4000 points, against it, within 4 standard errors of that average.
  for (int n : {8, 16, 64, 256}) {
    constexpr int kPoints = 4000;
    double sum = 0, squares = 0;
    for (int p = 0; p < kPoints; ++p) {
      const RandomStream random(static_cast<uint64_t>(p) * 7919 + n);
      const BlockedMean mean =
          Accumulate(8, n, [&](int k) { return Rgb(random.Uniform(static_cast<uint64_t>(k))); });
      const double v = mean.VarianceOfMean().x;
      sum += v, squares += v * v;
    }
    const double average = sum / kPoints;
    const double error = std::sqrt((squares / kPoints - average * average) / kPoints);
    EXPECT_NEAR(average, 1.0 / (12.0 * n), 4 * error) << n << " samples";
  }
}

TEST(BlockedMean, VarianceEstimateIsConservativeForSobolSamples) {
  // An edge over the unit square sampled by scrambled Sobol points: the estimate, averaged
  // over points, is at least the true mean squared error of the estimate (measured: 4 to 6
  // times it, from 256 down to 16 samples: the price of stopping safely).
  for (int n : {16, 64, 256}) {
    constexpr int kPoints = 2000;
    double estimated = 0, actual = 0;
    for (int p = 0; p < kPoints; ++p) {
      const SobolStream sobol(static_cast<uint64_t>(p) + 1);
      const BlockedMean mean = Accumulate(16, n, [&](int k) {
        const Vec2 u = sobol.Get2D(static_cast<uint32_t>(k));
        return Rgb(u.x + 0.7f * u.y < 0.8f ? 1.0f : 0.0f);
      });
      estimated += mean.VarianceOfMean().x;
      const double exact = 0.45;  // the integral of 0.8 - 0.7 y over y in [0, 1]
      const double e = mean.Mean().x - exact;
      actual += e * e;
    }
    EXPECT_GE(estimated, actual) << n << " samples";
  }
}

TEST(RelativeSquaredError, MatchesTheRelMseOfTheReports) {
  // relMSE = mean over channels of (x - r)^2 / (r^2 + 0.01).
  EXPECT_FLOAT_EQ(RelativeSquaredError({0.01f, 0.04f, 0.0f}, {0.0f, 1.0f, 0.5f}),
                  (0.01f / 0.01f + 0.04f / 1.01f + 0.0f) / 3.0f);
}

}  // namespace
}  // namespace adaptrace
