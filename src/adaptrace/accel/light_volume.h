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

// PolygonMayTouch and SphereMayTouch for many primitives against one pyramid: what depends
// on the pyramid alone (its hull, margin, face planes and their extents) is worked out once,
// and each primitive's answer is the same as those functions give. BoxMayTouch first rules
// out whole boxes of primitives: it is false only when the box lies beyond the pyramid's
// bounding box, or beyond one of its face planes or the surface plane, by more than the
// margin (so every primitive inside it would be called separate on that plane too). The
// exact tests also rule out primitives beyond the pyramid's bounding box by the margin.
class PyramidTester {
 public:
  explicit PyramidTester(const LightPyramid& pyramid);
  bool PolygonMayTouch(const Vec3* vertices, int count) const;
  bool SphereMayTouch(const Vec3& centre, float radius) const;
  bool BoxMayTouch(const Vec3& lo, const Vec3& hi) const;

  struct D3 {  // double precision (light_volume.cpp says why)
    double x = 0, y = 0, z = 0;
  };

 private:
  // The faces' normals and the hull's extent along them, not normalized (the box filter's)
  // and normalized (the exact tests'), each worked out at its first use: most pyramids are
  // ruled apart from everything by their bounding box and surface plane alone.
  struct Face {
    D3 axis;
    double norm1, lo, hi;
  };
  struct UnitFace {
    D3 axis;
    bool valid;  // false where the face is degenerate
    double lo, hi;
  };
  void FaceAxes() const;
  // The slack of a test on unnormalized face `f` of an interval [lo, hi] along it.
  double RawSlack(const Face& f, double lo, double hi) const;
  void UnitFaceAxes() const;
  // Whether box [lo, hi] is apart from the hull's bounding box by more than `slack`.
  bool OutsideBox(const D3& lo, const D3& hi, double slack) const;

  std::array<D3, 5> hull_;  // apex, then the corners
  double margin_;
  D3 surface_;             // the surface normal as given
  double surface_offset_;  // the apex along it
  D3 box_lo_, box_hi_;     // the hull's bounding box
  mutable bool faces_ready_ = false, units_ready_ = false;
  mutable std::array<Face, 5> face_;
  mutable std::array<UnitFace, 5> unit_;
};

}  // namespace adaptrace
