#pragma once
// Counts of what a render did. Per pixel (32-bit, in the film, so heatmaps are exact) and
// in total (64-bit, summed from the film, so maps and totals never disagree).

#include <adaptrace/render_settings.h>

#include <algorithm>
#include <array>
#include <cstdint>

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

  BasicEffectCounts<T>& effect(Effect e) { return effects[static_cast<int>(e)]; }
  const BasicEffectCounts<T>& effect(Effect e) const { return effects[static_cast<int>(e)]; }
  template <typename U>
  BasicSampleCounts& operator+=(const BasicSampleCounts<U>& o) {
    rays += o.rays;
    for (int i = 0; i < kEffectCount; ++i) effects[i] += o.effects[i];
    nonfinite += o.nonfinite;
    return *this;
  }
};

using RayCounts = BasicRayCounts<uint64_t>;
using PixelCounts = BasicSampleCounts<uint32_t>;   // one pixel
using RenderCounts = BasicSampleCounts<uint64_t>;  // a whole render

}  // namespace adaptrace
