#include <adaptrace/render/spherical_triangle.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {
struct V {
  double x, y, z;
};
V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V operator*(double s, V a) { return {s * a.x, s * a.y, s * a.z}; }
double Dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V Cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V Normalised(V a) { return (1.0 / std::sqrt(Dot(a, a))) * a; }
V Of(const Vec3& v) { return {v.x, v.y, v.z}; }
// The part of `v` orthogonal to the unit vector `axis`, normalised.
V Orthogonal(V v, V axis) { return Normalised(v - Dot(v, axis) * axis); }
// The angle at vertex p of the spherical triangle p, q, r: between the great circles p-q and
// p-r.
double VertexAngle(V p, V q, V r) {
  const V n_pq = Cross(p, q), n_pr = Cross(p, r);
  return std::atan2(std::sqrt(Dot(Cross(n_pq, n_pr), Cross(n_pq, n_pr))), Dot(n_pq, n_pr));
}
}  // namespace

SphericalTriangle::SphericalTriangle(const Vec3& origin, const Vec3& a, const Vec3& b,
                                     const Vec3& c)
    : origin_(origin), a_(a), b_(b), c_(c) {
  const V o = Of(origin), da = Of(a) - o, db = Of(b) - o, dc = Of(c) - o;
  const double triple = Dot(da, Cross(db, dc));
  if (!(std::abs(triple) > 0)) return;  // in the plane: nothing is seen
  const V A = Normalised(da), B = Normalised(db), C = Normalised(dc);
  ua_ = {A.x, A.y, A.z}, ub_ = {B.x, B.y, B.z}, uc_ = {C.x, C.y, C.z};
  // Van Oosterom and Strackee's formula: stable for small triangles, unlike the angle excess.
  solid_angle_ =
      2 * std::atan2(std::abs(Dot(A, Cross(B, C))), 1 + Dot(A, B) + Dot(B, C) + Dot(C, A));
  alpha_ = VertexAngle(A, B, C);
  cos_c_ = Dot(A, B);
}

Vec3 SphericalTriangle::Sample(Vec2 u) const {
  const V A{ua_.x, ua_.y, ua_.z}, B{ub_.x, ub_.y, ub_.z}, C{uc_.x, uc_.y, uc_.z};
  // The sub-triangle A, B, C' of solid angle u.x times the whole: where C' lies on the arc
  // from A to C.
  const double area = u.x * solid_angle_;
  const double s = std::sin(area - alpha_), t = std::cos(area - alpha_);
  const double uu = t - std::cos(alpha_);
  const double vv = s + std::sin(alpha_) * cos_c_;
  const double denominator = (vv * s + uu * t) * std::sin(alpha_);
  double q = denominator != 0 ? ((vv * t - uu * s) * std::cos(alpha_) - vv) / denominator : 1.0;
  q = std::clamp(q, -1.0, 1.0);
  const V c_prime = q * A + std::sqrt(std::max(0.0, 1 - q * q)) * Orthogonal(C, A);
  // Then a point on the arc from B to C', uniform in the cosine of its distance from B.
  const double z = 1 - u.y * (1 - Dot(c_prime, B));
  const double zc = std::clamp(z, -1.0, 1.0);
  const V direction = zc * B + std::sqrt(std::max(0.0, 1 - zc * zc)) * Orthogonal(c_prime, B);
  // Where that direction meets the triangle's plane.
  const V o = Of(origin_), pa = Of(a_);
  const V normal = Cross(Of(b_) - pa, Of(c_) - pa);
  const double distance = Dot(pa - o, normal) / Dot(direction, normal);
  const V p = o + distance * direction;
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

}  // namespace adaptrace
