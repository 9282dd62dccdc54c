#pragma once
// Rays shot, by kind. Kept per pixel in the film and summed for the stats, so the
// per-pixel maps and the totals can never disagree.

#include <cstdint>

namespace adaptrace {

struct RayCounts {
  uint64_t camera = 0;
  uint64_t shadow = 0;
  uint64_t reflection = 0;
  uint64_t refraction = 0;

  uint64_t total() const { return camera + shadow + reflection + refraction; }
  RayCounts& operator+=(const RayCounts& o) {
    camera += o.camera, shadow += o.shadow, reflection += o.reflection, refraction += o.refraction;
    return *this;
  }
};

}  // namespace adaptrace
