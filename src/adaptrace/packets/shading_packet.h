#pragma once
// The shading points of a packet's lanes as coordinate arrays: Integrator::ShadePacket makes
// them all at once (BeginSurfaces), and the packet direct light reads them as vectors.

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/accel/ray.h>
#include <adaptrace/render/direct_lighting.h>

namespace adaptrace {

// Lanes that are not surfaces (or past the packet's count) hold finite stand-ins and no
// material. Trivial, as RayPacket.
struct ShadingPacket {
  static constexpr int kLanes = Accelerator::kPacketSize;
  Vec3Lanes point, normal, origin, wo;  // as in ShadingPoint
  alignas(32) float time[kLanes];
  const Material* material[kLanes];

  ShadingPoint operator[](int i) const {
    return {point[i], normal[i], origin[i], wo[i], material[i], time[i]};
  }
};

}  // namespace adaptrace
