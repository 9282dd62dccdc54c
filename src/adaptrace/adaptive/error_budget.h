#pragma once
// --target-scope image: the auto methods bring the image's relMSE, the mean of its pixels'
// estimates, to the target, rather than every pixel's own. After a pass these choose which
// pixels sample on: the fewest that, by the estimates' own prediction, bring the mean to the
// target, taken from the largest estimate down (at equal counts the largest estimate gains
// the most per ray). A pixel a certificate made exact (estimate 0) leaves its share of the
// budget to the others, so the image ends at the target instead of far below it.
//
// Both return a threshold: a candidate samples on when its estimate is above it. +inf when
// the mean already meets the target.

#include <cstdint>
#include <span>

namespace adaptrace {

// The pixel `auto` passes. A point's estimate is taken to fall as e (n0/n)^exponent with
// its count n; the allocation that meets the target with the fewest samples gives every
// point the count at which one more sample gains as much as anywhere else, clamped between
// its count and `max_count`. The threshold is that common gain per sample, in units of the
// key e/n: a candidate whose estimate over its count is above it samples on (doubles) this
// pass, one that its optimum lets rest does not. 0 when even every candidate at its maximum
// would not meet the target: every candidate with an estimate above 0 samples on.
float DoublingThreshold(std::span<const float> errors, std::span<const int> counts,
                        std::span<const uint8_t> candidates, double target, float exponent,
                        int max_count);

// Passes that render a pixel again (the nested `auto` effects without a pixel auto method):
// a candidate above the threshold is rendered again with the threshold as its target and
// is predicted to end at `landing` times it (a doubling schedule stops somewhere between
// the target over 2^exponent and the target). When no threshold meets the target, because
// the pixels that are not candidates alone exceed it, the threshold is the target itself.
float RerenderThreshold(std::span<const float> errors, std::span<const uint8_t> candidates,
                        double target, float landing);

}  // namespace adaptrace
