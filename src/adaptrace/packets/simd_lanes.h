#pragma once
// Lane types for four floats (SSE) and, where the code is built for AVX, eight, with their
// operations: the formulas that run per packet lane are written once as templates over the
// lane type V, so the SSE and AVX builds give the same bits. Integer lanes (IntLanes<V>) are
// for the bit tricks of log2, exp2 and turning by quarter turns; eight of them need AVX2.
// This is the one header that holds intrinsics.
//
// Float4 and the rest exist only in x86 builds with SSE2: callers guard their lane code with
// ADAPTRACE_SIMD_4 (and ADAPTRACE_SIMD_8 / ADAPTRACE_SIMD_INT_8 for the wide forms) and keep
// a scalar form beside it. The functions at the end are for every build.

#if defined(__SSE2__)
#include <immintrin.h>
#define ADAPTRACE_SIMD_4 1
#endif
#if defined(__AVX__)
#define ADAPTRACE_SIMD_8 1
#endif
#if defined(__AVX2__)
#define ADAPTRACE_SIMD_INT_8 1
#endif

#include <cmath>
#include <type_traits>
#include <utility>

namespace adaptrace::simd {

#if defined(ADAPTRACE_SIMD_4)
struct Float4 {  // four float lanes (as a lane mask: all bits set or clear)
  __m128 v;
  Float4() = default;
  Float4(__m128 lanes) : v(lanes) {}
  Float4(float value) : v(_mm_set1_ps(value)) {}  // in every lane
};
struct Int4 {  // four 32-bit integer lanes
  __m128i v;
};

inline Float4 Add(Float4 a, Float4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline Float4 Sub(Float4 a, Float4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline Float4 Mul(Float4 a, Float4 b) { return {_mm_mul_ps(a.v, b.v)}; }
inline Float4 Div(Float4 a, Float4 b) { return {_mm_div_ps(a.v, b.v)}; }
inline Float4 Sqrt(Float4 a) { return {_mm_sqrt_ps(a.v)}; }
inline Float4 Min(Float4 a, Float4 b) { return {_mm_min_ps(a.v, b.v)}; }  // a < b ? a : b
inline Float4 Max(Float4 a, Float4 b) { return {_mm_max_ps(a.v, b.v)}; }  // a > b ? a : b
inline Float4 And(Float4 a, Float4 b) { return {_mm_and_ps(a.v, b.v)}; }
inline Float4 AndNot(Float4 a, Float4 b) { return {_mm_andnot_ps(a.v, b.v)}; }  // ~a & b
inline Float4 Or(Float4 a, Float4 b) { return {_mm_or_ps(a.v, b.v)}; }
inline Float4 Xor(Float4 a, Float4 b) { return {_mm_xor_ps(a.v, b.v)}; }
inline Float4 Equal(Float4 a, Float4 b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
inline Float4 Greater(Float4 a, Float4 b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline Float4 Less(Float4 a, Float4 b) { return {_mm_cmplt_ps(a.v, b.v)}; }
inline Float4 GreaterOrEqual(Float4 a, Float4 b) { return {_mm_cmpge_ps(a.v, b.v)}; }
inline Float4 RsqrtEstimate(Float4 a) { return {_mm_rsqrt_ps(a.v)}; }
inline Float4 RcpEstimate(Float4 a) { return {_mm_rcp_ps(a.v)}; }
inline int Mask(Float4 a) { return _mm_movemask_ps(a.v); }  // lane k's sign in bit k
inline void Store(float* out, Float4 a) { _mm_storeu_ps(out, a.v); }
inline float FirstLane(Float4 a) { return _mm_cvtss_f32(a.v); }
// Lane k = lane k + 1 of a (the last lane = the first): the next vertex of a quad's edges.
inline Float4 RotateLanes(Float4 a) { return {_mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(0, 3, 2, 1))}; }
template <class V>
V Splat(float v);
template <>
inline Float4 Splat<Float4>(float v) {
  return {_mm_set1_ps(v)};
}
template <class V>
V Load(const float* lanes);
template <>
inline Float4 Load<Float4>(const float* lanes) {
  return {_mm_loadu_ps(lanes)};
}
inline Float4 LanesOf(float a, float b, float c, float d) { return {_mm_setr_ps(a, b, c, d)}; }
// Lane k = value_of(i[k]), put together in registers.
template <class V, class ValueOf>
requires std::is_same_v<V, Float4>
inline Float4 LanesOf(const int* i, const ValueOf& value_of) {
  return LanesOf(value_of(i[0]), value_of(i[1]), value_of(i[2]), value_of(i[3]));
}
template <class V>
V AllTrue();
template <>
inline Float4 AllTrue<Float4>() {
  return {_mm_castsi128_ps(_mm_set1_epi32(-1))};
}

inline Int4 Add(Int4 a, Int4 b) { return {_mm_add_epi32(a.v, b.v)}; }
inline Int4 Sub(Int4 a, Int4 b) { return {_mm_sub_epi32(a.v, b.v)}; }
inline Int4 And(Int4 a, Int4 b) { return {_mm_and_si128(a.v, b.v)}; }
inline Int4 Or(Int4 a, Int4 b) { return {_mm_or_si128(a.v, b.v)}; }
inline Int4 Equal(Int4 a, Int4 b) { return {_mm_cmpeq_epi32(a.v, b.v)}; }
template <int kBits>
inline Int4 ShiftLeft(Int4 a) {
  return {_mm_slli_epi32(a.v, kBits)};
}
template <int kBits>
inline Int4 ShiftRight(Int4 a) {  // logical
  return {_mm_srli_epi32(a.v, kBits)};
}
template <class I>
I SplatInt(int v);
template <>
inline Int4 SplatInt<Int4>(int v) {
  return {_mm_set1_epi32(v)};
}
inline Int4 Bits(Float4 a) { return {_mm_castps_si128(a.v)}; }
inline Float4 FromBits(Int4 a) { return {_mm_castsi128_ps(a.v)}; }
inline Float4 ToFloat(Int4 a) { return {_mm_cvtepi32_ps(a.v)}; }
inline Int4 RoundToInt(Float4 a) { return {_mm_cvtps_epi32(a.v)}; }  // to nearest
inline Int4 TruncateToInt(Float4 a) { return {_mm_cvttps_epi32(a.v)}; }
#endif

#if defined(ADAPTRACE_SIMD_8)
struct Float8 {  // eight float lanes
  __m256 v;
  Float8() = default;
  Float8(__m256 lanes) : v(lanes) {}
  Float8(float value) : v(_mm256_set1_ps(value)) {}  // in every lane
};

inline Float8 Add(Float8 a, Float8 b) { return {_mm256_add_ps(a.v, b.v)}; }
inline Float8 Sub(Float8 a, Float8 b) { return {_mm256_sub_ps(a.v, b.v)}; }
inline Float8 Mul(Float8 a, Float8 b) { return {_mm256_mul_ps(a.v, b.v)}; }
inline Float8 Div(Float8 a, Float8 b) { return {_mm256_div_ps(a.v, b.v)}; }
inline Float8 Sqrt(Float8 a) { return {_mm256_sqrt_ps(a.v)}; }
inline Float8 Min(Float8 a, Float8 b) { return {_mm256_min_ps(a.v, b.v)}; }
inline Float8 Max(Float8 a, Float8 b) { return {_mm256_max_ps(a.v, b.v)}; }
inline Float8 And(Float8 a, Float8 b) { return {_mm256_and_ps(a.v, b.v)}; }
inline Float8 AndNot(Float8 a, Float8 b) { return {_mm256_andnot_ps(a.v, b.v)}; }
inline Float8 Or(Float8 a, Float8 b) { return {_mm256_or_ps(a.v, b.v)}; }
inline Float8 Xor(Float8 a, Float8 b) { return {_mm256_xor_ps(a.v, b.v)}; }
inline Float8 Equal(Float8 a, Float8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
inline Float8 Greater(Float8 a, Float8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OS)}; }
inline Float8 Less(Float8 a, Float8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OS)}; }
inline Float8 GreaterOrEqual(Float8 a, Float8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OS)}; }
inline Float8 RsqrtEstimate(Float8 a) { return {_mm256_rsqrt_ps(a.v)}; }
inline Float8 RcpEstimate(Float8 a) { return {_mm256_rcp_ps(a.v)}; }
inline int Mask(Float8 a) { return _mm256_movemask_ps(a.v); }
inline void Store(float* out, Float8 a) { _mm256_storeu_ps(out, a.v); }
template <>
inline Float8 Splat<Float8>(float v) {
  return {_mm256_set1_ps(v)};
}
template <>
inline Float8 Load<Float8>(const float* lanes) {
  return {_mm256_loadu_ps(lanes)};
}
inline Float8 LanesOf(float a, float b, float c, float d, float e, float f, float g, float h) {
  return {_mm256_setr_ps(a, b, c, d, e, f, g, h)};
}
template <class V, class ValueOf>
requires std::is_same_v<V, Float8>
inline Float8 LanesOf(const int* i, const ValueOf& value_of) {
  return LanesOf(value_of(i[0]), value_of(i[1]), value_of(i[2]), value_of(i[3]), value_of(i[4]),
                 value_of(i[5]), value_of(i[6]), value_of(i[7]));
}
template <>
inline Float8 AllTrue<Float8>() {
  return {_mm256_castsi256_ps(_mm256_set1_epi32(-1))};
}
#endif

#if defined(ADAPTRACE_SIMD_INT_8)
struct Int8 {
  __m256i v;
};
inline Int8 Add(Int8 a, Int8 b) { return {_mm256_add_epi32(a.v, b.v)}; }
inline Int8 Sub(Int8 a, Int8 b) { return {_mm256_sub_epi32(a.v, b.v)}; }
inline Int8 And(Int8 a, Int8 b) { return {_mm256_and_si256(a.v, b.v)}; }
inline Int8 Or(Int8 a, Int8 b) { return {_mm256_or_si256(a.v, b.v)}; }
inline Int8 Equal(Int8 a, Int8 b) { return {_mm256_cmpeq_epi32(a.v, b.v)}; }
template <int kBits>
inline Int8 ShiftLeft(Int8 a) {
  return {_mm256_slli_epi32(a.v, kBits)};
}
template <int kBits>
inline Int8 ShiftRight(Int8 a) {
  return {_mm256_srli_epi32(a.v, kBits)};
}
template <>
inline Int8 SplatInt<Int8>(int v) {
  return {_mm256_set1_epi32(v)};
}
inline Int8 Bits(Float8 a) { return {_mm256_castps_si256(a.v)}; }
inline Float8 FromBits(Int8 a) { return {_mm256_castsi256_ps(a.v)}; }
inline Float8 ToFloat(Int8 a) { return {_mm256_cvtepi32_ps(a.v)}; }
inline Int8 RoundToInt(Float8 a) { return {_mm256_cvtps_epi32(a.v)}; }
inline Int8 TruncateToInt(Float8 a) { return {_mm256_cvttps_epi32(a.v)}; }
#endif

#if defined(ADAPTRACE_SIMD_4)
// Operators for the float lanes, as the functions above: formulas written once over float
// and lanes (template <class F>) read as arithmetic. Comparisons give lane masks.
template <class V>
concept FloatLanes = std::is_same_v<V, Float4>
#if defined(ADAPTRACE_SIMD_8)
    || std::is_same_v<V, Float8>
#endif
    ;
template <FloatLanes V>
inline V operator+(V a, V b) {
  return Add(a, b);
}
template <FloatLanes V>
inline V operator-(V a, V b) {
  return Sub(a, b);
}
template <FloatLanes V>
inline V operator*(V a, V b) {
  return Mul(a, b);
}
template <FloatLanes V>
inline V operator/(V a, V b) {
  return Div(a, b);
}
template <FloatLanes V>
inline V operator-(V a) {  // flips the sign bit, as -x does for a float
  return Xor(a, Splat<V>(-0.0f));
}
template <FloatLanes V>
inline V operator>(V a, V b) {
  return Greater(a, b);
}
template <FloatLanes V>
inline V operator<(V a, V b) {
  return Less(a, b);
}
template <FloatLanes V>
inline V operator>=(V a, V b) {
  return GreaterOrEqual(a, b);
}

// (Templates over V come after every overload: a lane type's namespace is this one, but the
// templates' own calls are looked up where they are written.)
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
// The widest float lanes of this build.
#if defined(ADAPTRACE_SIMD_8)
using WidestFloats = Float8;
#else
using WidestFloats = Float4;
#endif
#endif

// Whether every float of v[0, n) is finite (its exponent bits are not all set).
inline bool AllFinite(const float* v, int n) {
  int k = 0;
#if defined(ADAPTRACE_SIMD_4)
  const Int4 exponent = SplatInt<Int4>(0x7f800000);
  Int4 any = SplatInt<Int4>(0);
  for (; k + 4 <= n; k += 4) {
    const Int4 bits = Bits(Load<Float4>(v + k));
    any = Or(any, Equal(And(bits, exponent), exponent));
  }
  if (Mask(FromBits(any)) != 0) return false;
#endif
  for (; k < n; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

// out[k] = value_of(lane[k]) for k < 8, for arrays that are then read as whole vectors (by
// the lane loops, or by Embree's packet kernels): put together in registers and stored at
// once where built for AVX.
template <class ValueOf>
inline void StoreEightLanes(const int* lane, const ValueOf& value_of, float* out) {
#if defined(ADAPTRACE_SIMD_8)
  Store(out, LanesOf<Float8>(lane, value_of));
#else
  for (int k = 0; k < 8; ++k) out[k] = value_of(lane[k]);
#endif
}

// to[0, 8) = from[0, 8) as one vector where built for AVX.
inline void CopyEightLanes(const float* from, float* to) {
#if defined(ADAPTRACE_SIMD_8)
  Store(to, Load<Float8>(from));
#else
  for (int k = 0; k < 8; ++k) to[k] = from[k];
#endif
}

// out[0, 8) = value, and out[k] = k, each as one vector where built for AVX.
inline void FillEightInts(int value, void* out) {
#if defined(ADAPTRACE_SIMD_8)
  _mm256_storeu_si256(static_cast<__m256i*>(out), _mm256_set1_epi32(value));
#else
  for (int k = 0; k < 8; ++k) static_cast<int*>(out)[k] = value;
#endif
}
inline void StoreLaneNumbers(void* out) {
#if defined(ADAPTRACE_SIMD_8)
  _mm256_storeu_si256(static_cast<__m256i*>(out), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
#else
  for (int k = 0; k < 8; ++k) static_cast<int*>(out)[k] = k;
#endif
}

// Embree's valid mask of a packet: -1 where active[k], else 0, stored as one vector where
// built for AVX.
inline void StoreValidLanes(const bool* active, int* valid) {
#if defined(ADAPTRACE_SIMD_8)
  const auto mask = [active](int k) { return active[k] ? -1 : 0; };
  _mm256_storeu_si256(
      reinterpret_cast<__m256i*>(valid),
      _mm256_setr_epi32(mask(0), mask(1), mask(2), mask(3), mask(4), mask(5), mask(6), mask(7)));
#else
  for (int k = 0; k < 8; ++k) valid[k] = active[k] ? -1 : 0;
#endif
}

}  // namespace adaptrace::simd
