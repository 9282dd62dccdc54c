#include <adaptrace/lights.h>

#include <array>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace adaptrace {

namespace {

// Sutherland-Hodgman clip of a polygon (points relative to the shading point) to the
// half-space n . x >= 0. A quad clipped by one plane has at most 5 vertices.
int ClipToHemisphere(const std::array<Vec3, 4>& in, const Vec3& n, std::array<Vec3, 5>& out) {
  int count = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % 4];
    const float da = Dot(a, n), db = Dot(b, n);
    if (da >= 0) out[count++] = a;
    if ((da >= 0) != (db >= 0)) out[count++] = a + (b - a) * (da / (da - db));
  }
  return count;
}

// atan2(y, x) for y >= 0 within 1e-5 rad: the Abramowitz & Stegun 4.4.49 polynomial on
// [0, 1] folded to the half plane. libm's atan2f was a third of the shading time.
float FastAtan2NonNegativeY(float y, float x) {
  const float ax = std::abs(x);
  const float ratio = std::min(ax, y) / std::max(ax, y);
  const float r2 = ratio * ratio;
  float angle =
      ratio *
      (0.9998660f + r2 * (-0.3302995f + r2 * (0.1801410f + r2 * (-0.0851330f + r2 * 0.0208351f))));
  if (y > ax) angle = 0.5f * kPi - angle;
  return x < 0 ? kPi - angle : angle;
}

// Lambert's polygon formula over vertices given relative to the shading point.
template <size_t N>
float PolygonFormFactorSum(const std::array<Vec3, N>& vertices, int count, const Vec3& n) {
  std::array<Vec3, N> unit;
  for (int i = 0; i < count; ++i) unit[i] = Normalize(vertices[i]);
  float sum = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3& a = unit[i];
    const Vec3& b = unit[i + 1 < count ? i + 1 : 0];
    const Vec3 c = Cross(a, b);
    const float sin_angle = Length(c);
    if (sin_angle < 1e-12f) continue;
    sum += FastAtan2NonNegativeY(sin_angle, Dot(a, b)) * Dot(n, c) / sin_angle;
  }
  return sum;
}

#if defined(__SSE2__)
// 1/sqrt(a) and 1/a to ~23 bits: the hardware estimate refined by one Newton step, much
// shorter latency than a square root followed by a division.
inline __m128 ReciprocalSqrt(__m128 a) {
  const __m128 r = _mm_rsqrt_ps(a);
  return _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0.5f), r),
                    _mm_sub_ps(_mm_set1_ps(3.0f), _mm_mul_ps(_mm_mul_ps(a, r), r)));
}
inline __m128 Reciprocal(__m128 a) {
  const __m128 r = _mm_rcp_ps(a);
  return _mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(2.0f), _mm_mul_ps(a, r)));
}

// The same for exactly four vertices with one edge per SSE lane: this runs once per
// shading point and quad light, and scalar square roots and divisions dominated shading.
// atan2(|a x b|, a . b) is the angle between a and b whatever their lengths, and
// (a x b) / |a x b| the unit normal of their plane, so the vertices need no normalising.
// Returns false (and leaves `sum`) for a vertex nearer than 1e-4 or farther than 1e8,
// where |a|^2 |b|^2 sin^2 would underflow or overflow a float.
bool QuadFormFactorSum(__m128 x, __m128 y, __m128 z, const Vec3& n, float* sum) {
  const __m128 length2 =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z));
  const __m128 in_range = _mm_and_ps(_mm_cmplt_ps(length2, _mm_set1_ps(1e16f)),
                                     _mm_cmpgt_ps(length2, _mm_set1_ps(1e-8f)));
  if (_mm_movemask_ps(in_range) != 0xf) return false;
  // The next vertex of each edge: lanes rotated by one.
  const __m128 xn = _mm_shuffle_ps(x, x, _MM_SHUFFLE(0, 3, 2, 1));
  const __m128 yn = _mm_shuffle_ps(y, y, _MM_SHUFFLE(0, 3, 2, 1));
  const __m128 zn = _mm_shuffle_ps(z, z, _MM_SHUFFLE(0, 3, 2, 1));
  const __m128 cx = _mm_sub_ps(_mm_mul_ps(y, zn), _mm_mul_ps(z, yn));
  const __m128 cy = _mm_sub_ps(_mm_mul_ps(z, xn), _mm_mul_ps(x, zn));
  const __m128 cz = _mm_sub_ps(_mm_mul_ps(x, yn), _mm_mul_ps(y, xn));
  const __m128 cross2 =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(cx, cx), _mm_mul_ps(cy, cy)), _mm_mul_ps(cz, cz));
  // Skip degenerate edges (sin^2 of their angle below 1e-24), relative to |a|^2 |b|^2.
  const __m128 scale2 =
      _mm_mul_ps(length2, _mm_shuffle_ps(length2, length2, _MM_SHUFFLE(0, 3, 2, 1)));
  const __m128 valid = _mm_cmpgt_ps(cross2, _mm_mul_ps(scale2, _mm_set1_ps(1e-24f)));
  const __m128 inv_cross = ReciprocalSqrt(_mm_max_ps(cross2, _mm_set1_ps(1e-37f)));
  const __m128 sin_scaled = _mm_mul_ps(cross2, inv_cross);  // |a||b| sin
  const __m128 cos_scaled =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, xn), _mm_mul_ps(y, yn)), _mm_mul_ps(z, zn));
  // atan2(sin, cos) as in FastAtan2NonNegativeY, with selects instead of branches.
  const __m128 abs_cos = _mm_andnot_ps(_mm_set1_ps(-0.0f), cos_scaled);
  const __m128 ratio =
      _mm_mul_ps(_mm_min_ps(abs_cos, sin_scaled),
                 Reciprocal(_mm_max_ps(_mm_max_ps(abs_cos, sin_scaled), _mm_set1_ps(1e-37f))));
  const __m128 r2 = _mm_mul_ps(ratio, ratio);
  __m128 poly = _mm_add_ps(_mm_set1_ps(-0.0851330f), _mm_mul_ps(r2, _mm_set1_ps(0.0208351f)));
  poly = _mm_add_ps(_mm_set1_ps(0.1801410f), _mm_mul_ps(r2, poly));
  poly = _mm_add_ps(_mm_set1_ps(-0.3302995f), _mm_mul_ps(r2, poly));
  poly = _mm_add_ps(_mm_set1_ps(0.9998660f), _mm_mul_ps(r2, poly));
  __m128 angle = _mm_mul_ps(ratio, poly);
  const auto select = [](__m128 mask, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
  };
  angle =
      select(_mm_cmpgt_ps(sin_scaled, abs_cos), _mm_sub_ps(_mm_set1_ps(0.5f * kPi), angle), angle);
  angle = select(_mm_cmplt_ps(cos_scaled, _mm_setzero_ps()), _mm_sub_ps(_mm_set1_ps(kPi), angle),
                 angle);
  const __m128 projected =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(cx, _mm_set1_ps(n.x)), _mm_mul_ps(cy, _mm_set1_ps(n.y))),
                 _mm_mul_ps(cz, _mm_set1_ps(n.z)));
  const __m128 term = _mm_and_ps(valid, _mm_mul_ps(_mm_mul_ps(angle, projected), inv_cross));
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, term);
  *sum = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  return true;
}
#endif

}  // namespace

QuadLightCorners::QuadLightCorners(const QuadLight& light)
    : normal(Cross(light.edge_u, light.edge_v)),
      unit_normal(light.Normal()),
      area(light.Area()),
      radiance(light.radiance) {
  const Vec3 corners[4] = {light.corner, light.corner + light.edge_u,
                           light.corner + light.edge_u + light.edge_v, light.corner + light.edge_v};
  for (int i = 0; i < 4; ++i) x[i] = corners[i].x, y[i] = corners[i].y, z[i] = corners[i].z;
}

bool QuadLightReaches(const QuadLightCorners& light, const Vec3& p, const Vec3& n) {
  if (Dot(p - light.corner(0), light.normal) <= 0) return false;
  bool above = false;
  for (int i = 0; i < 4; ++i) above |= Dot(light.corner(i) - p, n) > 0;
  return above;
}

bool QuadLightReaches(const QuadLight& light, const Vec3& p, const Vec3& n) {
  return QuadLightReaches(QuadLightCorners(light), p, n);
}

Vec3 QuadLightCentreAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n) {
  const std::array<Vec3, 4> corners = {light.corner - p, light.corner + light.edge_u - p,
                                       light.corner + light.edge_u + light.edge_v - p,
                                       light.corner + light.edge_v - p};
  std::array<Vec3, 5> clipped;
  const int count = ClipToHemisphere(corners, n, clipped);
  if (count == 0) return light.Centre();
  Vec3 sum(0.0f);
  for (int i = 0; i < count; ++i) sum += clipped[i];
  return p + sum / static_cast<float>(count);
}

Rgb QuadLightIrradiance(const QuadLightCorners& light, const Vec3& p, const Vec3& n) {
  // The light emits only from its front (towards edge_u x edge_v).
  if (Dot(p - light.corner(0), light.normal) <= 0) return Rgb(0.0f);
  // Lambert: E = L/2 * sum over edges of angle(v_i, v_i+1) * n . unit(v_i x v_i+1), over
  // the part of the light above the horizon (usually all of it: no clipping needed).
  float sum;
#if defined(__SSE2__)
  const __m128 x = _mm_sub_ps(_mm_load_ps(light.x.data()), _mm_set1_ps(p.x));
  const __m128 y = _mm_sub_ps(_mm_load_ps(light.y.data()), _mm_set1_ps(p.y));
  const __m128 z = _mm_sub_ps(_mm_load_ps(light.z.data()), _mm_set1_ps(p.z));
  // n . corner per lane, summed in Dot's order.
  const __m128 height =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(n.x)), _mm_mul_ps(y, _mm_set1_ps(n.y))),
                 _mm_mul_ps(z, _mm_set1_ps(n.z)));
  const bool all_above = _mm_movemask_ps(_mm_cmpge_ps(height, _mm_setzero_ps())) == 0xf;
  if (all_above && QuadFormFactorSum(x, y, z, n, &sum))
    return light.radiance * (0.5f * std::abs(sum));
#endif
  const std::array<Vec3, 4> corners = {light.corner(0) - p, light.corner(1) - p,
                                       light.corner(2) - p, light.corner(3) - p};
  if (Dot(corners[0], n) >= 0 && Dot(corners[1], n) >= 0 && Dot(corners[2], n) >= 0 &&
      Dot(corners[3], n) >= 0) {
    sum = PolygonFormFactorSum(corners, 4, n);
  } else {
    std::array<Vec3, 5> clipped;
    const int count = ClipToHemisphere(corners, n, clipped);
    if (count < 3) return Rgb(0.0f);
    sum = PolygonFormFactorSum(clipped, count, n);
  }
  // The corner order winds clockwise seen from the lit side, which makes the sum negative.
  return light.radiance * (0.5f * std::abs(sum));
}

Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  return QuadLightIrradiance(QuadLightCorners(light), p, n);
}

}  // namespace adaptrace
