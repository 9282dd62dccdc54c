#include <adaptrace/accel/light_volume.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace adaptrace {

namespace {

// Double precision: a floor's gap to the rays' origin is a few float ulps (OffsetRayOrigin),
// which float dot products of scene-sized coordinates would lose.
using D3 = PyramidTester::D3;
D3 ToD3(const Vec3& v) { return {v.x, v.y, v.z}; }
D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(const D3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double Dot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 Cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Length(const D3& a) { return std::sqrt(Dot(a, a)); }

// The pyramid's five vertices (apex first).
std::array<D3, 5> HullOf(const LightPyramid& p) {
  std::array<D3, 5> v;
  v[0] = ToD3(p.apex);
  for (int i = 0; i < 4; ++i) v[i + 1] = ToD3(p.corners[i]);
  return v;
}

// Embree's float tests are exact to a few ulps of the coordinates; anything closer to the
// pyramid than this is taken to touch it.
double MarginOf(const std::array<D3, 5>& hull) {
  double size = 0;
  for (const D3& v : hull) size = std::max({size, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  return 1e-6 * size;
}

// The interval of the points' projections on unit axis d.
std::pair<double, double> Project(const D3* points, int count, const D3& d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < count; ++i) {
    const double s = Dot(points[i], d);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return {lo, hi};
}

// The pyramid's faces as (a, b, c) vertex triples of the hull, and its edges.
constexpr int kFaces[5][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {1, 2, 3}};
constexpr int kEdges[8][2] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {2, 3}, {3, 4}, {4, 1}};

}  // namespace

LightPyramid MakeLightPyramid(const Vec3& origin, const Vec3& normal,
                              const std::array<Vec3, 4>& corners, float ray_end) {
  LightPyramid p;
  p.apex = origin;
  p.surface_normal = normal;
  for (int i = 0; i < 4; ++i) p.corners[i] = origin + (corners[i] - origin) * ray_end;
  return p;
}

bool LightAbovePlane(const Vec3& origin, const Vec3& normal, const std::array<Vec3, 4>& corners) {
  const D3 n = ToD3(normal), o = ToD3(origin);
  for (const Vec3& c : corners)
    if (!(Dot(ToD3(c) - o, n) > 0)) return false;
  return true;
}

BoundingSphere PyramidBounds(const LightPyramid& p) {
  Vec3 lo = p.apex, hi = p.apex;
  for (const Vec3& c : p.corners) lo = Min(lo, c), hi = Max(hi, c);
  const Vec3 centre = (lo + hi) * 0.5f;
  float radius = Length(p.apex - centre);
  for (const Vec3& c : p.corners) radius = std::max(radius, Length(c - centre));
  return {centre, radius * 1.0001f + 1e-6f * MaxAbsComponent(centre)};
}

PyramidTester::PyramidTester(const LightPyramid& pyramid)
    : hull_(HullOf(pyramid)), margin_(MarginOf(hull_)) {
  surface_ = ToD3(pyramid.surface_normal);
  surface_offset_ = Dot(hull_[0], surface_);
  box_lo_ = box_hi_ = hull_[0];
  for (const D3& v : hull_) {
    box_lo_ = {std::min(box_lo_.x, v.x), std::min(box_lo_.y, v.y), std::min(box_lo_.z, v.z)};
    box_hi_ = {std::max(box_hi_.x, v.x), std::max(box_hi_.y, v.y), std::max(box_hi_.z, v.z)};
  }
}

void PyramidTester::FaceAxes() const {
  for (int i = 0; i < 5; ++i) {
    const auto& f = kFaces[i];
    const D3 axis = Cross(hull_[f[1]] - hull_[f[0]], hull_[f[2]] - hull_[f[0]]);
    face_[i].axis = axis;
    face_[i].norm1 = std::abs(axis.x) + std::abs(axis.y) + std::abs(axis.z);
    std::tie(face_[i].lo, face_[i].hi) = Project(hull_.data(), 5, axis);
  }
  faces_ready_ = true;
}

void PyramidTester::UnitFaceAxes() const {
  if (!faces_ready_) FaceAxes();
  for (int i = 0; i < 5; ++i) {
    const double length = Length(face_[i].axis);
    unit_[i].valid = length > 1e-30;
    unit_[i].axis = unit_[i].valid ? face_[i].axis * (1.0 / length) : D3{};
    std::tie(unit_[i].lo, unit_[i].hi) = Project(hull_.data(), 5, unit_[i].axis);
  }
  units_ready_ = true;
}

bool PyramidTester::OutsideBox(const D3& lo, const D3& hi, double slack) const {
  return lo.x > box_hi_.x + slack || lo.y > box_hi_.y + slack || lo.z > box_hi_.z + slack ||
         hi.x < box_lo_.x - slack || hi.y < box_lo_.y - slack || hi.z < box_lo_.z - slack;
}

double PyramidTester::RawSlack(const Face& f, double lo, double hi) const {
  // The margin along the unit axis, and the rounding of dot products at these magnitudes.
  const double scale = std::max({std::abs(lo), std::abs(hi), std::abs(f.lo), std::abs(f.hi)});
  return margin_ * f.norm1 + 1e-9 * scale;
}

bool PyramidTester::BoxMayTouch(const Vec3& lo_f, const Vec3& hi_f) const {
  const D3 lo = ToD3(lo_f), hi = ToD3(hi_f);
  // The rounding of these double-precision tests, far below the margin, at the box's scale.
  const double scale = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z), margin_ * 1e6});
  const double slack = margin_ + 1e-9 * scale;
  if (OutsideBox(lo, hi, slack)) return false;
  if (lo.x <= box_lo_.x && lo.y <= box_lo_.y && lo.z <= box_lo_.z && hi.x >= box_hi_.x &&
      hi.y >= box_hi_.y && hi.z >= box_hi_.z)
    return true;  // the box holds the whole pyramid: no plane can rule it out
  const D3 centre = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  // The box's extent along an axis: centre +- the half-sizes' reach.
  const auto reach = [&](const D3& d) {
    return half.x * std::abs(d.x) + half.y * std::abs(d.y) + half.z * std::abs(d.z);
  };
  if (Dot(centre, surface_) + reach(surface_) < surface_offset_ - 1e-9 * scale) return false;
  // The faces' axes are not unit: the slack scales with their 1-norm, at least their length.
  if (!faces_ready_) FaceAxes();
  for (const Face& f : face_) {
    const double c = Dot(centre, f.axis), r = reach(f.axis), s = slack * f.norm1;
    if (c + r < f.lo - s || f.hi < c - r - s) return false;
  }
  return true;
}

bool PyramidTester::PolygonMayTouch(const Vec3* vertices, int count) const {
  std::array<D3, 4> poly;
  for (int i = 0; i < count; ++i) poly[i] = ToD3(vertices[i]);
  // Behind the surface plane (no margin: the rays start on its positive side, off the
  // surface, by construction).
  if (Project(poly.data(), count, surface_).second < surface_offset_) return false;
  {  // beyond the pyramid's bounding box (a coordinate axis separates them)
    D3 lo = poly[0], hi = poly[0];
    for (int i = 1; i < count; ++i) {
      lo = {std::min(lo.x, poly[i].x), std::min(lo.y, poly[i].y), std::min(lo.z, poly[i].z)};
      hi = {std::max(hi.x, poly[i].x), std::max(hi.y, poly[i].y), std::max(hi.z, poly[i].z)};
    }
    if (OutsideBox(lo, hi, margin_)) return false;
  }
  // The faces' planes, first unnormalized with the slack of BoxMayTouch (cheap, and enough
  // for most), then as unit axes with the margin alone.
  if (!faces_ready_) FaceAxes();
  for (const Face& f : face_) {
    const auto [b_lo, b_hi] = Project(poly.data(), count, f.axis);
    const double s = RawSlack(f, b_lo, b_hi);
    if (b_hi < f.lo - s || f.hi < b_lo - s) return false;
  }
  const auto apart = [&](double a_lo, double a_hi, double b_lo, double b_hi) {
    return b_hi < a_lo - margin_ || a_hi < b_lo - margin_;
  };
  if (!units_ready_) UnitFaceAxes();
  for (const UnitFace& f : unit_) {
    if (!f.valid) continue;
    const auto [b_lo, b_hi] = Project(poly.data(), count, f.axis);
    if (apart(f.lo, f.hi, b_lo, b_hi)) return false;
  }
  const auto separates = [&](const D3& axis) {
    const double length = Length(axis);
    if (!(length > 1e-30)) return false;
    const D3 d = axis * (1.0 / length);
    const auto [a_lo, a_hi] = Project(hull_.data(), 5, d);
    const auto [b_lo, b_hi] = Project(poly.data(), count, d);
    return apart(a_lo, a_hi, b_lo, b_hi);
  };
  if (separates(Cross(poly[1] - poly[0], poly[2] - poly[0]))) return false;
  for (const auto& e : kEdges)
    for (int i = 0; i < count; ++i) {
      const D3 edge = poly[(i + 1) % count] - poly[i];
      if (separates(Cross(hull_[e[1]] - hull_[e[0]], edge))) return false;
    }
  return true;
}

bool PyramidTester::SphereMayTouch(const Vec3& centre, float radius) const {
  const D3 c = ToD3(centre);
  const double r = radius;
  if (Dot(c, surface_) + r < surface_offset_) return false;  // behind the surface plane
  if (OutsideBox(c - D3{r, r, r}, c + D3{r, r, r}, margin_)) return false;
  if (!faces_ready_) FaceAxes();
  for (const Face& f : face_) {  // the unnormalized face planes (the 1-norm bounds the reach)
    const double centre_along = Dot(c, f.axis), reach = r * f.norm1;
    const double s = RawSlack(f, centre_along - reach, centre_along + reach);
    if (centre_along + reach < f.lo - s || f.hi < centre_along - reach - s) return false;
  }
  const auto separates_unit = [&](const D3& d, double a_lo, double a_hi) {
    const double s = Dot(c, d);
    return s + r < a_lo - margin_ || a_hi < s - r - margin_;
  };
  const auto separates = [&](const D3& axis) {
    const double length = Length(axis);
    if (!(length > 1e-30)) return false;
    const D3 d = axis * (1.0 / length);
    const auto [a_lo, a_hi] = Project(hull_.data(), 5, d);
    return separates_unit(d, a_lo, a_hi);
  };
  // A sphere and a convex polytope are apart exactly when one of these separates them: the
  // faces' normals, and the directions from the centre to the nearest point of each edge
  // and to each vertex.
  if (!units_ready_) UnitFaceAxes();
  for (const UnitFace& f : unit_)
    if (f.valid && separates_unit(f.axis, f.lo, f.hi)) return false;
  for (const auto& e : kEdges) {
    const D3 a = hull_[e[0]], ab = hull_[e[1]] - a;
    const double t = std::clamp(Dot(c - a, ab) / std::max(Dot(ab, ab), 1e-300), 0.0, 1.0);
    if (separates(c - (a + ab * t))) return false;
  }
  for (const D3& v : hull_)
    if (separates(c - v)) return false;
  return true;
}

bool PolygonMayTouch(const LightPyramid& pyramid, const Vec3* vertices, int count) {
  return PyramidTester(pyramid).PolygonMayTouch(vertices, count);
}

bool SphereMayTouch(const LightPyramid& pyramid, const Vec3& centre, float radius) {
  return PyramidTester(pyramid).SphereMayTouch(centre, radius);
}

bool PolygonBlocksAll(const LightPyramid& pyramid, const Vec3* vertices, int count) {
  std::array<D3, 4> poly;
  for (int i = 0; i < count; ++i) poly[i] = ToD3(vertices[i]);
  const D3 normal = Cross(poly[1] - poly[0], poly[2] - poly[0]);
  const double length = Length(normal);
  if (!(length > 1e-30)) return false;
  const D3 n = normal * (1.0 / length);
  const D3 apex = ToD3(pyramid.apex);
  const double apex_side = Dot(apex - poly[0], n);
  const double margin = MarginOf(HullOf(pyramid));
  for (const Vec3& corner : pyramid.corners) {
    const D3 c = ToD3(corner);
    const double corner_side = Dot(c - poly[0], n);
    // The segment must cross the plane strictly between its ends.
    if (!(apex_side * corner_side < 0) || std::abs(apex_side) < margin ||
        std::abs(corner_side) < margin)
      return false;
    const D3 x = apex + (c - apex) * (apex_side / (apex_side - corner_side));
    // Inside every edge by the margin (the polygon is convex, wound either way).
    double sign = 0;
    for (int i = 0; i < count; ++i) {
      const D3 edge = poly[(i + 1) % count] - poly[i];
      const double side = Dot(Cross(edge, x - poly[i]), n);
      const double edge_length = Length(edge);
      if (std::abs(side) < margin * edge_length) return false;
      if (sign == 0) sign = side;
      if (side * sign < 0) return false;
    }
  }
  return true;
}

bool SphereBlocksAll(const LightPyramid& pyramid, const Vec3& centre, float radius) {
  const D3 apex = ToD3(pyramid.apex), c = ToD3(centre);
  const double r = radius, margin = MarginOf(HullOf(pyramid));
  const D3 to_centre = c - apex;
  const double distance = Length(to_centre);
  if (!(distance > r + margin)) return false;  // the apex inside or on the sphere
  const D3 axis = to_centre * (1.0 / distance);
  // The cone of directions that meet the sphere: half-angle asin(r / d); a little narrower.
  const double cos_cap = std::sqrt(std::max(0.0, 1.0 - (r * r) / (distance * distance)));
  const double cos_limit = std::min(1.0, cos_cap + 1e-6);
  // The light's plane: the sphere must lie wholly on the apex's side of it.
  const D3 c0 = ToD3(pyramid.corners[0]);
  D3 n = Cross(ToD3(pyramid.corners[1]) - c0, ToD3(pyramid.corners[3]) - c0);
  const double n_length = Length(n);
  if (!(n_length > 1e-30)) return false;
  n = n * (1.0 / n_length);
  const double apex_side = Dot(apex - c0, n), centre_side = Dot(c - c0, n);
  if (!(apex_side * centre_side > 0) || !(std::abs(centre_side) > r + margin)) return false;
  for (const Vec3& corner : pyramid.corners) {
    const D3 d = ToD3(corner) - apex;
    const double d_length = Length(d);
    if (!(Dot(d, axis) / d_length > cos_limit)) return false;
  }
  return true;
}

}  // namespace adaptrace
