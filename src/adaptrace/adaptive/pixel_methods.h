#pragma once
// FUM and TUM, the paper's pixel methods with the centre test (section 3):
//   test   the centre sample and 4 random ones (samples 0..3 of the uniform pattern); the
//          pixel is flat when the 4 samples' mean differs from the centre by <= eps
//   FUM    full N: a refined pixel draws samples 4..N-1 (the uniform method's N samples)
//   TUM    doubling: 8, 16, ... samples until the mean moves by < eps, or N
// A flat pixel is the mean of its 5 test samples; a refined one the mean of its N (or
// doubled) samples, the centre left out. N <= 4 never refines.

#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/refinement.h>

namespace adaptrace {

struct PixelMethodResult {
  Rgb colour;
  int rays = 0;  // samples traced, the centre included
  bool refined = false;
};

namespace detail {
// The centre test; then `refine(domain)` returns the sample count of a refined pixel.
template <CentreTestDomain Domain, class Refine>
PixelMethodResult CentreTested(Domain& domain, int n, float eps, Refine&& refine) {
  const Rgb centre = domain.ProbeCentre();
  if (n <= 4 || ColourDifference(domain.Estimate(), centre) <= eps)
    return {(centre + domain.Sum()) / 5.0f, 5, false};
  const int drawn = refine(domain);
  return {domain.Estimate(), drawn + 1, true};
}
}  // namespace detail

// The full-N unbiased method (FUM).
template <CentreTestDomain Domain>
PixelMethodResult Fum(Domain& domain, int n, float eps) {
  return detail::CentreTested(domain, n, eps, [n](Domain& d) {
    d.Draw(4, n);
    return n;
  });
}

// The thresholded unbiased method (TUM).
template <CentreTestDomain Domain>
PixelMethodResult Tum(Domain& domain, int n, float eps) {
  return detail::CentreTested(domain, n, eps,
                              [n, eps](Domain& d) { return RefineByDoubling(d, 4, n, eps); });
}

}  // namespace adaptrace
