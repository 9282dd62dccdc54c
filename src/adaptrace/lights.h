#pragma once
// Closed forms for lights: what a shading point receives when nothing blocks the light.
// Shadow rays then only estimate visibility, which the penumbra methods rely on.

#include <adaptrace/scene_description.h>

namespace adaptrace {

// Irradiance at p (surface normal n) from an unoccluded quad light, exactly: Lambert's
// formula for a polygon, after clipping the light to the hemisphere above p. Zero when p
// sees only the light's back.
Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n);

// Whether any of the light can shine on p: p is in front of it and some corner is above
// p's horizon. Cheap; QuadLightIrradiance is zero exactly when this is false.
bool QuadLightReaches(const QuadLight& light, const Vec3& p, const Vec3& n);

// The centre (vertex average) of the part of the light above p's horizon: where a single
// shadow ray should aim when the light's own centre is below it.
Vec3 QuadLightCentreAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n);

// Point on the light for parameters (s, t) in [0,1]^2.
inline Vec3 QuadLightPoint(const QuadLight& light, float s, float t) {
  return light.corner + light.edge_u * s + light.edge_v * t;
}

}  // namespace adaptrace
