#pragma once
// The refinement rules and tests that the paper's adaptive methods share, independent of
// what is being sampled (pixel, light, lobe, shutter). Each method is a test plus a rule:
//
//   full N             FUM, FPM, adaptive motion: the test decides, then N samples
//   doubling           TUM, TPM, adaptive glossy: 4, 8, 16, ... until the mean moves < eps
//   quadrant recursion SQM (sqm.h): split the quadrants that differ from their mean by > eps
//
// Colours are compared by ColourDifference: the largest per-channel absolute difference in
// linear RGB.

#include <adaptrace/util/vecmath.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace adaptrace {

inline float ColourDifference(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

// Whether any of `colours` differs from their mean by more than eps (adaptive glossy, and
// SQM per node).
template <size_t N>
bool AnyDiffersFromMean(const std::array<Rgb, N>& colours, float eps) {
  Rgb mean(0.0f);
  for (const Rgb& c : colours) mean += c;
  mean /= static_cast<float>(N);
  for (const Rgb& c : colours)
    if (ColourDifference(c, mean) > eps) return true;
  return false;
}

// Whether any two of `colours` differ by more than eps (adaptive motion's test).
template <size_t N>
bool AnyPairDiffers(const std::array<Rgb, N>& colours, float eps) {
  for (size_t i = 0; i < N; ++i)
    for (size_t k = i + 1; k < N; ++k)
      if (ColourDifference(colours[i], colours[k]) > eps) return true;
  return false;
}

// Doubling refinement. `count` samples are already drawn and `mean()` is their estimate;
// `draw(begin, end)` draws samples [begin, end). Doubles the count until the estimate moves
// by less than eps from the previous one, or `max` samples are reached. Returns the count.
template <class Draw, class Mean>
int RefineByDoubling(int count, int max, float eps, Draw&& draw, Mean&& mean) {
  auto previous = mean();
  while (count < max) {
    const int next = std::min(2 * count, max);
    draw(count, next);
    count = next;
    const auto current = mean();
    if (ColourDifference(current, previous) < eps) break;
    previous = current;
  }
  return count;
}

// RefineByDoubling over a sequence domain (domain.h).
template <class Domain>
int RefineByDoubling(Domain& domain, int count, int max, float eps) {
  return RefineByDoubling(
      count, max, eps, [&](int begin, int end) { domain.Draw(begin, end); },
      [&] { return domain.Estimate(); });
}

}  // namespace adaptrace
