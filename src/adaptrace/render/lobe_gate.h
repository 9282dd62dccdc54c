#pragma once
// --glossy auto's gate: whether an emitter lies inside a glossy point's lobe. A small bright
// light there is a feature that few lobe samples can miss entirely and agree on missing, so
// such a point samples at least the gated count whatever its first samples say. The gate
// can only add samples.

#include <adaptrace/render/lights.h>

#include <vector>

namespace adaptrace {

// The gate's lobe: the part where its density is at least this of its peak.
inline constexpr float kLobeGateDensity = 1e-3f;
// Where no light lies within the lobe down to this of its peak density, --glossy auto
// samples the lobe alone, without MIS light samples: a light there adds at most 1e-6 of
// what it would at the lobe's peak, and the lobe's samples alone are unbiased. On fig7 that
// is most glossy points, and the same error took 18% fewer rays and about 40% less time
// (light samples cost a spherical rectangle's sampling each, and their shadow rays).
inline constexpr float kLobeOnlyDensity = 1e-6f;

// Whether some quad light shows its front to `point` within the part of the Phong lobe
// around unit `mirror` (exponent `exponent`) where the lobe's density is at least
// `density` of its peak; each light is bounded by the cone around the direction to its
// centre that holds its corners, so the test errs towards "inside".
bool EmitterInLobe(const std::vector<QuadLightCorners>& lights, const Vec3& point,
                   const Vec3& mirror, float exponent, float density = kLobeGateDensity);

}  // namespace adaptrace
