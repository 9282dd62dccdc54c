#pragma once
// A shading point's frame from what a hit gives: towards the viewer, the face normal turned
// towards the viewer, the shading normal to its side, and where leaving rays start
// (OffsetRayOrigin). Written once over F: float for one point (Integrator::BeginSurface), lanes
// for a packet's (packets/packet_shading.cpp), with the same bits.

#include <adaptrace/accel/ray.h>
#include <adaptrace/util/lane_math.h>

namespace adaptrace {

template <class F>
struct SurfaceFrame {
  F wo[3];      // towards the viewer
  F face[3];    // the face normal, on the viewer's side (surfaces are two-sided)
  F normal[3];  // the shading normal, on the face normal's side
  F origin[3];  // where rays leaving the point start: pushed off along the face normal
};

// `direction` the ray's; `geometric`, `shading`, `point` and `scale` the hit's (SurfaceHit).
template <class F>
inline SurfaceFrame<F> SetUpSurface(const F* direction, const F* geometric, const F* shading,
                                    const F* point, F scale) {
  const auto dot = [](const F* a, const F* b) { return Dot3(a[0], a[1], a[2], b[0], b[1], b[2]); };
  SurfaceFrame<F> s;
  const F d[3] = {-direction[0], -direction[1], -direction[2]};
  const F inverse_length = F(1.0f) / Sqrt(dot(d, d));
  for (int c = 0; c < 3; ++c) s.wo[c] = d[c] * inverse_length;
  const auto front = dot(geometric, s.wo) >= F(0.0f);
  for (int c = 0; c < 3; ++c) s.face[c] = Select(front, geometric[c], -geometric[c]);
  const auto flip = dot(shading, s.face) < F(0.0f);
  for (int c = 0; c < 3; ++c) s.normal[c] = Select(flip, -shading[c], shading[c]);
  // OffsetRayOrigin(hit, face, face)
  const F distance = F(kRayOffsetPerScale) * scale + F(1e-30f);
  const auto outward = dot(s.face, s.face) >= F(0.0f);
  for (int c = 0; c < 3; ++c) {
    const F offset = s.face[c] * distance;
    s.origin[c] = Select(outward, point[c] + offset, point[c] - offset);
  }
  return s;
}

}  // namespace adaptrace
