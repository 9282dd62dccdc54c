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
  const double a = exponent, top = max_count;
  // A point's optimal count at gain per sample g is n = c G, with c = (a e n0^a)^(1/(a+1))
  // and G = g^(-1/(a+1)) (d/dn e (n0/n)^a = g there), and its error then e (n0/n)^a =
  // k G^-a with k = e n0^a c^-a; clamped to n0 (error e) and to the maximum.
  struct Open {
    double e, n0, c, k, at_max;
  };
  std::vector<Open> points;
  points.reserve(open.size());
  for (size_t i : open) {
    const double e = errors[i], n0 = counts[i];
    const double c = std::pow(a * e * std::pow(n0, a), 1 / (a + 1));
    points.push_back({e, n0, c, e * std::pow(n0, a) * std::pow(c, -a), e * std::pow(n0 / top, a)});
  }
  const auto error_at = [&](double g) {
    if (!(g > 0)) {
      double sum = fixed;
      for (const Open& p : points) sum += p.at_max;
      return sum;
    }
    const double big_g = std::pow(g, -1 / (a + 1)), fall = std::pow(big_g, -a);
    double sum = fixed;
    for (const Open& p : points) {
      const double n = p.c * big_g;
      sum += n <= p.n0 ? p.e : n >= top ? p.at_max : p.k * fall;
    }
    return sum;
  };
  if (error_at(0) > budget) return 0.0f;
  // Bisection in log g: at g = a * largest_key no point wants more (the error is the total).
  double high = a * largest_key, low = high * 1e-12;
  while (error_at(low) > budget) low *= 1e-6;  // (reached: at 0 the budget is met)
  for (int step = 0; step < 40; ++step) {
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
