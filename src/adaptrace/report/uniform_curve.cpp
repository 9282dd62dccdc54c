#include <adaptrace/report/uniform_curve.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

Method CurveMethod(Effect effect) {
  return effect == Effect::kAa ? Method::kStratified : Method::kUniform;
}

std::vector<int> CurveLadder(int max_rays) {
  std::vector<int> ladder;
  for (int n = 1; n < max_rays && n <= kMaxRaysPerPoint / 2; n *= 2) ladder.push_back(n);
  ladder.push_back(std::max(max_rays, 1));
  return ladder;
}

RenderSettings CurveSettings(const RenderSettings& base, Effect effect, int rays) {
  RenderSettings settings = base;
  settings[effect].method = CurveMethod(effect);
  settings[effect].rays = rays;
  return settings;
}

namespace {

struct LogPoint {
  double error, seconds, rays;  // log10 of each
};

// The cost at log error `e` on the line through a and b, at the same fraction of the way
// in log error for time and rays.
EqualError Along(const LogPoint& a, const LogPoint& b, double e, EqualErrorKind kind) {
  const double t = (e - a.error) / (b.error - a.error);
  return {kind, std::pow(10.0, a.seconds + t * (b.seconds - a.seconds)),
          std::pow(10.0, a.rays + t * (b.rays - a.rays))};
}

}  // namespace

EqualError EqualErrorCost(const std::vector<CurvePoint>& curve, double rel_mse) {
  if (!(rel_mse > 0) || !std::isfinite(rel_mse)) return {};
  std::vector<LogPoint> points;
  for (const CurvePoint& p : curve)
    if (p.rel_mse > 0 && p.seconds > 0 && p.rays > 0)
      points.push_back({std::log10(p.rel_mse), std::log10(p.seconds), std::log10(p.rays)});
  if (points.size() < 2) return {};
  const double e = std::log10(rel_mse);
  // Above the cheapest point: the curve starts out more accurate than the run.
  if (e >= points.front().error) {
    if (e == points.front().error)
      return {EqualErrorKind::kInterpolated, std::pow(10.0, points.front().seconds),
              std::pow(10.0, points.front().rays)};
    const LogPoint &a = points[0], &b = points[1];
    if (!(b.error < a.error)) return {EqualErrorKind::kBeyond};
    return Along(a, b, e, EqualErrorKind::kExtrapolated);
  }
  // The first segment, in ladder order, that reaches the error.
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const LogPoint &a = points[i], &b = points[i + 1];
    if (a.error >= e && b.error <= e) {
      if (a.error == b.error)
        return {EqualErrorKind::kInterpolated, std::pow(10.0, a.seconds), std::pow(10.0, a.rays)};
      return Along(a, b, e, EqualErrorKind::kInterpolated);
    }
  }
  // Below every point the curve reached.
  const LogPoint &a = points[points.size() - 2], &b = points.back();
  if (!(b.error < a.error)) return {EqualErrorKind::kBeyond};
  return Along(a, b, e, EqualErrorKind::kExtrapolated);
}

std::string EqualErrorKindName(EqualErrorKind kind) {
  switch (kind) {
    case EqualErrorKind::kInterpolated:
      return "interpolated";
    case EqualErrorKind::kExtrapolated:
      return "extrapolated";
    case EqualErrorKind::kBeyond:
      return "beyond the curve";
    case EqualErrorKind::kNone:
      return "";
  }
  return "";
}

}  // namespace adaptrace
