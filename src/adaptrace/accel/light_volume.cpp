#include <adaptrace/accel/light_volume.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace adaptrace {

namespace {

// Double precision: a floor's gap to the rays' origin is a few float ulps (OffsetRayOrigin),
// which float dot products of scene-sized coordinates would lose.
struct D3 {
  double x = 0, y = 0, z = 0;
  D3() = default;
  D3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  explicit D3(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
  D3 operator-(const D3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  D3 operator+(const D3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  D3 operator*(double s) const { return {x * s, y * s, z * s}; }
};
double Dot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 Cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Length(const D3& a) { return std::sqrt(Dot(a, a)); }

// The pyramid's five vertices (apex first), its size for the margin.
struct Hull {
  std::array<D3, 5> v;
  double margin;
};

Hull HullOf(const LightPyramid& p) {
  Hull h;
  h.v[0] = D3(p.apex);
  double size = 0;
  for (int i = 0; i < 4; ++i) h.v[i + 1] = D3(p.corners[i]);
  for (const D3& v : h.v) size = std::max({size, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  // Embree's float tests are exact to a few ulps of the coordinates; anything closer to the
  // pyramid than this is taken to touch it.
  h.margin = 1e-6 * size;
  return h;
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

// Whether the pyramid is wholly on the positive side of the surface plane and `points`
// wholly on its negative side (no margin: the rays start on the positive side, off the
// surface, by construction).
bool BehindSurface(const LightPyramid& p, const D3* points, int count) {
  const D3 n(p.surface_normal);
  const double o = Dot(D3(p.apex), n);
  return Project(points, count, n).second < o;
}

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
  const D3 n(normal), o(origin);
  for (const Vec3& c : corners)
    if (!(Dot(D3(c) - o, n) > 0)) return false;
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

bool PolygonMayTouch(const LightPyramid& pyramid, const Vec3* vertices, int count) {
  std::array<D3, 4> poly;
  for (int i = 0; i < count; ++i) poly[i] = D3(vertices[i]);
  if (BehindSurface(pyramid, poly.data(), count)) return false;
  const Hull hull = HullOf(pyramid);
  const auto separates = [&](const D3& axis) {
    const double length = Length(axis);
    if (!(length > 1e-30)) return false;
    const D3 d = axis * (1.0 / length);
    const auto [a_lo, a_hi] = Project(hull.v.data(), 5, d);
    const auto [b_lo, b_hi] = Project(poly.data(), count, d);
    return b_hi < a_lo - hull.margin || a_hi < b_lo - hull.margin;
  };
  for (const auto& f : kFaces)
    if (separates(Cross(hull.v[f[1]] - hull.v[f[0]], hull.v[f[2]] - hull.v[f[0]]))) return false;
  if (separates(Cross(poly[1] - poly[0], poly[2] - poly[0]))) return false;
  for (const auto& e : kEdges)
    for (int i = 0; i < count; ++i) {
      const D3 edge = poly[(i + 1) % count] - poly[i];
      if (separates(Cross(hull.v[e[1]] - hull.v[e[0]], edge))) return false;
    }
  return true;
}

bool SphereMayTouch(const LightPyramid& pyramid, const Vec3& centre, float radius) {
  const D3 c(centre);
  const double r = radius;
  {  // behind the surface plane
    const D3 n(pyramid.surface_normal);
    if (Dot(c, n) + r < Dot(D3(pyramid.apex), n)) return false;
  }
  const Hull hull = HullOf(pyramid);
  const auto separates = [&](const D3& axis) {
    const double length = Length(axis);
    if (!(length > 1e-30)) return false;
    const D3 d = axis * (1.0 / length);
    const auto [a_lo, a_hi] = Project(hull.v.data(), 5, d);
    const double s = Dot(c, d);
    return s + r < a_lo - hull.margin || a_hi < s - r - hull.margin;
  };
  // A sphere and a convex polytope are apart exactly when one of these separates them: the
  // faces' normals, and the directions from the centre to the nearest point of each edge
  // and to each vertex.
  for (const auto& f : kFaces)
    if (separates(Cross(hull.v[f[1]] - hull.v[f[0]], hull.v[f[2]] - hull.v[f[0]]))) return false;
  for (const auto& e : kEdges) {
    const D3 a = hull.v[e[0]], ab = hull.v[e[1]] - a;
    const double t = std::clamp(Dot(c - a, ab) / std::max(Dot(ab, ab), 1e-300), 0.0, 1.0);
    if (separates(c - (a + ab * t))) return false;
  }
  for (const D3& v : hull.v)
    if (separates(c - v)) return false;
  return true;
}

bool PolygonBlocksAll(const LightPyramid& pyramid, const Vec3* vertices, int count) {
  std::array<D3, 4> poly;
  for (int i = 0; i < count; ++i) poly[i] = D3(vertices[i]);
  const D3 normal = Cross(poly[1] - poly[0], poly[2] - poly[0]);
  const double length = Length(normal);
  if (!(length > 1e-30)) return false;
  const D3 n = normal * (1.0 / length);
  const D3 apex(pyramid.apex);
  const double apex_side = Dot(apex - poly[0], n);
  const double margin = HullOf(pyramid).margin;
  for (const Vec3& corner : pyramid.corners) {
    const D3 c(corner);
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
  const D3 apex(pyramid.apex), c(centre);
  const double r = radius, margin = HullOf(pyramid).margin;
  const D3 to_centre = c - apex;
  const double distance = Length(to_centre);
  if (!(distance > r + margin)) return false;  // the apex inside or on the sphere
  const D3 axis = to_centre * (1.0 / distance);
  // The cone of directions that meet the sphere: half-angle asin(r / d); a little narrower.
  const double cos_cap = std::sqrt(std::max(0.0, 1.0 - (r * r) / (distance * distance)));
  const double cos_limit = std::min(1.0, cos_cap + 1e-6);
  // The light's plane: the sphere must lie wholly on the apex's side of it.
  const D3 c0(pyramid.corners[0]);
  D3 n = Cross(D3(pyramid.corners[1]) - c0, D3(pyramid.corners[3]) - c0);
  const double n_length = Length(n);
  if (!(n_length > 1e-30)) return false;
  n = n * (1.0 / n_length);
  const double apex_side = Dot(apex - c0, n), centre_side = Dot(c - c0, n);
  if (!(apex_side * centre_side > 0) || !(std::abs(centre_side) > r + margin)) return false;
  for (const Vec3& corner : pyramid.corners) {
    const D3 d = D3(corner) - apex;
    const double d_length = Length(d);
    if (!(Dot(d, axis) / d_length > cos_limit)) return false;
  }
  return true;
}

}  // namespace adaptrace
