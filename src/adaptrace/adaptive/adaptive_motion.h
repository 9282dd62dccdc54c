#pragma once
// Adaptive motion blur (the paper's section 6):
//   test   one sample at each of 5 shutter times (0, 1/4, 1/2, 3/4, 1), outside the
//          pixel's sample pattern; the pixel is static when no two of them differ by > eps
//   rule   full N: a moving pixel draws the N samples of the pattern (evenly spread times)
// A static pixel is the mean of its 5 test samples, a moving one the mean of its N.

#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/pixel_methods.h>
#include <adaptrace/adaptive/refinement.h>

namespace adaptrace {

inline constexpr std::array<float, 5> kShutterTestTimes = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};

template <ShutterTestDomain Domain>
PixelMethodResult AdaptiveMotion(Domain& domain, int n, float eps) {
  const std::array<Rgb, 5> test = domain.AtTimes(kShutterTestTimes);
  if (!AnyPairDiffers(test, eps))
    return {(test[0] + test[1] + test[2] + test[3] + test[4]) / 5.0f, 5, false};
  domain.Draw(0, n);
  return {domain.Estimate(), 5 + n, true};
}

}  // namespace adaptrace
