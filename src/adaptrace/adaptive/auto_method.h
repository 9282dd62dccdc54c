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
#include <concepts>

namespace adaptrace {

struct AutoSettings {
  int min_samples = 16;    // forced minimum (the schedule rounds it up to a power of two)
  int max_samples = 256;   // --X-rays
  float target_error = 0;  // relMSE of the point's mean to reach
  int gated_samples = 64;  // the floor of a point whose gate is open
};

template <class D>
concept AutoDomain = requires(D& d, const D& c, BlockedMean& mean, int i) {
  d.DrawInto(i, i, mean);
  { c.Gated() } -> std::convertible_to<bool>;
};

// The estimated relMSE of a mean of samples; 0 with fewer than 2 samples (nothing to say).
inline float EstimatedRelativeError(const BlockedMean& mean) {
  if (mean.count() < 2) return 0;
  return RelativeSquaredError(mean.VarianceOfMean(), mean.Mean());
}

// One point's samples and the decision on them, kept between checks.
class AutoPoint {
 public:
  // Draws the schedule's first count.
  template <AutoDomain Domain>
  void Start(Domain& domain, const StoppingSchedule& schedule) {
    DrawTo(domain, schedule.first());
  }
  // Doubles the count (capped at the schedule's maximum).
  template <AutoDomain Domain>
  void Continue(Domain& domain, const StoppingSchedule& schedule) {
    DrawTo(domain, schedule.Next(mean_.count()));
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
    error_ = EstimatedRelativeError(mean_);
  }

  BlockedMean mean_;
  float error_ = 0;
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
  point.Start(domain, schedule);
  while (AutoWantsMore(point.count(), point.error(), domain.Gated(), settings))
    point.Continue(domain, schedule);
  return {point.Mean(), point.count(), point.error(), point.count() > schedule.first()};
}

}  // namespace adaptrace
