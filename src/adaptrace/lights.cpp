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

// Lambert's term for four edges a -> b at once, one edge per lane: angle(a, b) times
// n . (a x b) / |a x b|, zero for a degenerate edge. a and b are vertices relative to the
// shading point, a2 and b2 their squared lengths. atan2(|a x b|, a . b) is the angle between
// a and b whatever their lengths, and (a x b) / |a x b| the unit normal of their plane, so
// the vertices need no normalising. One function for both layouts below (edges of one point
// across lanes, or one edge of four points), so they give the same bits.
inline __m128 EdgeTerms(__m128 ax, __m128 ay, __m128 az, __m128 bx, __m128 by, __m128 bz, __m128 a2,
                        __m128 b2, __m128 nx, __m128 ny, __m128 nz) {
  const __m128 cx = _mm_sub_ps(_mm_mul_ps(ay, bz), _mm_mul_ps(az, by));
  const __m128 cy = _mm_sub_ps(_mm_mul_ps(az, bx), _mm_mul_ps(ax, bz));
  const __m128 cz = _mm_sub_ps(_mm_mul_ps(ax, by), _mm_mul_ps(ay, bx));
  const __m128 cross2 =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(cx, cx), _mm_mul_ps(cy, cy)), _mm_mul_ps(cz, cz));
  // Skip degenerate edges (sin^2 of their angle below 1e-24), relative to |a|^2 |b|^2.
  const __m128 valid = _mm_cmpgt_ps(cross2, _mm_mul_ps(_mm_mul_ps(a2, b2), _mm_set1_ps(1e-24f)));
  const __m128 inv_cross = ReciprocalSqrt(_mm_max_ps(cross2, _mm_set1_ps(1e-37f)));
  const __m128 sin_scaled = _mm_mul_ps(cross2, inv_cross);  // |a||b| sin
  const __m128 cos_scaled =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz));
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
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(cx, nx), _mm_mul_ps(cy, ny)), _mm_mul_ps(cz, nz));
  return _mm_and_ps(valid, _mm_mul_ps(_mm_mul_ps(angle, projected), inv_cross));
}

inline __m128 LengthSquared(__m128 x, __m128 y, __m128 z) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z));
}

// Vertices nearer than 1e-4 or farther than 1e8, where |a|^2 |b|^2 sin^2 would underflow or
// overflow a float, are left to the scalar formula.
inline __m128 InRange(__m128 length2) {
  return _mm_and_ps(_mm_cmplt_ps(length2, _mm_set1_ps(1e16f)),
                    _mm_cmpgt_ps(length2, _mm_set1_ps(1e-8f)));
}

// The sum for exactly four vertices with one edge per SSE lane: this runs once per shading
// point and quad light, and scalar square roots and divisions dominated shading. Returns
// false (and leaves `sum`) for a vertex out of range.
bool QuadFormFactorSum(__m128 x, __m128 y, __m128 z, const Vec3& n, float* sum) {
  const __m128 length2 = LengthSquared(x, y, z);
  if (_mm_movemask_ps(InRange(length2)) != 0xf) return false;
  // The next vertex of each edge: lanes rotated by one.
  const auto next = [](__m128 v) { return _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 3, 2, 1)); };
  const __m128 term = EdgeTerms(x, y, z, next(x), next(y), next(z), length2, next(length2),
                                _mm_set1_ps(n.x), _mm_set1_ps(n.y), _mm_set1_ps(n.z));
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, term);
  *sum = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  return true;
}

// n . v per lane, summed in Dot's order.
inline __m128 DotLanes(__m128 x, __m128 y, __m128 z, __m128 nx, __m128 ny, __m128 nz) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, nx), _mm_mul_ps(y, ny)), _mm_mul_ps(z, nz));
}

// QuadLightIrradiance's fast case at four points, one per lane: the light's four vertices
// relative to each point, edge by edge. Returns the mask of lanes it could do (the light in
// front of and wholly above the point, vertices in range); the sums of the others are
// undefined.
int QuadFormFactorSums4(const QuadLightCorners& light, __m128 px, __m128 py, __m128 pz, __m128 nx,
                        __m128 ny, __m128 nz, __m128* sum) {
  __m128 x[4], y[4], z[4], length2[4];
  __m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1));
  for (int c = 0; c < 4; ++c) {
    x[c] = _mm_sub_ps(_mm_set1_ps(light.x[c]), px);
    y[c] = _mm_sub_ps(_mm_set1_ps(light.y[c]), py);
    z[c] = _mm_sub_ps(_mm_set1_ps(light.z[c]), pz);
    length2[c] = LengthSquared(x[c], y[c], z[c]);
    const __m128 height = DotLanes(x[c], y[c], z[c], nx, ny, nz);
    ok = _mm_and_ps(ok, _mm_and_ps(InRange(length2[c]), _mm_cmpge_ps(height, _mm_setzero_ps())));
  }
  __m128 terms[4];
  for (int c = 0; c < 4; ++c) {
    const int d = (c + 1) % 4;
    terms[c] = EdgeTerms(x[c], y[c], z[c], x[d], y[d], z[d], length2[c], length2[d], nx, ny, nz);
  }
  *sum = _mm_add_ps(_mm_add_ps(terms[0], terms[1]), _mm_add_ps(terms[2], terms[3]));
  return _mm_movemask_ps(ok);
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
  const __m128 height = DotLanes(x, y, z, _mm_set1_ps(n.x), _mm_set1_ps(n.y), _mm_set1_ps(n.z));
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

void QuadLightIrradiancePacket(const QuadLightCorners& light, int count, const float* px,
                               const float* py, const float* pz, const float* nx, const float* ny,
                               const float* nz, Rgb* irradiance) {
#if defined(__SSE2__)
  for (int i0 = 0; i0 < count; i0 += 4) {
    // Four lanes from i0; past `count` they repeat the last point (and are not written).
    // Put together in registers: through a stack array, four scalar stores and a vector
    // load stalled on store forwarding.
    const int i1 = std::min(i0 + 1, count - 1), i2 = std::min(i0 + 2, count - 1),
              i3 = std::min(i0 + 3, count - 1);
    const auto load = [&](const float* v) { return _mm_setr_ps(v[i0], v[i1], v[i2], v[i3]); };
    const __m128 x = load(px), y = load(py), z = load(pz);
    const __m128 normal_x = load(nx), normal_y = load(ny), normal_z = load(nz);
    // In front of the light, in Dot(p - corner, normal)'s order.
    const __m128 front =
        DotLanes(_mm_sub_ps(x, _mm_set1_ps(light.x[0])), _mm_sub_ps(y, _mm_set1_ps(light.y[0])),
                 _mm_sub_ps(z, _mm_set1_ps(light.z[0])), _mm_set1_ps(light.normal.x),
                 _mm_set1_ps(light.normal.y), _mm_set1_ps(light.normal.z));
    __m128 sums;
    const int done = QuadFormFactorSums4(light, x, y, z, normal_x, normal_y, normal_z, &sums) &
                     _mm_movemask_ps(_mm_cmpgt_ps(front, _mm_setzero_ps()));
    alignas(16) float lanes[4];
    _mm_store_ps(lanes, sums);
    for (int k = 0; k < 4 && i0 + k < count; ++k) {
      const int i = i0 + k;
      irradiance[i] = done & (1 << k) ? light.radiance * (0.5f * std::abs(lanes[k]))
                                      : QuadLightIrradiance(light, Vec3(px[i], py[i], pz[i]),
                                                            Vec3(nx[i], ny[i], nz[i]));
    }
  }
#else
  for (int i = 0; i < count; ++i)
    irradiance[i] =
        QuadLightIrradiance(light, Vec3(px[i], py[i], pz[i]), Vec3(nx[i], ny[i], nz[i]));
#endif
}

Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  return QuadLightIrradiance(QuadLightCorners(light), p, n);
}

}  // namespace adaptrace
