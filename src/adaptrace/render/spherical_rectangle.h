#pragma once
// Sampling a rectangle uniformly in the solid angle it subtends at a point (Urena, Fajardo
// and King, "An Area-Preserving Parametrization for Spherical Rectangles", 2013). A sample's
// pdf is 1 / solid angle with respect to solid angle, so a shadow ray's weight is the same
// for every sample: the noise of area sampling's cos / r^2 factor is gone, and a stratified
// (u, v) pattern stays stratified over the light as the point sees it.
//
// Worked in double: the solid angle of a far, small light is a small difference of angles
// near 2 pi.

#include <adaptrace/util/random.h>
#include <adaptrace/util/vecmath.h>

namespace adaptrace {

// Whether corner + s edge_u + t edge_v is a rectangle (edges at right angles, to rounding).
bool IsRectangle(const Vec3& edge_u, const Vec3& edge_v);

class SphericalRectangle {
 public:
  // The rectangle corner + s edge_u + t edge_v (s, t in [0, 1]; a rectangle: IsRectangle) as
  // seen from `origin`, from either side.
  SphericalRectangle(const Vec3& origin, const Vec3& corner, const Vec3& edge_u,
                     const Vec3& edge_v);

  // The solid angle, in steradians; 0 when the origin is in the rectangle's plane.
  double solid_angle() const { return solid_angle_; }
  // The point of the rectangle for (u, v) in [0, 1)^2: u sweeps solid angle across edge_u,
  // v across edge_v. Equal areas of (u, v) go to equal solid angles.
  Vec3 Sample(Vec2 u) const;

 private:
  // The origin and the local frame: x along edge_u, y along edge_v, z towards the plane's
  // far side, so the rectangle lies at z = z0 < 0 in it.
  Vec3 origin_;
  Vec3 x_axis_, y_axis_, z_axis_;
  double x0_, x1_, y0_, y1_, z0_;
  double b0_, b1_, k_;  // from the edges' planes: the sampling of u below
  double solid_angle_ = 0;
};

}  // namespace adaptrace
