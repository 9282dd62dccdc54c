#include <adaptrace/render/spherical_rectangle.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {
struct Vec3d {
  double x, y, z;
};
Vec3d Cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d Normalized(const Vec3d& v) {
  const double inverse = 1.0 / std::sqrt(Dot(v, v));
  return {v.x * inverse, v.y * inverse, v.z * inverse};
}
// The angle between two great circles' planes, from their unit normals.
double InteriorAngle(const Vec3d& a, const Vec3d& b) {
  return std::acos(std::clamp(-Dot(a, b), -1.0, 1.0));
}
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

bool IsRectangle(const Vec3& edge_u, const Vec3& edge_v) {
  return std::abs(Dot(edge_u, edge_v)) <= 1e-5f * Length(edge_u) * Length(edge_v);
}

SphericalRectangle::SphericalRectangle(const Vec3& origin, const Vec3& corner, const Vec3& edge_u,
                                       const Vec3& edge_v)
    : origin_(origin) {
  const float length_u = Length(edge_u), length_v = Length(edge_v);
  x_axis_ = edge_u / length_u;
  y_axis_ = edge_v / length_v;
  z_axis_ = Cross(x_axis_, y_axis_);
  const Vec3 d = corner - origin;
  z0_ = Dot(d, z_axis_);
  if (z0_ > 0) {  // look at the rectangle from the side the origin is on
    z0_ = -z0_;
    z_axis_ = -z_axis_;
  }
  x0_ = Dot(d, x_axis_);
  y0_ = Dot(d, y_axis_);
  x1_ = x0_ + length_u;
  y1_ = y0_ + length_v;
  b0_ = b1_ = k_ = 0;
  if (!(z0_ < 0)) return;  // in the plane (or not a number): nothing is seen
  // The corners from the origin, and the unit normals of the planes through the origin and
  // each edge; the solid angle is the spherical quadrilateral's angle excess.
  const Vec3d v00{x0_, y0_, z0_}, v01{x0_, y1_, z0_}, v10{x1_, y0_, z0_}, v11{x1_, y1_, z0_};
  const Vec3d n0 = Normalized(Cross(v00, v10)), n1 = Normalized(Cross(v10, v11));
  const Vec3d n2 = Normalized(Cross(v11, v01)), n3 = Normalized(Cross(v01, v00));
  const double g0 = InteriorAngle(n0, n1), g1 = InteriorAngle(n1, n2);
  const double g2 = InteriorAngle(n2, n3), g3 = InteriorAngle(n3, n0);
  b0_ = n0.z;
  b1_ = n2.z;
  k_ = kTwoPi - g2 - g3;
  solid_angle_ = std::max(0.0, g0 + g1 - k_);
}

Vec3 SphericalRectangle::Sample(Vec2 u) const {
  // u: the solid angle swept from the x0 edge, inverted for the x where it is reached.
  const double au = u.x * solid_angle_ + k_;
  const double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
  double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + b0_ * b0_);
  cu = std::clamp(cu, -1.0, 1.0);
  double xu = -(cu * z0_) / std::max(std::sqrt(1.0 - cu * cu), 1e-300);
  xu = std::clamp(xu, x0_, x1_);
  // v: uniform in the height h (the sine of the elevation) along that x's great circle.
  const double dist = std::sqrt(xu * xu + z0_ * z0_);
  const double h0 = y0_ / std::sqrt(dist * dist + y0_ * y0_);
  const double h1 = y1_ / std::sqrt(dist * dist + y1_ * y1_);
  const double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const double yv = hv2 < 1 - 1e-12 ? hv * dist / std::sqrt(1 - hv2) : y1_;
  const double yc = std::clamp(yv, y0_, y1_);
  return origin_ + x_axis_ * static_cast<float>(xu) + y_axis_ * static_cast<float>(yc) +
         z_axis_ * static_cast<float>(z0_);
}

}  // namespace adaptrace
