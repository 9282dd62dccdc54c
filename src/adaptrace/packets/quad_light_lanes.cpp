// The quad light's closed forms in lanes: the irradiance of four or eight points at once
// (QuadLightIrradiancePacket), and the four edges of one point's light across four lanes
// (QuadFormFactorSumQuick, QuadLightIrradiance's usual case). Each gives the bits the other
// gives: one function, EdgeTerms, computes every edge.
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/lights.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {

#if defined(ADAPTRACE_SIMD_4)
using namespace simd;

// 1/sqrt(a) and 1/a to ~23 bits: the hardware estimate refined by one Newton step, much
// shorter latency than a square root followed by a division.
template <class V>
inline V ReciprocalSqrt(V a) {
  const V r = RsqrtEstimate(a);
  return Mul(Mul(Splat<V>(0.5f), r), Sub(Splat<V>(3.0f), Mul(Mul(a, r), r)));
}
template <class V>
inline V Reciprocal(V a) {
  const V r = RcpEstimate(a);
  return Mul(r, Sub(Splat<V>(2.0f), Mul(a, r)));
}

// Lambert's term for one edge a -> b per lane: angle(a, b) times n . (a x b) / |a x b|, zero
// for a degenerate edge. a and b are vertices relative to the shading point, a2 and b2 their
// squared lengths. atan2(|a x b|, a . b) is the angle between a and b whatever their
// lengths, and (a x b) / |a x b| the unit normal of their plane, so the vertices need no
// normalising. One function for both layouts below (edges of one point across lanes, or one
// edge of four or eight points), so they give the same bits.
template <class V>
inline V EdgeTerms(V ax, V ay, V az, V bx, V by, V bz, V a2, V b2, V nx, V ny, V nz) {
  const V cx = Sub(Mul(ay, bz), Mul(az, by));
  const V cy = Sub(Mul(az, bx), Mul(ax, bz));
  const V cz = Sub(Mul(ax, by), Mul(ay, bx));
  const V cross2 = Add(Add(Mul(cx, cx), Mul(cy, cy)), Mul(cz, cz));
  // Skip degenerate edges (sin^2 of their angle below 1e-24), relative to |a|^2 |b|^2.
  const V valid = Greater(cross2, Mul(Mul(a2, b2), Splat<V>(1e-24f)));
  const V inv_cross = ReciprocalSqrt(Max(cross2, Splat<V>(1e-37f)));
  const V sin_scaled = Mul(cross2, inv_cross);  // |a||b| sin
  const V cos_scaled = Add(Add(Mul(ax, bx), Mul(ay, by)), Mul(az, bz));
  // atan2(sin, cos) as in FastAtan2NonNegativeY, with selects instead of branches.
  const V abs_cos = AndNot(Splat<V>(-0.0f), cos_scaled);
  const V ratio =
      Mul(Min(abs_cos, sin_scaled), Reciprocal(Max(Max(abs_cos, sin_scaled), Splat<V>(1e-37f))));
  const V r2 = Mul(ratio, ratio);
  V poly = Add(Splat<V>(-0.0851330f), Mul(r2, Splat<V>(0.0208351f)));
  poly = Add(Splat<V>(0.1801410f), Mul(r2, poly));
  poly = Add(Splat<V>(-0.3302995f), Mul(r2, poly));
  poly = Add(Splat<V>(0.9998660f), Mul(r2, poly));
  V angle = Mul(ratio, poly);
  const auto select = [](V mask, V a, V b) { return Or(And(mask, a), AndNot(mask, b)); };
  angle = select(Greater(sin_scaled, abs_cos), Sub(Splat<V>(0.5f * kPi), angle), angle);
  angle = select(Less(cos_scaled, Splat<V>(0.0f)), Sub(Splat<V>(kPi), angle), angle);
  const V projected = Add(Add(Mul(cx, nx), Mul(cy, ny)), Mul(cz, nz));
  return And(valid, Mul(Mul(angle, projected), inv_cross));
}

template <class V>
inline V LengthSquared(V x, V y, V z) {
  return Add(Add(Mul(x, x), Mul(y, y)), Mul(z, z));
}

// Vertices nearer than 1e-4 or farther than 1e8, where |a|^2 |b|^2 sin^2 would underflow or
// overflow a float, are left to the scalar formula.
template <class V>
inline V InRange(V length2) {
  return And(Less(length2, Splat<V>(1e16f)), Greater(length2, Splat<V>(1e-8f)));
}

// The sum for exactly four vertices with one edge per lane (once per shading point and quad
// light). Returns false (and leaves `sum`) for a vertex out of range.
bool QuadFormFactorSum(Float4 x, Float4 y, Float4 z, const Vec3& n, float* sum) {
  const Float4 length2 = LengthSquared(x, y, z);
  if (Mask(InRange(length2)) != 0xf) return false;
  // The next vertex of each edge: lanes rotated by one.
  const Float4 term =
      EdgeTerms(x, y, z, RotateLanes(x), RotateLanes(y), RotateLanes(z), length2,
                RotateLanes(length2), Splat<Float4>(n.x), Splat<Float4>(n.y), Splat<Float4>(n.z));
  alignas(16) float lanes[4];
  Store(lanes, term);
  *sum = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  return true;
}

// n . v per lane, summed in Dot's order.
template <class V>
inline V DotLanes(V x, V y, V z, V nx, V ny, V nz) {
  return Add(Add(Mul(x, nx), Mul(y, ny)), Mul(z, nz));
}

// QuadLightIrradiance's fast case at four or eight points, one per lane: the light's four
// vertices relative to each point, edge by edge. Returns the mask of lanes it could do (the
// light in front of and wholly above the point, vertices in range); the sums of the others
// are undefined.
template <class V>
int QuadFormFactorSums(const QuadLightCorners& light, V px, V py, V pz, V nx, V ny, V nz, V* sum) {
  V x[4], y[4], z[4], length2[4];
  V ok = AllTrue<V>();
  for (int c = 0; c < 4; ++c) {
    x[c] = Sub(Splat<V>(light.x[c]), px);
    y[c] = Sub(Splat<V>(light.y[c]), py);
    z[c] = Sub(Splat<V>(light.z[c]), pz);
    length2[c] = LengthSquared(x[c], y[c], z[c]);
    const V height = DotLanes(x[c], y[c], z[c], nx, ny, nz);
    ok = And(ok, And(InRange(length2[c]), GreaterOrEqual(height, Splat<V>(0.0f))));
  }
  V terms[4];
  for (int c = 0; c < 4; ++c) {
    const int d = (c + 1) % 4;
    terms[c] = EdgeTerms(x[c], y[c], z[c], x[d], y[d], z[d], length2[c], length2[d], nx, ny, nz);
  }
  *sum = Add(Add(terms[0], terms[1]), Add(terms[2], terms[3]));
  return Mask(ok);
}

// Lanes [i0, i0 + width) of QuadLightIrradiancePacket; past `count` they repeat the last
// point (and are not written).
template <class V>
void QuadLightIrradianceLanes(const QuadLightCorners& light, int i0, int count, const float* px,
                              const float* py, const float* pz, const float* nx, const float* ny,
                              const float* nz, Rgb* irradiance) {
  constexpr int kWidth = sizeof(V) / sizeof(float);
  int index[kWidth];
  for (int k = 0; k < kWidth; ++k) index[k] = std::min(i0 + k, count - 1);
  const V x = Gather<V>(px, index), y = Gather<V>(py, index), z = Gather<V>(pz, index);
  const V normal_x = Gather<V>(nx, index), normal_y = Gather<V>(ny, index),
          normal_z = Gather<V>(nz, index);
  // In front of the light, in Dot(p - corner, normal)'s order.
  const V front = DotLanes(Sub(x, Splat<V>(light.x[0])), Sub(y, Splat<V>(light.y[0])),
                           Sub(z, Splat<V>(light.z[0])), Splat<V>(light.normal.x),
                           Splat<V>(light.normal.y), Splat<V>(light.normal.z));
  V sums;
  const int done = QuadFormFactorSums(light, x, y, z, normal_x, normal_y, normal_z, &sums) &
                   Mask(Greater(front, Splat<V>(0.0f)));
  alignas(32) float sum_lanes[kWidth];
  Store(sum_lanes, sums);
  for (int k = 0; k < kWidth && i0 + k < count; ++k) {
    const int i = i0 + k;
    irradiance[i] = done & (1 << k) ? light.radiance * (0.5f * std::abs(sum_lanes[k]))
                                    : QuadLightIrradiance(light, Vec3(px[i], py[i], pz[i]),
                                                          Vec3(nx[i], ny[i], nz[i]));
  }
}
#endif

}  // namespace

bool QuadFormFactorSumQuick(const QuadLightCorners& light, const Vec3& p, const Vec3& n,
                            float* sum) {
#if defined(ADAPTRACE_SIMD_4)
  using namespace simd;
  const Float4 x = Sub(Load<Float4>(light.x.data()), Splat<Float4>(p.x));
  const Float4 y = Sub(Load<Float4>(light.y.data()), Splat<Float4>(p.y));
  const Float4 z = Sub(Load<Float4>(light.z.data()), Splat<Float4>(p.z));
  const Float4 height =
      DotLanes(x, y, z, Splat<Float4>(n.x), Splat<Float4>(n.y), Splat<Float4>(n.z));
  const bool all_above = Mask(GreaterOrEqual(height, Splat<Float4>(0.0f))) == 0xf;
  return all_above && QuadFormFactorSum(x, y, z, n, sum);
#else
  (void)light, (void)p, (void)n, (void)sum;
  return false;
#endif
}

void QuadLightIrradiancePacket(const QuadLightCorners& light, int count, const float* px,
                               const float* py, const float* pz, const float* nx, const float* ny,
                               const float* nz, Rgb* irradiance) {
#if defined(ADAPTRACE_SIMD_8)
  for (int i0 = 0; i0 < count; i0 += 8)
    QuadLightIrradianceLanes<simd::Float8>(light, i0, count, px, py, pz, nx, ny, nz, irradiance);
#elif defined(ADAPTRACE_SIMD_4)
  for (int i0 = 0; i0 < count; i0 += 4)
    QuadLightIrradianceLanes<simd::Float4>(light, i0, count, px, py, pz, nx, ny, nz, irradiance);
#else
  for (int i = 0; i < count; ++i)
    irradiance[i] =
        QuadLightIrradiance(light, Vec3(px[i], py[i], pz[i]), Vec3(nx[i], ny[i], nz[i]));
#endif
}

}  // namespace adaptrace
