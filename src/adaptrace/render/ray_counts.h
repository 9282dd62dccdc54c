#pragma once
// Counts of what a render did. Per pixel (32-bit, in the film, so heatmaps are exact) and
// in total (64-bit, summed from the film, so maps and totals never disagree).

#include <adaptrace/scene/render_settings.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace adaptrace {

// Rays shot, by kind. Glossy rays are reflection rays.
template <typename T>
struct BasicRayCounts {
  T camera = 0;
  T shadow = 0;
  T reflection = 0;
  T refraction = 0;

  uint64_t total() const { return uint64_t{camera} + shadow + reflection + refraction; }
  template <typename U>
  BasicRayCounts& operator+=(const BasicRayCounts<U>& o) {
    camera += o.camera, shadow += o.shadow, reflection += o.reflection, refraction += o.refraction;
    return *this;
  }
};

// One effect at the points that used it. A point is a pixel for aa, motion and dof, and a
// shading point (seen against one quad light, for shadows) for shadows and glossy.
template <typename T>
struct BasicEffectCounts {
  T points = 0;   // points that sampled this effect
  T refined = 0;  // points whose adaptive test asked for more rays
  T rays = 0;     // rays shot for this effect
  uint32_t max_rays_per_point = 0;

  // One point that used `rays` rays and was (or was not) refined.
  void AddPoint(uint32_t point_rays, bool was_refined) {
    ++points;
    refined += was_refined ? 1 : 0;
    rays += point_rays;
    max_rays_per_point = std::max(max_rays_per_point, point_rays);
  }
  template <typename U>
  BasicEffectCounts& operator+=(const BasicEffectCounts<U>& o) {
    points += o.points, refined += o.refined, rays += o.rays;
    max_rays_per_point = std::max(max_rays_per_point, o.max_rays_per_point);
    return *this;
  }
};

template <typename T>
struct BasicSampleCounts {
  BasicRayCounts<T> rays;
  std::array<BasicEffectCounts<T>, kEffectCount> effects;
  T nonfinite = 0;  // radiance values that came out NaN or infinite (replaced by black)
  // Of the glossy effect's rays, those aimed at lights (--glossy-mis): shadow rays by kind;
  // the rest followed the lobe (reflection rays).
  T glossy_light_rays = 0;

  BasicEffectCounts<T>& effect(Effect e) { return effects[static_cast<int>(e)]; }
  const BasicEffectCounts<T>& effect(Effect e) const { return effects[static_cast<int>(e)]; }
  template <typename U>
  BasicSampleCounts& operator+=(const BasicSampleCounts<U>& o) {
    rays += o.rays;
    for (int i = 0; i < kEffectCount; ++i) effects[i] += o.effects[i];
    nonfinite += o.nonfinite;
    glossy_light_rays += o.glossy_light_rays;
    return *this;
  }
};

using RayCounts = BasicRayCounts<uint64_t>;
using PixelCounts = BasicSampleCounts<uint32_t>;   // one pixel
using RenderCounts = BasicSampleCounts<uint64_t>;  // a whole render

// The sum of a few pixels' counts (a camera packet's), the same as adding them with +=, but
// kept in SSE registers: summed field by field, the 25 running totals lived on the stack and
// their read-modify-writes queued behind the film's stores (about a tenth of a one-ray
// render). Few pixels only: the sums are 32-bit like the pixels'.
class PixelCountsSum {
 public:
  void Add(const PixelCounts& pixel) {
#if defined(__SSE2__)
    const auto chunk = [&](size_t offset) {
      return _mm_loadu_si128(
          reinterpret_cast<const __m128i*>(reinterpret_cast<const char*>(&pixel) + offset));
    };
    rays_ = _mm_add_epi32(rays_, chunk(offsetof(PixelCounts, rays)));
    for (int e = 0; e < kEffectCount; ++e) {
      const __m128i effect = chunk(kEffectsOffset + e * sizeof(BasicEffectCounts<uint32_t>));
      effect_sums_[e] = _mm_add_epi32(effect_sums_[e], effect);
      effect_maxima_[e] = MaxUnsigned(effect_maxima_[e], effect);
    }
    nonfinite_ += pixel.nonfinite;
    glossy_light_rays_ += pixel.glossy_light_rays;
#else
    sum_ += pixel;
#endif
  }

  PixelCounts Sum() const {
#if defined(__SSE2__)
    PixelCounts sum;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&sum.rays), rays_);
    for (int e = 0; e < kEffectCount; ++e) {
      alignas(16) uint32_t sums[4], maxima[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(sums), effect_sums_[e]);
      _mm_store_si128(reinterpret_cast<__m128i*>(maxima), effect_maxima_[e]);
      sum.effects[e] = {sums[0], sums[1], sums[2], maxima[3]};
    }
    sum.nonfinite = nonfinite_;
    sum.glossy_light_rays = glossy_light_rays_;
    return sum;
#else
    return sum_;
#endif
  }

 private:
#if defined(__SSE2__)
  // The loads above read the counts as 16-byte rows: {camera, shadow, reflection,
  // refraction} and per effect {points, refined, rays, max_rays_per_point}.
  static constexpr size_t kEffectsOffset = offsetof(PixelCounts, effects);
  static_assert(sizeof(BasicRayCounts<uint32_t>) == 16 && offsetof(PixelCounts, rays) == 0);
  static_assert(sizeof(BasicEffectCounts<uint32_t>) == 16 && kEffectsOffset == 16);
  static_assert(offsetof(BasicEffectCounts<uint32_t>, max_rays_per_point) == 12);

  // Unsigned 32-bit maximum in SSE2 (which compares signed only): flip the sign bits.
  static __m128i MaxUnsigned(__m128i a, __m128i b) {
    const __m128i sign = _mm_set1_epi32(static_cast<int>(0x80000000u));
    const __m128i a_greater = _mm_cmpgt_epi32(_mm_xor_si128(a, sign), _mm_xor_si128(b, sign));
    return _mm_or_si128(_mm_and_si128(a_greater, a), _mm_andnot_si128(a_greater, b));
  }

  __m128i rays_ = _mm_setzero_si128();
  __m128i effect_sums_[kEffectCount] = {};
  __m128i effect_maxima_[kEffectCount] = {};
  uint32_t nonfinite_ = 0;
  uint32_t glossy_light_rays_ = 0;
#else
  PixelCounts sum_;
#endif
};

}  // namespace adaptrace
