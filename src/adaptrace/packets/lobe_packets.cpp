// Lobe packets: Phong lobe samples many at a time across SIMD lanes (SamplePhongLobes; one
// lane of it is SamplePhongLobe), and the order that packs a point's lobe samples into
// coherent packets (SortLobeSamples).
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/sampling.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace adaptrace {

// Inverting the cdf of cos^n over the sphere: cos(alpha) = u^(1 / (n + 1)), and the azimuth
// phi = 2 pi u'. In SSE the power is 2^(log2(u) / (n + 1)) with 2^y - 1 kept as such, so
// that sin^2 = -(2^y - 1)(2^y + 1) keeps its digits for a narrow lobe (where 1 - cos^2
// of a rounded cos would lose them), and phi is a quarter turn plus an angle within pi/4.
namespace {
constexpr int kMaxLobesPerCall = 16;  // per-lane lobes: frames made this many at a time
}  // namespace

#if defined(ADAPTRACE_SIMD_4)
namespace {
using namespace simd;

// log2(x) for finite x > 0 (normal), within about 1e-7 of its magnitude.
template <class V>
V Log2Lanes(V x) {
  using I = IntLanes<V>;
  const I bits = Bits(x);
  I exponent = Sub(ShiftRight<23>(bits), SplatInt<I>(127));
  V m = FromBits(Or(And(bits, SplatInt<I>(0x007fffff)), SplatInt<I>(0x3f800000)));  // [1, 2)
  // Into [sqrt(1/2), sqrt(2)): t below stays within 0.172.
  const V high = Greater(m, Splat<V>(1.41421356f));
  m = Select(high, Mul(m, Splat<V>(0.5f)), m);
  exponent = Sub(exponent, Bits(high));  // high lanes are -1: one up
  // ln(m) = 2 atanh(t) with t = (m - 1) / (m + 1).
  const V t = Div(Sub(m, Splat<V>(1)), Add(m, Splat<V>(1)));
  const V t2 = Mul(t, t);
  V series = Add(Splat<V>(1.0f / 7), Mul(t2, Splat<V>(1.0f / 9)));
  series = Add(Splat<V>(1.0f / 5), Mul(t2, series));
  series = Add(Splat<V>(1.0f / 3), Mul(t2, series));
  series = Add(Splat<V>(1), Mul(t2, series));
  const V ln_m = Mul(Mul(Splat<V>(2), t), series);
  return Add(ToFloat(exponent), Mul(ln_m, Splat<V>(1.44269504f)));
}

// 2^y - 1 for y in [-126, 0], within about 1e-7 of 2^y: 2^k (e^x - 1) + (2^k - 1) with k
// the nearest integer and x = (y - k) ln 2, exact in e^x - 1 when k = 0.
template <class V>
V Exp2Minus1Lanes(V y) {
  using I = IntLanes<V>;
  const I k = RoundToInt(y);
  const V x = Mul(Sub(y, ToFloat(k)), Splat<V>(0.693147181f));
  V series = Add(Splat<V>(1.0f / 720), Mul(x, Splat<V>(1.0f / 5040)));
  series = Add(Splat<V>(1.0f / 120), Mul(x, series));
  series = Add(Splat<V>(1.0f / 24), Mul(x, series));
  series = Add(Splat<V>(1.0f / 6), Mul(x, series));
  series = Add(Splat<V>(1.0f / 2), Mul(x, series));
  series = Add(Splat<V>(1), Mul(x, series));
  const V expm1_x = Mul(x, series);
  const V scale = FromBits(ShiftLeft<23>(Add(k, SplatInt<I>(127))));
  return Add(Mul(scale, expm1_x), Sub(scale, Splat<V>(1)));
}

// cos and sin of 2 pi u for u in [0, 1): quarter turn q and theta in [-pi/4, pi/4).
template <class V>
void CosSinTurnLanes(V u, V* cos_out, V* sin_out) {
  using I = IntLanes<V>;
  const V quarters = Add(Mul(u, Splat<V>(4)), Splat<V>(0.5f));
  const I q = TruncateToInt(quarters);  // 0..4, the nearest quarter turn
  const V theta = Mul(Sub(Sub(quarters, ToFloat(q)), Splat<V>(0.5f)), Splat<V>(kPi / 2));
  const V x2 = Mul(theta, theta);
  V c = Add(Splat<V>(-1.0f / 720), Mul(x2, Splat<V>(1.0f / 40320)));
  c = Add(Splat<V>(1.0f / 24), Mul(x2, c));
  c = Add(Splat<V>(-1.0f / 2), Mul(x2, c));
  c = Add(Splat<V>(1), Mul(x2, c));
  V s = Add(Splat<V>(-1.0f / 5040), Mul(x2, Splat<V>(1.0f / 362880)));
  s = Add(Splat<V>(1.0f / 120), Mul(x2, s));
  s = Add(Splat<V>(-1.0f / 6), Mul(x2, s));
  s = Mul(theta, Add(Splat<V>(1), Mul(x2, s)));
  // Turn by q quarters: q odd swaps cos and sin; cos is negated for q = 1, 2 and sin for
  // q = 2, 3.
  const I one = SplatInt<I>(1);
  const V swap = FromBits(Equal(And(q, one), one));
  const V cos_sign = FromBits(ShiftLeft<31>(ShiftRight<1>(Add(q, one))));
  const V sin_sign = FromBits(ShiftLeft<31>(ShiftRight<1>(q)));
  *cos_out = Xor(Select(swap, s, c), cos_sign);
  *sin_out = Xor(Select(swap, c, s), sin_sign);
}

// Lobe samples [i0, i0 + width) of SampleLobes; past `count` they repeat the last sample
// (and are not written). kOneLobe: every sample has lobe 0's frame and power, splatted
// rather than gathered.
template <class V, bool kOneLobe, class FrameOf, class InversePowerOf>
void SampleLobeLanes(const FrameOf& frame_of, const InversePowerOf& inverse_power_of, const Vec2* u,
                     int i0, int count, Vec3* directions) {
  constexpr int kWidth = sizeof(V) / sizeof(float);
  int lane[kWidth];
  for (int k = 0; k < kWidth; ++k) lane[k] = std::min(i0 + k, count - 1);
  const auto lanes_of = [&](const auto& value_of) {
    return kOneLobe ? Splat<V>(value_of(0)) : LanesOf<V>(lane, value_of);
  };
  const V ux = LanesOf<V>(lane, [&](int i) { return u[i].x; });
  const V uy = LanesOf<V>(lane, [&](int i) { return u[i].y; });
  // 2^y - 1 = cos(alpha) - 1; at u = 0 cos(alpha) is 0 (log2 would be -inf).
  const V zero = Equal(ux, Splat<V>(0));
  const V power = lanes_of([&](int i) { return inverse_power_of(i); });
  const V cos_minus_1 = Select(
      zero, Splat<V>(-1), Exp2Minus1Lanes(Mul(Log2Lanes(Select(zero, Splat<V>(1), ux)), power)));
  const V cos_alpha = Add(Splat<V>(1), cos_minus_1);
  const V sin2 = Mul(Sub(Splat<V>(0), cos_minus_1), Add(Splat<V>(2), cos_minus_1));
  const V sin_alpha = Sqrt(Max(sin2, Splat<V>(0)));
  V cos_phi, sin_phi;
  CosSinTurnLanes(uy, &cos_phi, &sin_phi);
  const V lx = Mul(sin_alpha, cos_phi), ly = Mul(sin_alpha, sin_phi);
  alignas(32) float world[3][kWidth];
  for (int c = 0; c < 3; ++c) {
    const V s = lanes_of([&](int i) { return frame_of(i).s[c]; });
    const V t = lanes_of([&](int i) { return frame_of(i).t[c]; });
    const V n = lanes_of([&](int i) { return frame_of(i).n[c]; });
    const V w = Add(Add(Mul(s, lx), Mul(t, ly)), Mul(n, cos_alpha));
    Store(world[c], w);
  }
  for (int k = 0; k < kWidth && i0 + k < count; ++k)
    directions[i0 + k] = {world[0][k], world[1][k], world[2][k]};
}

}  // namespace
#endif

namespace {
// Lobe sample i around frame_of(i) with power inverse_power_of(i) = 1 / (exponent + 1);
// kOneLobe: the same for every i.
template <bool kOneLobe, class FrameOf, class InversePowerOf>
void SampleLobes(const FrameOf& frame_of, const InversePowerOf& inverse_power_of, const Vec2* u,
                 int count, Vec3* directions) {
#if defined(ADAPTRACE_SIMD_INT_8)
  int i0 = 0;
  for (; i0 + 4 < count; i0 += 8)  // eight lanes while more than four are left
    SampleLobeLanes<simd::Float8, kOneLobe>(frame_of, inverse_power_of, u, i0, count, directions);
  if (i0 < count)
    SampleLobeLanes<simd::Float4, kOneLobe>(frame_of, inverse_power_of, u, i0, count, directions);
#elif defined(ADAPTRACE_SIMD_4)
  for (int i0 = 0; i0 < count; i0 += 4)
    SampleLobeLanes<simd::Float4, kOneLobe>(frame_of, inverse_power_of, u, i0, count, directions);
#else
  for (int i = 0; i < count; ++i) {
    const float cos_alpha = std::pow(u[i].x, inverse_power_of(i));
    const float sin_alpha = std::sqrt(std::max(0.0f, 1.0f - cos_alpha * cos_alpha));
    const float phi = 2.0f * kPi * u[i].y;
    directions[i] =
        frame_of(i).ToWorld({sin_alpha * std::cos(phi), sin_alpha * std::sin(phi), cos_alpha});
  }
#endif
}
}  // namespace

void SamplePhongLobes(const Vec3& axis, float exponent, const Vec2* u, int count,
                      Vec3* directions) {
  const Frame frame = Frame::FromNormal(axis);
  const float inverse_power = 1.0f / (exponent + 1.0f);
  SampleLobes<true>([&](int) -> const Frame& { return frame; }, [&](int) { return inverse_power; },
                    u, count, directions);
}

void SamplePhongLobes(const Vec3* axes, const float* exponents, const Vec2* u, int count,
                      Vec3* directions) {
  // Frames and powers as the one-lobe form makes them, so each lane has its bits.
  Frame frames[kMaxLobesPerCall];
  float inverse_powers[kMaxLobesPerCall];
  for (int i0 = 0; i0 < count; i0 += kMaxLobesPerCall) {
    const int n = std::min(kMaxLobesPerCall, count - i0);
    for (int i = 0; i < n; ++i) {
      frames[i] = Frame::FromNormal(axes[i0 + i]);
      inverse_powers[i] = 1.0f / (exponents[i0 + i] + 1.0f);
    }
    SampleLobes<false>([&](int i) -> const Frame& { return frames[i]; },
                       [&](int i) { return inverse_powers[i]; }, u + i0, n, directions + i0);
  }
}

void SortLobeSamples(const Vec2* u, int count, int* order) {
  assert(count <= kMaxSortedLobeSamples);
  constexpr int kCells = 64;
  const auto cell = [](Vec2 v) {
    const unsigned x = std::min(7u, static_cast<unsigned>(v.x * 8)),
                   y = std::min(7u, static_cast<unsigned>(v.y * 8));
    const auto spread = [](unsigned b) { return (b & 1) | (b & 2) << 1 | (b & 4) << 2; };
    return spread(x) | spread(y) << 1;
  };
  int start[kCells + 1] = {};
  unsigned cells[kMaxSortedLobeSamples];
  for (int k = 0; k < count; ++k) ++start[(cells[k] = cell(u[k])) + 1];
  for (int c = 0; c < kCells; ++c) start[c + 1] += start[c];
  for (int k = 0; k < count; ++k) order[start[cells[k]]++] = k;
}

}  // namespace adaptrace
