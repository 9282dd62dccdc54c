#pragma once
// The antialiasing gate of the `auto` method: whether the samples of a pixel (or two
// neighbouring pixels) saw the same surface. Colours can agree across an edge by chance,
// and a few samples can all miss a thin object; what the samples hit cannot lie that way.
// A pixel whose samples saw different surfaces, or whose first sample saw another surface
// than a neighbour's (an object ends near the pixel: a near miss), is gated: it samples on
// to the gated floor however flat its colours look. The gate can only add samples.

#include <adaptrace/util/vecmath.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

// What one camera sample hit, as far as the gate cares.
struct SurfaceKey {
  bool hit = false;
  int material = -1;
  int light = -1;      // the emitter hit, or -1
  Vec3 normal{0.0f};   // geometric, unit
  float distance = 0;  // along the ray
};

// Thresholds: normals more than about 25 degrees apart, or distances more than 25% apart,
// are different surfaces (a crease, or one object in front of another).
inline constexpr float kSameSurfaceCosine = 0.9f;
inline constexpr float kSameSurfaceDistanceRatio = 1.25f;

inline bool SameSurface(const SurfaceKey& a, const SurfaceKey& b) {
  if (a.hit != b.hit) return false;
  if (!a.hit) return true;  // both see the background
  if (a.material != b.material || a.light != b.light) return false;
  if (Dot(a.normal, b.normal) < kSameSurfaceCosine) return false;
  const float near = std::min(a.distance, b.distance), far = std::max(a.distance, b.distance);
  return far <= kSameSurfaceDistanceRatio * near;
}

// A pixel's samples so far: the first one's surface, and whether any other differed.
class SurfaceGate {
 public:
  void Add(const SurfaceKey& key) {
    if (!any_) {
      first_ = key;
      any_ = true;
    } else if (!differs_ && !SameSurface(first_, key)) {
      differs_ = true;
    }
  }
  bool Differs() const { return differs_; }
  bool Empty() const { return !any_; }
  const SurfaceKey& first() const { return first_; }

 private:
  SurfaceKey first_;
  bool any_ = false;
  bool differs_ = false;
};

}  // namespace adaptrace
