#pragma once
// Counts of what a render did. Per pixel (32-bit, in the film, so heatmaps are exact) and
// in total (64-bit, summed from the film, so maps and totals never disagree).

#include <adaptrace/scene/render_settings.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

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
// The `auto` methods of the nested domains (shadows, glossy) add the estimated relMSE of
// each point's estimate, relative to the point's own value, in these units: fixed point, so
// it sums like the other counts (a pixel's sum saturates at about 0.43).
inline constexpr double kErrorUnit = 1e-10;

template <typename T>
struct BasicEffectCounts {
  T points = 0;   // points that sampled this effect
  T refined = 0;  // points whose adaptive test asked for more rays
  T rays = 0;     // rays shot for this effect
  uint32_t max_rays_per_point = 0;
  T estimated_error = 0;  // sum of the auto points' estimated relMSE, in kErrorUnit

  // One point that used `rays` rays and was (or was not) refined.
  void AddPoint(uint32_t point_rays, bool was_refined) {
    ++points;
    refined += was_refined ? 1 : 0;
    rays += point_rays;
    max_rays_per_point = std::max(max_rays_per_point, point_rays);
  }
  // An auto point's estimated relMSE.
  void AddError(float relmse) {
    const double units = std::min(static_cast<double>(relmse) / kErrorUnit, 4e9);
    const T add = units > 0 ? static_cast<T>(units) : T(0);
    estimated_error = estimated_error > std::numeric_limits<T>::max() - add
                          ? std::numeric_limits<T>::max()
                          : T(estimated_error + add);
  }
  template <typename U>
  BasicEffectCounts& operator+=(const BasicEffectCounts<U>& o) {
    points += o.points, refined += o.refined, rays += o.rays;
    max_rays_per_point = std::max(max_rays_per_point, o.max_rays_per_point);
    estimated_error += o.estimated_error;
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

// The sum of a few pixels' counts (a camera packet's), the same as adding them with +=.
// Plain code for the compiler's vectoriser: a pixel's counts are read field by field from
// its bytes (30 uint32 in a row), and every field is both summed and maximised, so an Add
// is a few vector adds and maxima straight from the pixel's memory, with the running sums
// in registers; Sum() takes the maxima where the counts want a maximum
// (max_rays_per_point). Few pixels only: the sums are 32-bit like the pixels'.
class PixelCountsSum {
 public:
  void Add(const PixelCounts& pixel) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(&pixel);
    for (size_t i = 0; i < kFields; ++i) {
      uint32_t field;
      std::memcpy(&field, bytes + i * sizeof(field), sizeof(field));
      sums_[i] += field;
      maxima_[i] = std::max(maxima_[i], field);
    }
  }

  PixelCounts Sum() const {
    PixelCounts sum = std::bit_cast<PixelCounts>(sums_);
    const PixelCounts maxima = std::bit_cast<PixelCounts>(maxima_);
    for (int e = 0; e < kEffectCount; ++e)
      sum.effects[e].max_rays_per_point = maxima.effects[e].max_rays_per_point;
    return sum;
  }

 private:
  static constexpr size_t kFields = sizeof(PixelCounts) / sizeof(uint32_t);
  using Fields = std::array<uint32_t, kFields>;
  static_assert(sizeof(Fields) == sizeof(PixelCounts) && std::is_trivially_copyable_v<PixelCounts>,
                "PixelCounts is 32-bit fields only");

  Fields sums_{};
  Fields maxima_{};
};

}  // namespace adaptrace
