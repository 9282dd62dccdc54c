#pragma once
// Lane operations for four floats (SSE) and, where the code is built for AVX, eight: the
// shading formulas that run per packet lane are written once as templates over the vector
// type V, so the SSE and AVX builds give the same bits. Integer lanes (I = IntLanes<V>) are
// for the bit tricks of log2, exp2 and turning by quarter turns; eight of them need AVX2.
//
// Only for x86 builds with SSE2: callers guard their vector code with __SSE2__ (and
// __AVX__ / __AVX2__ for the wide forms) and keep a scalar form beside it. StoreEightLanes
// (at the end) is for every build.

#if defined(__SSE2__)
#include <immintrin.h>

#include <type_traits>
#include <utility>

namespace adaptrace::simd {

inline __m128 Add(__m128 a, __m128 b) { return _mm_add_ps(a, b); }
inline __m128 Sub(__m128 a, __m128 b) { return _mm_sub_ps(a, b); }
inline __m128 Mul(__m128 a, __m128 b) { return _mm_mul_ps(a, b); }
inline __m128 Div(__m128 a, __m128 b) { return _mm_div_ps(a, b); }
inline __m128 Sqrt(__m128 a) { return _mm_sqrt_ps(a); }
inline __m128 Min(__m128 a, __m128 b) { return _mm_min_ps(a, b); }
inline __m128 Max(__m128 a, __m128 b) { return _mm_max_ps(a, b); }
inline __m128 And(__m128 a, __m128 b) { return _mm_and_ps(a, b); }
inline __m128 AndNot(__m128 a, __m128 b) { return _mm_andnot_ps(a, b); }
inline __m128 Or(__m128 a, __m128 b) { return _mm_or_ps(a, b); }
inline __m128 Xor(__m128 a, __m128 b) { return _mm_xor_ps(a, b); }
inline __m128 Equal(__m128 a, __m128 b) { return _mm_cmpeq_ps(a, b); }
inline __m128 Greater(__m128 a, __m128 b) { return _mm_cmpgt_ps(a, b); }
inline __m128 Less(__m128 a, __m128 b) { return _mm_cmplt_ps(a, b); }
inline __m128 GreaterOrEqual(__m128 a, __m128 b) { return _mm_cmpge_ps(a, b); }
inline __m128 RsqrtEstimate(__m128 a) { return _mm_rsqrt_ps(a); }
inline __m128 RcpEstimate(__m128 a) { return _mm_rcp_ps(a); }
inline int Mask(__m128 a) { return _mm_movemask_ps(a); }
inline void Store(float* out, __m128 a) { _mm_storeu_ps(out, a); }
template <class V>
V Splat(float v);
template <>
inline __m128 Splat<__m128>(float v) {
  return _mm_set1_ps(v);
}
// Lane k = value_of(lane[k]), put together in registers: through a stack array, scalar
// stores and a vector load stalled on store forwarding.
template <class V, class ValueOf>
requires std::is_same_v<V, __m128>
inline __m128 LanesOf(const int* i, const ValueOf& value_of) {
  return _mm_setr_ps(value_of(i[0]), value_of(i[1]), value_of(i[2]), value_of(i[3]));
}
template <class V>
V AllTrue();
template <>
inline __m128 AllTrue<__m128>() {
  return _mm_castsi128_ps(_mm_set1_epi32(-1));
}

// Integer lanes (their type: IntLanes<V>, below) and their conversions.
inline __m128i Add(__m128i a, __m128i b) { return _mm_add_epi32(a, b); }
inline __m128i Sub(__m128i a, __m128i b) { return _mm_sub_epi32(a, b); }
inline __m128i And(__m128i a, __m128i b) { return _mm_and_si128(a, b); }
inline __m128i Or(__m128i a, __m128i b) { return _mm_or_si128(a, b); }
inline __m128i Equal(__m128i a, __m128i b) { return _mm_cmpeq_epi32(a, b); }
template <int kBits>
inline __m128i ShiftLeft(__m128i a) {
  return _mm_slli_epi32(a, kBits);
}
template <int kBits>
inline __m128i ShiftRight(__m128i a) {  // logical
  return _mm_srli_epi32(a, kBits);
}
template <class I>
I SplatInt(int v);
template <>
inline __m128i SplatInt<__m128i>(int v) {
  return _mm_set1_epi32(v);
}
inline __m128i Bits(__m128 a) { return _mm_castps_si128(a); }
inline __m128 FromBits(__m128i a) { return _mm_castsi128_ps(a); }
inline __m128 ToFloat(__m128i a) { return _mm_cvtepi32_ps(a); }
inline __m128i RoundToInt(__m128 a) { return _mm_cvtps_epi32(a); }  // to nearest
inline __m128i TruncateToInt(__m128 a) { return _mm_cvttps_epi32(a); }

#if defined(__AVX__)
inline __m256 Add(__m256 a, __m256 b) { return _mm256_add_ps(a, b); }
inline __m256 Sub(__m256 a, __m256 b) { return _mm256_sub_ps(a, b); }
inline __m256 Mul(__m256 a, __m256 b) { return _mm256_mul_ps(a, b); }
inline __m256 Div(__m256 a, __m256 b) { return _mm256_div_ps(a, b); }
inline __m256 Sqrt(__m256 a) { return _mm256_sqrt_ps(a); }
inline __m256 Min(__m256 a, __m256 b) { return _mm256_min_ps(a, b); }
inline __m256 Max(__m256 a, __m256 b) { return _mm256_max_ps(a, b); }
inline __m256 And(__m256 a, __m256 b) { return _mm256_and_ps(a, b); }
inline __m256 AndNot(__m256 a, __m256 b) { return _mm256_andnot_ps(a, b); }
inline __m256 Or(__m256 a, __m256 b) { return _mm256_or_ps(a, b); }
inline __m256 Xor(__m256 a, __m256 b) { return _mm256_xor_ps(a, b); }
inline __m256 Equal(__m256 a, __m256 b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
inline __m256 Greater(__m256 a, __m256 b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
inline __m256 Less(__m256 a, __m256 b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
inline __m256 GreaterOrEqual(__m256 a, __m256 b) { return _mm256_cmp_ps(a, b, _CMP_GE_OS); }
inline __m256 RsqrtEstimate(__m256 a) { return _mm256_rsqrt_ps(a); }
inline __m256 RcpEstimate(__m256 a) { return _mm256_rcp_ps(a); }
inline int Mask(__m256 a) { return _mm256_movemask_ps(a); }
inline void Store(float* out, __m256 a) { _mm256_storeu_ps(out, a); }
template <>
inline __m256 Splat<__m256>(float v) {
  return _mm256_set1_ps(v);
}
template <class V, class ValueOf>
requires std::is_same_v<V, __m256>
inline __m256 LanesOf(const int* i, const ValueOf& value_of) {
  return _mm256_setr_ps(value_of(i[0]), value_of(i[1]), value_of(i[2]), value_of(i[3]),
                        value_of(i[4]), value_of(i[5]), value_of(i[6]), value_of(i[7]));
}
template <>
inline __m256 AllTrue<__m256>() {
  return _mm256_castsi256_ps(_mm256_set1_epi32(-1));
}
#endif

#if defined(__AVX2__)
inline __m256i Add(__m256i a, __m256i b) { return _mm256_add_epi32(a, b); }
inline __m256i Sub(__m256i a, __m256i b) { return _mm256_sub_epi32(a, b); }
inline __m256i And(__m256i a, __m256i b) { return _mm256_and_si256(a, b); }
inline __m256i Or(__m256i a, __m256i b) { return _mm256_or_si256(a, b); }
inline __m256i Equal(__m256i a, __m256i b) { return _mm256_cmpeq_epi32(a, b); }
template <int kBits>
inline __m256i ShiftLeft(__m256i a) {
  return _mm256_slli_epi32(a, kBits);
}
template <int kBits>
inline __m256i ShiftRight(__m256i a) {
  return _mm256_srli_epi32(a, kBits);
}
template <>
inline __m256i SplatInt<__m256i>(int v) {
  return _mm256_set1_epi32(v);
}
inline __m256i Bits(__m256 a) { return _mm256_castps_si256(a); }
inline __m256 FromBits(__m256i a) { return _mm256_castsi256_ps(a); }
inline __m256 ToFloat(__m256i a) { return _mm256_cvtepi32_ps(a); }
inline __m256i RoundToInt(__m256 a) { return _mm256_cvtps_epi32(a); }
inline __m256i TruncateToInt(__m256 a) { return _mm256_cvttps_epi32(a); }
#endif

template <class V>
V Load(const float* lanes);
template <>
inline __m128 Load<__m128>(const float* lanes) {
  return _mm_loadu_ps(lanes);
}
#if defined(__AVX__)
template <>
inline __m256 Load<__m256>(const float* lanes) {
  return _mm256_loadu_ps(lanes);
}
#endif

// (Templates over V come after every overload: a vector type brings no namespace for
// argument-dependent lookup to find later ones.)
// v[index[k]] in lane k.
template <class V>
V Gather(const float* v, const int* index) {
  return LanesOf<V>(index, [v](int i) { return v[i]; });
}
// Mask lanes pick a, the others b.
template <class V>
inline V Select(V mask, V a, V b) {
  return Or(And(mask, a), AndNot(mask, b));
}

// The integer lanes as wide as V.
template <class V>
using IntLanes = decltype(Bits(std::declval<V>()));

}  // namespace adaptrace::simd

#endif

namespace adaptrace::simd {

// out[k] = value_of(lane[k]) for k < 8, for arrays that are then read as whole vectors (by
// the vectorised loops, or by Embree's packet kernels): put together in registers and stored
// at once where built for AVX, since eight scalar stores read back by one vector load stall
// on store forwarding.
template <class ValueOf>
inline void StoreEightLanes(const int* lane, const ValueOf& value_of, float* out) {
#if defined(__AVX__)
  _mm256_storeu_ps(out, LanesOf<__m256>(lane, value_of));
#else
  for (int k = 0; k < 8; ++k) out[k] = value_of(lane[k]);
#endif
}

// to[0, 8) = from[0, 8) as one vector where built for AVX (see StoreEightLanes).
inline void CopyEightLanes(const float* from, float* to) {
#if defined(__AVX__)
  _mm256_storeu_ps(to, _mm256_loadu_ps(from));
#else
  for (int k = 0; k < 8; ++k) to[k] = from[k];
#endif
}

// Embree's valid mask of a packet: -1 where active[k], else 0, stored as one vector where
// built for AVX (see StoreEightLanes).
inline void StoreValidLanes(const bool* active, int* valid) {
#if defined(__AVX__)
  const auto mask = [active](int k) { return active[k] ? -1 : 0; };
  _mm256_storeu_si256(
      reinterpret_cast<__m256i*>(valid),
      _mm256_setr_epi32(mask(0), mask(1), mask(2), mask(3), mask(4), mask(5), mask(6), mask(7)));
#else
  for (int k = 0; k < 8; ++k) valid[k] = active[k] ? -1 : 0;
#endif
}

}  // namespace adaptrace::simd
