#pragma once
// Closed forms for lights: what a shading point receives when nothing blocks the light.
// Shadow rays then only estimate visibility, which the penumbra methods rely on.

#include <adaptrace/scene/scene_description.h>
#include <adaptrace/util/lane_math.h>

#include <algorithm>
#include <array>

namespace adaptrace {

// A quad light's corners (in winding order: corner, + edge_u, + edge_u + edge_v, + edge_v),
// normal and area, worked out once per light rather than once per shading point: the
// closed forms below and the light samples run for every point and light.
struct QuadLightCorners {
  explicit QuadLightCorners(const QuadLight& light);
  Vec3 corner(int i) const { return {x[i], y[i], z[i]}; }

  alignas(16) std::array<float, 4> x, y, z;  // one coordinate per array, for four lanes
  Vec3 normal;                               // edge_u x edge_v
  Vec3 unit_normal;                          // the same, normalised
  float area;
  Rgb radiance;
};

// Irradiance at p (surface normal n) from an unoccluded quad light, exactly: Lambert's
// formula for a polygon, after clipping the light to the hemisphere above p. Zero when p
// sees only the light's back.
Rgb QuadLightIrradiance(const QuadLightCorners& light, const Vec3& p, const Vec3& n);
Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n);
// The same at `count` points given as coordinate arrays (p = (px, py, pz), n likewise),
// four or eight at a time across SIMD lanes: bit for bit what QuadLightIrradiance gives each
// point. Defined with the lane forms (packets/quad_light_lanes.cpp).
void QuadLightIrradiancePacket(const QuadLightCorners& light, int count, const float* px,
                               const float* py, const float* pz, const float* nx, const float* ny,
                               const float* nz, Rgb* irradiance);

// QuadLightIrradiance's usual case, the light wholly above p's horizon, its four edges in
// four SIMD lanes: Lambert's sum, or false where that case does not apply (or the build has
// no lanes). Defined with the lane forms (packets/quad_light_lanes.cpp).
bool QuadFormFactorSumQuick(const QuadLightCorners& light, const Vec3& p, const Vec3& n,
                            float* sum);

// Whether any of the light can shine on p: p is in front of it and some corner is above
// p's horizon. Cheap; QuadLightIrradiance is zero exactly when this is false. F is float
// (the result a bool), or lanes of many points (a lane mask).
template <class F>
inline auto QuadLightReachesAt(const QuadLightCorners& light, F px, F py, F pz, F nx, F ny, F nz) {
  const auto above = [&](int i) {
    return Dot3(F(light.x[i]) - px, F(light.y[i]) - py, F(light.z[i]) - pz, nx, ny, nz) > F(0.0f);
  };
  const F front = Dot3(px - F(light.x[0]), py - F(light.y[0]), pz - F(light.z[0]),
                       F(light.normal.x), F(light.normal.y), F(light.normal.z));
  return And(front > F(0.0f), Or(Or(above(0), above(1)), Or(above(2), above(3))));
}
bool QuadLightReaches(const QuadLightCorners& light, const Vec3& p, const Vec3& n);
bool QuadLightReaches(const QuadLight& light, const Vec3& p, const Vec3& n);

// The part of the light above p's horizon (n . (x - p) >= 0), as a polygon of up to 5
// vertices given relative to p, in the light's winding order. Returns the vertex count (0:
// all of it below).
int QuadLightAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n,
                          std::array<Vec3, 5>& polygon);

// The centre (vertex average) of the part of the light above p's horizon: where a single
// shadow ray should aim when the light's own centre is below it.
Vec3 QuadLightCentreAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n);

// A triangle light as shading uses it, worked out once per light.
struct TriangleLightGeometry {
  explicit TriangleLightGeometry(const TriangleLight& light);
  std::array<Vec3, 3> vertices;
  Vec3 normal;       // (v1 - v0) x (v2 - v0): twice the area, towards the lit side
  Vec3 unit_normal;  // the same, normalised
  Vec3 centroid;
  float area;
  Rgb radiance;
};

// Irradiance at p (normal n) from an unoccluded triangle light, exactly: Lambert's polygon
// formula over the part above p's horizon, as QuadLightIrradiance. Zero from its back.
Rgb TriangleLightIrradiance(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n);
// Whether any of it can shine on p (p in front, some vertex above p's horizon): false exactly
// where TriangleLightIrradiance is zero.
bool TriangleLightReaches(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n);
// The part above p's horizon, relative to p, up to 4 vertices in the light's winding order;
// returns the count.
int TriangleLightAboveHorizon(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n,
                              std::array<Vec3, 4>& polygon);
// The vertex average of that part: where the hard method aims when the centroid is below the
// horizon.
Vec3 TriangleLightCentreAboveHorizon(const TriangleLightGeometry& light, const Vec3& p,
                                     const Vec3& n);

// A spot light's cone as shading uses it, worked out once per light: KHR_lights_punctual's
// falloff, t = clamp((cos_angle - cos_outer) / max(0.001, cos_inner - cos_outer), 0, 1),
// squared; cos_angle is the cosine between the axis and the direction to the lit point.
struct SpotCone {
  explicit SpotCone(const SpotLight& light);
  float Falloff(float cos_angle) const {
    const float t = std::clamp(cos_angle * scale + offset, 0.0f, 1.0f);
    return t * t;
  }
  float cos_outer;  // no light at or beyond this cosine
  float scale, offset;
};
inline float SpotFalloff(const SpotLight& light, float cos_angle) {
  return SpotCone(light).Falloff(cos_angle);
}

// Point on the light for parameters (s, t) in [0,1]^2.
inline Vec3 QuadLightPoint(const QuadLight& light, float s, float t) {
  return light.corner + light.edge_u * s + light.edge_v * t;
}

}  // namespace adaptrace
