#pragma once
// The uniform curve of a comparison and the equal-error cost read off it.
//
// `compare` renders the best uniform method of the compared effect (stratified for aa,
// uniform for the others) at a ladder of ray counts 1, 2, 4, ... up to the comparison's
// maximum, and measures each render's time, rays and relMSE against the reference. A run's
// equal-error cost is what the curve needs to reach the run's relMSE: interpolated
// log-log between the two ladder points around it (exact for a power law err = a c^-b);
// for an error below the curve's best point (or above its cheapest), extrapolated along the
// last (first) segment's slope and marked so; when that slope does not fall there is no
// number, the run is "beyond the curve".

#include <adaptrace/scene/render_settings.h>

#include <cstdint>
#include <string>
#include <vector>

namespace adaptrace {

struct CurvePoint {
  int rays_per_point = 0;  // the ladder's N
  double rays = 0;         // all rays shot
  double seconds = 0;      // wall time
  double rel_mse = 0;
  double feature_rel_mse = -1;  // in-feature relMSE (feature_error.h); < 0: no feature
};

struct UniformCurve {
  Effect effect{};
  Method method{};                 // kStratified (aa) or kUniform
  RenderSettings base;             // the curve's settings at its first point
  std::vector<CurvePoint> points;  // in ladder order; empty: no curve was rendered
};

// The method the curve uses for `effect`: stratified for aa, uniform otherwise.
Method CurveMethod(Effect effect);

// 1, 2, 4, ... up to `max_rays` (included when it is not a power of two).
std::vector<int> CurveLadder(int max_rays);

// `base` with `effect` sampled by CurveMethod at `rays` rays per point.
RenderSettings CurveSettings(const RenderSettings& base, Effect effect, int rays);

enum class EqualErrorKind {
  kInterpolated,  // between two ladder points
  kExtrapolated,  // beyond the curve's ends, along its end segment: "~" in the report
  kBeyond,        // beyond the curve's ends where its end segment does not fall: no number
  kNone,          // no curve, fewer than two points with an error, or a run with zero error
};

struct EqualError {
  EqualErrorKind kind = EqualErrorKind::kNone;
  double seconds = 0;  // the curve's time at the error (kInterpolated, kExtrapolated)
  double rays = 0;     // the curve's rays at the error
};

// The cost at which `curve` reaches `rel_mse`. Points with zero error are left out.
EqualError EqualErrorCost(const std::vector<CurvePoint>& curve, double rel_mse);

// "interpolated", "extrapolated", "beyond the curve", "" (kNone).
std::string EqualErrorKindName(EqualErrorKind kind);

}  // namespace adaptrace
