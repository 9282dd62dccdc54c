#pragma once
// FPM and TPM, the paper's soft-shadow methods with the corner test (section 4):
//   test   one ray to each corner of the light above the point's horizon: all seen = fully
//          lit, none seen = umbra, otherwise the penumbra
//   FPM    full N: the penumbra draws the N samples of the uniform pattern
//   TPM    doubling: the penumbra draws 4, then 8, 16, ... until the light's contribution
//          moves by < eps, or N
// Fully lit, the estimate is the domain's AssumeLit(N) (no shadow rays; the uniform
// method's answer wherever no ray of it would be blocked); in the umbra it is zero.

#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/refinement.h>

#include <algorithm>

namespace adaptrace {

enum class PenumbraRegion { kLit, kUmbra, kPenumbra };

struct PenumbraResult {
  PenumbraRegion region = PenumbraRegion::kPenumbra;
  int samples = 0;  // drawn in the penumbra (with shadow rays); 0 elsewhere
  bool refined() const { return region == PenumbraRegion::kPenumbra; }
};

namespace detail {
// The corner test; then `refine(domain)` returns the samples the penumbra draws.
template <CornerTestDomain Domain, class Refine>
PenumbraResult CornerTested(Domain& domain, int n, Refine&& refine) {
  const CornerTest corners = domain.Corners();
  if (corners.tested > 0 && corners.visible == 0) return {PenumbraRegion::kUmbra, 0};
  if (corners.tested > 0 && corners.visible == corners.tested) {
    domain.AssumeLit(n);
    return {PenumbraRegion::kLit, 0};
  }
  return {PenumbraRegion::kPenumbra, refine(domain)};
}
}  // namespace detail

// The full-N penumbra method (FPM).
template <CornerTestDomain Domain>
PenumbraResult Fpm(Domain& domain, int n) {
  return detail::CornerTested(domain, n, [n](Domain& d) {
    d.Draw(0, n);
    return n;
  });
}

// The thresholded penumbra method (TPM).
template <CornerTestDomain Domain>
PenumbraResult Tpm(Domain& domain, int n, float eps) {
  return detail::CornerTested(domain, n, [n, eps](Domain& d) {
    const int first = std::min(4, n);
    d.Draw(0, first);
    return RefineByDoubling(d, first, n, eps);
  });
}

}  // namespace adaptrace
