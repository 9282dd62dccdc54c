#include <adaptrace/adaptive/error_budget.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace adaptrace {

namespace {

constexpr float kNone = std::numeric_limits<float>::infinity();

// The candidates' estimates above 0, largest first.
std::vector<float> CandidatesLargestFirst(std::span<const float> errors,
                                          std::span<const uint8_t> candidates) {
  std::vector<float> c;
  for (size_t i = 0; i < errors.size(); ++i)
    if (candidates[i] && errors[i] > 0) c.push_back(errors[i]);
  std::sort(c.begin(), c.end(), std::greater<>());
  return c;
}

double Sum(std::span<const float> errors) {
  double sum = 0;
  for (float e : errors) sum += e;
  return sum;
}

// Just below `e`, so that "above the threshold" takes `e` (and its ties) in.
float Below(float e) { return std::nextafter(e, 0.0f); }

}  // namespace

float DoublingThreshold(std::span<const float> errors, std::span<const int> counts,
                        std::span<const uint8_t> candidates, double target, float exponent,
                        int max_count) {
  const double total = Sum(errors), budget = target * static_cast<double>(errors.size());
  if (total <= budget) return kNone;
  double fixed = 0, largest_key = 0;  // the error no candidate can lower; the largest e/n
  std::vector<size_t> open;
  for (size_t i = 0; i < errors.size(); ++i) {
    if (candidates[i] && errors[i] > 0 && counts[i] > 0 && counts[i] < max_count) {
      open.push_back(i);
      largest_key = std::max(largest_key, static_cast<double>(errors[i]) / counts[i]);
    } else {
      fixed += errors[i];
    }
  }
  if (open.empty()) return kNone;
  const double a = exponent;
  // The image's error when every open point gets its optimal count at gain per sample g:
  // d/dn e (n0/n)^a = g at n = (a e n0^a / g)^(1 / (a + 1)).
  const auto error_at = [&](double g) {
    double sum = fixed;
    for (size_t i : open) {
      const double e = errors[i], n0 = counts[i];
      const double n = g > 0 ? std::pow(a * e * std::pow(n0, a) / g, 1 / (a + 1)) : max_count;
      sum += e * std::pow(n0 / std::clamp(n, n0, static_cast<double>(max_count)), a);
    }
    return sum;
  };
  if (error_at(0) > budget) return 0.0f;
  // Bisection in log g: at g = a * largest_key no point wants more (the error is the total).
  double high = a * largest_key, low = high * 1e-12;
  while (error_at(low) > budget) low *= 1e-6;  // (reached: at 0 the budget is met)
  for (int step = 0; step < 60; ++step) {
    const double middle = std::sqrt(low * high);
    (error_at(middle) > budget ? high : low) = middle;
  }
  return static_cast<float>(low / a);
}

float RerenderThreshold(std::span<const float> errors, std::span<const uint8_t> candidates,
                        double target, float landing) {
  const double total = Sum(errors), budget = target * static_cast<double>(errors.size());
  if (total <= budget) return kNone;
  const std::vector<float> c = CandidatesLargestFirst(errors, candidates);
  if (c.empty()) return kNone;
  // With the k largest rendered again at threshold t (c[k] <= t < c[k-1]) the sum is
  // rest + k * landing * t: the largest t that meets the budget, for the fewest k.
  double rest = total;
  for (size_t k = 1; k <= c.size(); ++k) {
    rest -= c[k - 1];
    const double t = (budget - rest) / (static_cast<double>(k) * landing);
    const double lower = k < c.size() ? c[k] : 0.0;
    if (t > 0 && t >= lower) return std::min(static_cast<float>(t), Below(c[k - 1]));
  }
  return static_cast<float>(target);
}

}  // namespace adaptrace
