#pragma once
// Adaptive glossy reflection (the paper's section 5):
//   test   samples 0..3 of the lobe; the lobe is smooth when none differs from their mean
//          by more than eps
//   rule   doubling: 8, 16, ... samples until the mean moves by < eps, or N
// With N <= 4 the method draws all N samples and never refines.

#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/refinement.h>

namespace adaptrace {

template <LobeTestDomain Domain>
Refinement AdaptiveGlossy(Domain& domain, int n, float eps) {
  if (n <= 4) {
    domain.Draw(0, n);
    return {n, false};
  }
  if (!AnyDiffersFromMean(domain.Probe(), eps)) return {4, false};
  return {RefineByDoubling(domain, 4, n, eps), true};
}

}  // namespace adaptrace
