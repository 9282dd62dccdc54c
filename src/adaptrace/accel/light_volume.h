#pragma once
// The volume that a shading point's shadow rays to a quad light sweep: the pyramid with its
// apex at the rays' origin and its base on the light (every point of the light, pulled in
// as far as the rays stop short of it). A primitive that lies wholly outside the pyramid
// cannot block any of those rays, whatever the samples; a light whose pyramid is empty is
// certainly fully visible (`--shadows auto`'s certificate).
//
// The tests here separate a primitive from the pyramid with a plane (the separating axis
// theorem), in double precision, with a small margin that only ever says "may touch": a
// false "touches" costs samples, a false "separate" would lose a shadow, so every doubt goes
// to "touches".

#include <adaptrace/util/vecmath.h>

#include <array>

namespace adaptrace {

struct LightPyramid {
  Vec3 apex;                    // the shadow rays' origin
  std::array<Vec3, 4> corners;  // the light's corners in winding order, pulled towards apex
  // The plane through the apex with this normal has the whole pyramid on its positive side
  // (the shading point's surface, when the light is wholly above its horizon): primitives
  // behind it cannot reach the rays.
  Vec3 surface_normal;
};

// The pyramid of shadow rays from `origin` to the quad light with corners `corners` that
// stop at `ray_end` of the way (kShadowRayEnd); `normal` is the shading normal. Valid only
// when every corner is above the plane through `origin` with that normal (LightAbovePlane).
LightPyramid MakeLightPyramid(const Vec3& origin, const Vec3& normal,
                              const std::array<Vec3, 4>& corners, float ray_end);
// Whether every corner is strictly on the positive side of the plane through `origin`.
bool LightAbovePlane(const Vec3& origin, const Vec3& normal, const std::array<Vec3, 4>& corners);

// A sphere that contains the pyramid (the query domain of a BVH traversal).
struct BoundingSphere {
  Vec3 centre;
  float radius;
};
BoundingSphere PyramidBounds(const LightPyramid& pyramid);

// Whether a convex polygon (a triangle or a quad, `count` vertices) may touch the pyramid:
// false only when a separating plane was found.
bool PolygonMayTouch(const LightPyramid& pyramid, const Vec3* vertices, int count);
// The same for a sphere.
bool SphereMayTouch(const LightPyramid& pyramid, const Vec3& centre, float radius);

// The other certificate, of the umbra: whether one convex primitive blocks every shadow ray
// in the pyramid. For a convex polygon that holds when the rays to the four corners all
// cross it well inside its edges (the central projection of the light onto the polygon's
// plane is then the convex hull of four points inside it); for a sphere when the four
// corners' directions are well inside the cone of directions that meet it and the sphere
// lies wholly between the apex and the light.
bool PolygonBlocksAll(const LightPyramid& pyramid, const Vec3* vertices, int count);
bool SphereBlocksAll(const LightPyramid& pyramid, const Vec3& centre, float radius);

}  // namespace adaptrace
