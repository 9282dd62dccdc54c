#pragma once
// --glossy auto's gate: whether an emitter lies inside a glossy point's lobe. A small bright
// light there is a feature that few lobe samples can miss entirely and agree on missing, so
// such a point samples at least the gated count whatever its first samples say. The gate
// can only add samples.

#include <adaptrace/render/lights.h>

#include <vector>

namespace adaptrace {

// Whether some quad light shows its front to `point` within the part of the Phong lobe
// around unit `mirror` (exponent `exponent`) where the lobe's density is at least
// kLobeGateDensity of its peak; each light is bounded by the cone around the direction to
// its centre that holds its corners, so the test errs towards "inside".
inline constexpr float kLobeGateDensity = 1e-3f;
bool EmitterInLobe(const std::vector<QuadLightCorners>& lights, const Vec3& point,
                   const Vec3& mirror, float exponent);

}  // namespace adaptrace
