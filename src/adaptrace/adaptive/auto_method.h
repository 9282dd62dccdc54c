#pragma once
// The `auto` method: statistical stopping, as production renderers sample adaptively,
// rather than the paper's probe tests. A point draws a forced minimum of samples, then its
// count doubles (checks at powers of two: prefixes of the sample sequence, so the result is
// deterministic) until the estimated relMSE of its mean is at most the target, or the
// maximum is reached:
//
//   estimate   BlockedMean (error_estimate.h): the spread of 16 block means gives the
//              variance of the mean; RelativeSquaredError turns it into relMSE against the
//              point's own mean, as report/metrics.h judges a render
//   gates      a point whose samples saw different things (surface_gate.h: another object,
//              material or orientation; a moving object's footprint) has a higher floor,
//              `gated_samples`: gates only ever add samples, never remove them
//   dilation   (pixels only, neighbour_dilation.h) a point also continues while any of its
//              8 neighbours does not meet the target; that needs image-wide passes, so the
//              renderer keeps an AutoPoint per pixel and calls its steps pass by pass
//
// The domain (AutoDomain) draws samples [begin, end) in order into a BlockedMean, and says
// whether its own gate is open (its samples so far disagree about what they hit).

#include <adaptrace/adaptive/error_estimate.h>

#include <algorithm>
#include <cmath>
#include <concepts>

namespace adaptrace {

struct AutoSettings {
  int min_samples = 16;    // forced minimum (the schedule rounds it up to a power of two)
  int max_samples = 256;   // --X-rays
  float target_error = 0;  // relMSE of the point's mean to reach
  int gated_samples = 64;  // the floor of a point whose gate is open
  // How the variance of a mean falls with its count n, as n^-exponent: 1 for independent
  // samples; stratified and Sobol ones converge faster (VarianceExponentOf).
  float variance_exponent = 1;
};

// The variance exponent the samplers reach on the integrands a render has (edges, shadows'
// visibility, glossy lobes): measured slopes of relMSE against N of -1.3 to -1.6 for
// stratified and Sobol samples (docs/benchmarks.md, "Convergence"); 1.5 is their middle.
inline float VarianceExponentOf(bool stratified_samples) {
  return stratified_samples ? 1.5f : 1.0f;
}

template <class D>
concept AutoDomain = requires(D& d, const D& c, BlockedMean& mean, int i) {
  d.DrawInto(i, i, mean);
  { c.Gated() } -> std::convertible_to<bool>;
};

// A domain may put a floor under the estimate: the error its samples cannot show, e.g.
// shadow samples that all agree although nothing proves the rest of the light would. The
// floor decides stopping and is part of the error reported: without it, a pixel whose few
// samples agreed would say it is exact, and the image's estimate (which --target-scope
// image spends its budget by) would miss what such pixels hide.
template <class D>
concept HasErrorFloor = requires(const D& d, int count) {
  { d.ErrorFloor(count) } -> std::convertible_to<float>;
};

// The estimated relMSE of a mean of samples; 0 with fewer than 2 samples (nothing to say).
// The blocks' spread gives the variance of one block's mean; for independent samples the
// whole mean's is that over the number of blocks b, for samples whose variance falls as
// n^-exponent it is that over b^exponent.
inline float EstimatedRelativeError(const BlockedMean& mean, float variance_exponent = 1) {
  if (mean.count() < 2) return 0;
  const float blocks = static_cast<float>(std::min(mean.count(), BlockedMean::kBlocks));
  const float faster = variance_exponent == 1 ? 1.0f : std::pow(blocks, 1 - variance_exponent);
  return RelativeSquaredError(mean.VarianceOfMean() * faster, mean.Mean());
}

// One point's samples and the decision on them, kept between checks.
class AutoPoint {
 public:
  // Draws the schedule's first count; the estimate assumes `variance_exponent`
  // (AutoSettings).
  template <AutoDomain Domain>
  void Start(Domain& domain, const StoppingSchedule& schedule, float variance_exponent = 1) {
    variance_exponent_ = variance_exponent;
    DrawTo(domain, schedule.first());
  }
  // Doubles the count (capped at the schedule's maximum).
  template <AutoDomain Domain>
  void Continue(Domain& domain, const StoppingSchedule& schedule) {
    DrawTo(domain, schedule.Next(mean_.count()));
  }

  // Estimates the error again with the blocks' estimate times `faster` (ConvergenceRatio's
  // measured factor, for the pixel passes, rather than the assumed exponent's).
  void Rescore(float faster) {
    if (mean_.count() >= 2)
      error_ = RelativeSquaredError(mean_.VarianceOfMean() * faster, mean_.Mean());
  }

  int count() const { return mean_.count(); }
  Rgb Mean() const { return mean_.Mean(); }
  float error() const { return error_; }
  const BlockedMean& mean() const { return mean_; }

 private:
  template <AutoDomain Domain>
  void DrawTo(Domain& domain, int target) {
    const int begin = mean_.count();
    if (target <= begin) return;
    mean_.Grow(target);
    domain.DrawInto(begin, target, mean_);
    error_ = EstimatedRelativeError(mean_, variance_exponent_);
  }

  BlockedMean mean_;
  float error_ = 0;
  float variance_exponent_ = 1;
};

// Whether a point at `count` samples, with estimated error `error`, asks for more on its own
// (before neighbour dilation): below the gated floor while its gate is open, or above the
// target; never beyond the maximum.
inline bool AutoWantsMore(int count, float error, bool gated, const AutoSettings& settings) {
  if (count >= settings.max_samples) return false;
  if (gated && count < settings.gated_samples) return true;
  return error > settings.target_error;
}

struct AutoResult {
  Rgb colour;
  int samples = 0;
  float error = 0;       // the estimated relMSE of the colour
  bool refined = false;  // drew more than the forced minimum
};

// Auto over one point on its own (no neighbours): the nested domains' form.
template <AutoDomain Domain>
AutoResult Auto(Domain& domain, const AutoSettings& settings) {
  const StoppingSchedule schedule(settings.min_samples, settings.max_samples);
  AutoPoint point;
  const auto error = [&] {
    if constexpr (HasErrorFloor<Domain>)
      return std::max(point.error(), static_cast<float>(domain.ErrorFloor(point.count())));
    else
      return point.error();
  };
  point.Start(domain, schedule, settings.variance_exponent);
  while (AutoWantsMore(point.count(), error(), domain.Gated(), settings))
    point.Continue(domain, schedule);
  return {point.Mean(), point.count(), error(), point.count() > schedule.first()};
}

}  // namespace adaptrace
