#pragma once
// Sampling a triangle uniformly in the solid angle it subtends at a point (Arvo, "Stratified
// Sampling of Spherical Triangles", 1995): pdf 1 / solid angle. Like SphericalRectangle, the
// map from (u, v) is area-preserving, so stratified (u, v) stay stratified on the light. For
// triangle lights and lights that are parallelograms but not rectangles (two triangles).
//
// Worked in double, for far and small triangles.

#include <adaptrace/util/random.h>
#include <adaptrace/util/vecmath.h>

namespace adaptrace {

class SphericalTriangle {
 public:
  // The triangle a, b, c seen from `origin` (either side, either winding).
  SphericalTriangle(const Vec3& origin, const Vec3& a, const Vec3& b, const Vec3& c);

  // In steradians; 0 when the origin is in the triangle's plane.
  double solid_angle() const { return solid_angle_; }
  // The point of the triangle for (u, v) in [0, 1)^2: u picks the sub-triangle a, b, c' of
  // solid angle u times the whole (c' on the arc from a to c), v a point on the arc from b
  // to c'.
  Vec3 Sample(Vec2 u) const;

 private:
  struct Direction {
    double x, y, z;
  };
  Vec3 origin_, a_, b_, c_;  // the triangle, for intersecting the sampled direction
  Direction ua_{}, ub_{}, uc_{};  // the vertices as unit directions from the origin
  double alpha_ = 0;         // the spherical triangle's angle at a
  double cos_c_ = 0;         // cosine of the arc a-b
  double solid_angle_ = 0;
};

}  // namespace adaptrace
