#include <adaptrace/sampling.h>

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace adaptrace {

Vec2 StratifiedSample(int j, int n, Vec2 u) {
  n = std::max(n, 1);
  j %= n;
  const int cols = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(n)))));
  const int rows = (n + cols - 1) / cols;
  if (cols * rows == n) {  // an exact grid
    const int cx = j % cols, cy = j / cols;
    return {(static_cast<float>(cx) + u.x) / static_cast<float>(cols),
            (static_cast<float>(cy) + u.y) / static_cast<float>(rows)};
  }
  // Otherwise a full grid would leave strata without a sample, a part of the pixel never
  // sampled. Keep n strata of area 1/n each: the first `wide` rows get one column more than
  // the others, and each row is as tall as its share of the strata.
  const int narrow = n / rows, wide = n % rows;
  const int wide_strata = wide * (narrow + 1);
  int row, col, row_cols;
  if (j < wide_strata) {
    row = j / (narrow + 1), col = j % (narrow + 1), row_cols = narrow + 1;
  } else {
    row = wide + (j - wide_strata) / narrow, col = (j - wide_strata) % narrow, row_cols = narrow;
  }
  const int row_start = row * narrow + std::min(row, wide);  // strata in the rows above
  return {
      (static_cast<float>(col) + u.x) / static_cast<float>(row_cols),
      (static_cast<float>(row_start) + u.y * static_cast<float>(row_cols)) / static_cast<float>(n)};
}

float GlossyExponent(float roughness) {
  const float r = std::max(roughness, 1e-3f);
  return std::max(0.0f, 2.0f / (r * r) - 2.0f);
}

Vec3 SamplePhongLobe(const Vec3& axis, float exponent, Vec2 u) {
  Vec3 direction;
  SamplePhongLobes(axis, exponent, &u, 1, &direction);
  return direction;
}

// Inverting the cdf of cos^n over the sphere: cos(alpha) = u^(1 / (n + 1)), and the azimuth
// phi = 2 pi u'. In SSE the power is 2^(log2(u) / (n + 1)) with 2^y - 1 kept as such, so
// that sin^2 = -(2^y - 1)(2^y + 1) keeps its digits for a narrow lobe (where 1 - cos^2
// of a rounded cos would lose them), and phi is a quarter turn plus an angle within pi/4.
namespace {
constexpr int kMaxLobesPerCall = 16;  // per-lane lobes: frames made this many at a time
}  // namespace

#if defined(__SSE2__)
namespace {

__m128 Splat(float v) { return _mm_set1_ps(v); }
__m128 Select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

// log2(x) for finite x > 0 (normal), within about 1e-7 of its magnitude.
__m128 Log2Lanes(__m128 x) {
  const __m128i bits = _mm_castps_si128(x);
  __m128i exponent = _mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(127));
  __m128 m = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)),
                                           _mm_set1_epi32(0x3f800000)));  // in [1, 2)
  // Into [sqrt(1/2), sqrt(2)): t below stays within 0.172.
  const __m128 high = _mm_cmpgt_ps(m, Splat(1.41421356f));
  m = Select(high, _mm_mul_ps(m, Splat(0.5f)), m);
  exponent = _mm_sub_epi32(exponent, _mm_castps_si128(high));  // high lanes are -1: one up
  // ln(m) = 2 atanh(t) with t = (m - 1) / (m + 1).
  const __m128 t = _mm_div_ps(_mm_sub_ps(m, Splat(1)), _mm_add_ps(m, Splat(1)));
  const __m128 t2 = _mm_mul_ps(t, t);
  __m128 series = _mm_add_ps(Splat(1.0f / 7), _mm_mul_ps(t2, Splat(1.0f / 9)));
  series = _mm_add_ps(Splat(1.0f / 5), _mm_mul_ps(t2, series));
  series = _mm_add_ps(Splat(1.0f / 3), _mm_mul_ps(t2, series));
  series = _mm_add_ps(Splat(1), _mm_mul_ps(t2, series));
  const __m128 ln_m = _mm_mul_ps(_mm_mul_ps(Splat(2), t), series);
  return _mm_add_ps(_mm_cvtepi32_ps(exponent), _mm_mul_ps(ln_m, Splat(1.44269504f)));
}

// 2^y - 1 for y in [-126, 0], within about 1e-7 of 2^y: 2^k (e^x - 1) + (2^k - 1) with k
// the nearest integer and x = (y - k) ln 2, exact in e^x - 1 when k = 0.
__m128 Exp2Minus1Lanes(__m128 y) {
  const __m128i k = _mm_cvtps_epi32(y);
  const __m128 x = _mm_mul_ps(_mm_sub_ps(y, _mm_cvtepi32_ps(k)), Splat(0.693147181f));
  __m128 series = _mm_add_ps(Splat(1.0f / 720), _mm_mul_ps(x, Splat(1.0f / 5040)));
  series = _mm_add_ps(Splat(1.0f / 120), _mm_mul_ps(x, series));
  series = _mm_add_ps(Splat(1.0f / 24), _mm_mul_ps(x, series));
  series = _mm_add_ps(Splat(1.0f / 6), _mm_mul_ps(x, series));
  series = _mm_add_ps(Splat(1.0f / 2), _mm_mul_ps(x, series));
  series = _mm_add_ps(Splat(1), _mm_mul_ps(x, series));
  const __m128 expm1_x = _mm_mul_ps(x, series);
  const __m128 scale = _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(k, _mm_set1_epi32(127)), 23));
  return _mm_add_ps(_mm_mul_ps(scale, expm1_x), _mm_sub_ps(scale, Splat(1)));
}

// cos and sin of 2 pi u for u in [0, 1): quarter turn q and theta in [-pi/4, pi/4).
void CosSinTurnLanes(__m128 u, __m128* cos_out, __m128* sin_out) {
  const __m128 quarters = _mm_add_ps(_mm_mul_ps(u, Splat(4)), Splat(0.5f));
  const __m128i q = _mm_cvttps_epi32(quarters);  // 0..4, the nearest quarter turn
  const __m128 theta =
      _mm_mul_ps(_mm_sub_ps(_mm_sub_ps(quarters, _mm_cvtepi32_ps(q)), Splat(0.5f)), Splat(kPi / 2));
  const __m128 x2 = _mm_mul_ps(theta, theta);
  __m128 c = _mm_add_ps(Splat(-1.0f / 720), _mm_mul_ps(x2, Splat(1.0f / 40320)));
  c = _mm_add_ps(Splat(1.0f / 24), _mm_mul_ps(x2, c));
  c = _mm_add_ps(Splat(-1.0f / 2), _mm_mul_ps(x2, c));
  c = _mm_add_ps(Splat(1), _mm_mul_ps(x2, c));
  __m128 s = _mm_add_ps(Splat(-1.0f / 5040), _mm_mul_ps(x2, Splat(1.0f / 362880)));
  s = _mm_add_ps(Splat(1.0f / 120), _mm_mul_ps(x2, s));
  s = _mm_add_ps(Splat(-1.0f / 6), _mm_mul_ps(x2, s));
  s = _mm_mul_ps(theta, _mm_add_ps(Splat(1), _mm_mul_ps(x2, s)));
  // Turn by q quarters: q odd swaps cos and sin; cos is negated for q = 1, 2 and sin for
  // q = 2, 3.
  const __m128 swap =
      _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(q, _mm_set1_epi32(1)), _mm_set1_epi32(1)));
  const __m128 cos_sign =
      _mm_castsi128_ps(_mm_slli_epi32(_mm_srli_epi32(_mm_add_epi32(q, _mm_set1_epi32(1)), 1), 31));
  const __m128 sin_sign = _mm_castsi128_ps(_mm_slli_epi32(_mm_srli_epi32(q, 1), 31));
  *cos_out = _mm_xor_ps(Select(swap, s, c), cos_sign);
  *sin_out = _mm_xor_ps(Select(swap, c, s), sin_sign);
}

}  // namespace
#endif

namespace {
// Lobe sample i around frame_of(i) with power inverse_power_of(i) = 1 / (exponent + 1).
template <class FrameOf, class InversePowerOf>
void SampleLobes(const FrameOf& frame_of, const InversePowerOf& inverse_power_of, const Vec2* u,
                 int count, Vec3* directions) {
#if defined(__SSE2__)
  for (int i0 = 0; i0 < count; i0 += 4) {
    // Four lanes from i0; past `count` they repeat the last sample (and are not written).
    const int lane[4] = {i0, std::min(i0 + 1, count - 1), std::min(i0 + 2, count - 1),
                         std::min(i0 + 3, count - 1)};
    const auto load = [&](const auto& value_of) {
      return _mm_setr_ps(value_of(lane[0]), value_of(lane[1]), value_of(lane[2]),
                         value_of(lane[3]));
    };
    const __m128 ux = load([&](int i) { return u[i].x; });
    const __m128 uy = load([&](int i) { return u[i].y; });
    // 2^y - 1 = cos(alpha) - 1; at u = 0 cos(alpha) is 0 (log2 would be -inf).
    const __m128 zero = _mm_cmpeq_ps(ux, _mm_setzero_ps());
    const __m128 cos_minus_1 =
        Select(zero, Splat(-1),
               Exp2Minus1Lanes(_mm_mul_ps(Log2Lanes(Select(zero, Splat(1), ux)),
                                          load([&](int i) { return inverse_power_of(i); }))));
    const __m128 cos_alpha = _mm_add_ps(Splat(1), cos_minus_1);
    const __m128 sin2 =
        _mm_mul_ps(_mm_sub_ps(_mm_setzero_ps(), cos_minus_1), _mm_add_ps(Splat(2), cos_minus_1));
    const __m128 sin_alpha = _mm_sqrt_ps(_mm_max_ps(sin2, _mm_setzero_ps()));
    __m128 cos_phi, sin_phi;
    CosSinTurnLanes(uy, &cos_phi, &sin_phi);
    const __m128 lx = _mm_mul_ps(sin_alpha, cos_phi), ly = _mm_mul_ps(sin_alpha, sin_phi);
    alignas(16) float world[3][4];
    for (int c = 0; c < 3; ++c) {
      const __m128 s = load([&](int i) { return frame_of(i).s[c]; });
      const __m128 t = load([&](int i) { return frame_of(i).t[c]; });
      const __m128 n = load([&](int i) { return frame_of(i).n[c]; });
      _mm_store_ps(world[c], _mm_add_ps(_mm_add_ps(_mm_mul_ps(s, lx), _mm_mul_ps(t, ly)),
                                        _mm_mul_ps(n, cos_alpha)));
    }
    for (int k = 0; k < 4 && i0 + k < count; ++k)
      directions[i0 + k] = {world[0][k], world[1][k], world[2][k]};
  }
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
  SampleLobes([&](int) -> const Frame& { return frame; }, [&](int) { return inverse_power; }, u,
              count, directions);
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
    SampleLobes([&](int i) -> const Frame& { return frames[i]; },
                [&](int i) { return inverse_powers[i]; }, u + i0, n, directions + i0);
  }
}

}  // namespace adaptrace
