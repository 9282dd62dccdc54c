// The image-wide error budget of --target-scope image (adaptive/error_budget.h): which pixels
// sample on so that the mean of the estimates reaches the target, with the fewest of them.

#include <adaptrace/adaptive/error_budget.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace adaptrace {
namespace {

// The mean DoublingThreshold plans for: every open candidate at its optimal count for the
// gain per sample a * threshold (the formula of error_budget.h, independently written).
double PlannedMean(const std::vector<float>& e, const std::vector<int>& n,
                   const std::vector<uint8_t>& c, float threshold, float a, int max_count) {
  double sum = 0;
  for (size_t i = 0; i < e.size(); ++i) {
    if (!c[i] || e[i] <= 0 || n[i] >= max_count) {
      sum += e[i];
      continue;
    }
    const double g = a * threshold;
    double count = g > 0 ? std::pow(a * e[i] * std::pow(n[i], a) / g, 1 / (a + 1)) : max_count;
    count = std::clamp<double>(count, n[i], max_count);
    sum += e[i] * std::pow(n[i] / count, a);
  }
  return sum / static_cast<double>(e.size());
}

int KeysAbove(const std::vector<float>& e, const std::vector<int>& n, const std::vector<uint8_t>& c,
              float threshold) {
  int k = 0;
  for (size_t i = 0; i < e.size(); ++i) k += c[i] && e[i] / n[i] > threshold;
  return k;
}

double PredictedAfterRerender(const std::vector<float>& e, const std::vector<uint8_t>& c,
                              float threshold, float landing) {
  double sum = 0;
  for (size_t i = 0; i < e.size(); ++i)
    sum += c[i] && e[i] > threshold ? std::min<double>(e[i], landing * threshold) : e[i];
  return sum / static_cast<double>(e.size());
}

int Above(const std::vector<float>& e, const std::vector<uint8_t>& c, float threshold) {
  int n = 0;
  for (size_t i = 0; i < e.size(); ++i) n += c[i] && e[i] > threshold;
  return n;
}

TEST(ErrorBudget, NothingSamplesOnWhenTheMeanMeetsTheTarget) {
  const std::vector<float> e = {0, 0, 3e-4f, 0.9e-4f};  // mean just below 1e-4
  const std::vector<int> n(e.size(), 16);
  const std::vector<uint8_t> c(e.size(), 1);
  EXPECT_TRUE(std::isinf(DoublingThreshold(e, n, c, 1e-4, 1.5f, 1024)));
  EXPECT_TRUE(std::isinf(RerenderThreshold(e, c, 1e-4, 0.6f)));
}

TEST(ErrorBudget, ExactPixelsLeaveTheirShareToTheOthers) {
  // Nine exact pixels and one at 5e-4: the mean, 5e-5, meets a target of 1e-4 although the
  // pixel alone is five times above it (the pixel scope would refine it).
  std::vector<float> e(10, 0.0f);
  e[3] = 5e-4f;
  const std::vector<int> n(e.size(), 16);
  const std::vector<uint8_t> c(e.size(), 1);
  EXPECT_TRUE(std::isinf(DoublingThreshold(e, n, c, 1e-4, 1.5f, 1024)));
  const float t = DoublingThreshold(e, n, c, 2e-5, 1.5f, 1024);
  EXPECT_EQ(KeysAbove(e, n, c, t), 1);
}

// On random estimates and counts, the threshold plans a mean at the target: its optimum,
// with every point at the count where a sample gains as much as anywhere, meets it, and a
// slightly larger threshold (fewer samples) would not.
TEST(ErrorBudget, DoublingPlansTheOptimalAllocation) {
  std::mt19937 random(5);
  std::lognormal_distribution<float> spread(std::log(1e-4f), 2.0f);
  const int counts[] = {16, 32, 64, 128, 256};
  int planned = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<float> e(400);
    std::vector<int> n(e.size());
    std::vector<uint8_t> c(e.size());
    for (size_t i = 0; i < e.size(); ++i) {
      e[i] = random() % 4 == 0 ? 0.0f : spread(random);
      n[i] = counts[random() % 5];
      c[i] = random() % 50 != 0;
    }
    const float a = 1.4f, target = 1e-4f;
    const float t = DoublingThreshold(e, n, c, target, a, 1024);
    if (std::isinf(t) || t == 0) {
      EXPECT_TRUE(std::isinf(t) ? PlannedMean(e, n, c, INFINITY, a, 1024) <= target
                                : PlannedMean(e, n, c, 0, a, 1024) > target);
      continue;
    }
    ++planned;
    EXPECT_LE(PlannedMean(e, n, c, t, a, 1024), target * 1.001) << trial;
    EXPECT_GT(PlannedMean(e, n, c, t * 1.01f, a, 1024), target * 0.999) << trial;
    EXPECT_GT(KeysAbove(e, n, c, t), 0) << trial;
  }
  EXPECT_GT(planned, 25);
}

// Pixels at different counts: the one whose sample gains more (estimate over count) samples
// on first, not the one with the larger estimate.
TEST(ErrorBudget, DoublingRanksByGainPerSample) {
  const std::vector<float> e = {4e-4f, 3e-4f, 0, 0};
  const std::vector<int> n = {256, 16, 16, 16};
  const std::vector<uint8_t> c(e.size(), 1);
  const float t = DoublingThreshold(e, n, c, 1.4e-4, 1.0f, 1024);
  EXPECT_GT(e[1] / n[1], t);
  EXPECT_LT(e[0] / n[0], t);
}

TEST(ErrorBudget, DoublingOutOfReachTakesEveryCandidate) {
  // Even at 1024 samples each, a mean of 1e-9 is out of reach.
  const std::vector<float> e = {1e-3f, 2e-3f, 0};
  const std::vector<int> n(e.size(), 16);
  EXPECT_EQ(DoublingThreshold(e, n, std::vector<uint8_t>(3, 1), 1e-9, 1.5f, 1024), 0.0f);
  EXPECT_TRUE(std::isinf(DoublingThreshold(e, n, std::vector<uint8_t>(3, 0), 1e-9, 1.5f, 1024)));
}

TEST(ErrorBudget, RerenderThresholdIsTheLargestThatMeetsTheTarget) {
  std::mt19937 random(9);
  std::lognormal_distribution<float> spread(std::log(1e-3f), 1.5f);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<float> e(300);
    const std::vector<uint8_t> c(e.size(), 1);
    for (float& x : e) x = random() % 3 == 0 ? 0.0f : spread(random);
    const float target = 2e-4f, landing = 0.6f;
    const float t = RerenderThreshold(e, c, target, landing);
    ASSERT_TRUE(std::isfinite(t)) << trial;
    ASSERT_GT(t, 0) << trial;
    EXPECT_LE(PredictedAfterRerender(e, c, t, landing), target * (1 + 1e-4)) << trial;
    // A threshold 10% larger would not meet it.
    EXPECT_GT(PredictedAfterRerender(e, c, t * 1.1f, landing), target * (1 - 1e-4)) << trial;
    // Rendered again at t, a pixel may end above the pixel scope's target (the budget lets
    // it), and at most as far below as its landing.
    EXPECT_GT(Above(e, c, t), 0);
  }
}

TEST(ErrorBudget, RerenderOutOfReachFallsBackToThePixelTarget) {
  // The one pixel that is not a candidate exceeds the whole budget on its own.
  const std::vector<float> e = {1e-2f, 1e-3f, 1e-3f, 0};
  const std::vector<uint8_t> c = {0, 1, 1, 1};
  EXPECT_FLOAT_EQ(RerenderThreshold(e, c, 1e-4, 0.6f), 1e-4f);
  // No candidate at all: nothing to do.
  EXPECT_TRUE(std::isinf(RerenderThreshold(e, std::vector<uint8_t>(4, 0), 1e-4, 0.6f)));
}

}  // namespace
}  // namespace adaptrace
