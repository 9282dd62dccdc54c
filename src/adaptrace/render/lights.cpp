#include <adaptrace/render/lights.h>

#include <array>

namespace adaptrace {

namespace {

// Sutherland-Hodgman clip of a polygon (points relative to the shading point) to the
// half-space n . x >= 0. A polygon of N vertices clipped by one plane has at most N + 1.
template <size_t N>
int ClipToHemisphere(const std::array<Vec3, N>& in, const Vec3& n, std::array<Vec3, N + 1>& out) {
  int count = 0;
  for (int i = 0; i < static_cast<int>(N); ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % N];
    const float da = Dot(a, n), db = Dot(b, n);
    if (da >= 0) out[count++] = a;
    if ((da >= 0) != (db >= 0)) out[count++] = a + (b - a) * (da / (da - db));
  }
  return count;
}

// atan2(y, x) for y >= 0 within 1e-5 rad: the Abramowitz & Stegun 4.4.49 polynomial on
// [0, 1] folded to the half plane (docs/benchmarks.md: why not libm's atan2f).
float FastAtan2NonNegativeY(float y, float x) {
  const float ax = std::abs(x);
  const float ratio = std::min(ax, y) / std::max(ax, y);
  const float r2 = ratio * ratio;
  float angle =
      ratio *
      (0.9998660f + r2 * (-0.3302995f + r2 * (0.1801410f + r2 * (-0.0851330f + r2 * 0.0208351f))));
  if (y > ax) angle = 0.5f * kPi - angle;
  return x < 0 ? kPi - angle : angle;
}

// Lambert's polygon formula over vertices given relative to the shading point.
template <size_t N>
float PolygonFormFactorSum(const std::array<Vec3, N>& vertices, int count, const Vec3& n) {
  std::array<Vec3, N> unit;
  for (int i = 0; i < count; ++i) unit[i] = Normalize(vertices[i]);
  float sum = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3& a = unit[i];
    const Vec3& b = unit[i + 1 < count ? i + 1 : 0];
    const Vec3 c = Cross(a, b);
    const float sin_angle = Length(c);
    if (sin_angle < 1e-12f) continue;
    sum += FastAtan2NonNegativeY(sin_angle, Dot(a, b)) * Dot(n, c) / sin_angle;
  }
  return sum;
}

}  // namespace

QuadLightCorners::QuadLightCorners(const QuadLight& light)
    : normal(Cross(light.edge_u, light.edge_v)),
      unit_normal(light.Normal()),
      area(light.Area()),
      radiance(light.radiance) {
  const Vec3 corners[4] = {light.corner, light.corner + light.edge_u,
                           light.corner + light.edge_u + light.edge_v, light.corner + light.edge_v};
  for (int i = 0; i < 4; ++i) x[i] = corners[i].x, y[i] = corners[i].y, z[i] = corners[i].z;
}

bool QuadLightReaches(const QuadLightCorners& light, const Vec3& p, const Vec3& n) {
  return QuadLightReachesAt(light, p.x, p.y, p.z, n.x, n.y, n.z);
}

bool QuadLightReaches(const QuadLight& light, const Vec3& p, const Vec3& n) {
  return QuadLightReaches(QuadLightCorners(light), p, n);
}

int QuadLightAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n,
                          std::array<Vec3, 5>& polygon) {
  const std::array<Vec3, 4> corners = {light.corner - p, light.corner + light.edge_u - p,
                                       light.corner + light.edge_u + light.edge_v - p,
                                       light.corner + light.edge_v - p};
  return ClipToHemisphere(corners, n, polygon);
}

Vec3 QuadLightCentreAboveHorizon(const QuadLight& light, const Vec3& p, const Vec3& n) {
  std::array<Vec3, 5> clipped;
  const int count = QuadLightAboveHorizon(light, p, n, clipped);
  if (count == 0) return light.Centre();
  Vec3 sum(0.0f);
  for (int i = 0; i < count; ++i) sum += clipped[i];
  return p + sum / static_cast<float>(count);
}

Rgb QuadLightIrradiance(const QuadLightCorners& light, const Vec3& p, const Vec3& n) {
  // The light emits only from its front (towards edge_u x edge_v).
  if (Dot(p - light.corner(0), light.normal) <= 0) return Rgb(0.0f);
  // Lambert: E = L/2 * sum over edges of angle(v_i, v_i+1) * n . unit(v_i x v_i+1), over
  // the part of the light above the horizon (usually all of it: no clipping needed).
  float sum;
  if (QuadFormFactorSumQuick(light, p, n, &sum)) return light.radiance * (0.5f * std::abs(sum));
  const std::array<Vec3, 4> corners = {light.corner(0) - p, light.corner(1) - p,
                                       light.corner(2) - p, light.corner(3) - p};
  if (Dot(corners[0], n) >= 0 && Dot(corners[1], n) >= 0 && Dot(corners[2], n) >= 0 &&
      Dot(corners[3], n) >= 0) {
    sum = PolygonFormFactorSum(corners, 4, n);
  } else {
    std::array<Vec3, 5> clipped;
    const int count = ClipToHemisphere(corners, n, clipped);
    if (count < 3) return Rgb(0.0f);
    sum = PolygonFormFactorSum(clipped, count, n);
  }
  // The corner order winds clockwise seen from the lit side, which makes the sum negative.
  return light.radiance * (0.5f * std::abs(sum));
}

SpotCone::SpotCone(const SpotLight& light) {
  constexpr float kRadians = kPi / 180;
  const float cos_inner = std::cos(light.inner_cone_degrees * kRadians);
  cos_outer = std::cos(light.outer_cone_degrees * kRadians);
  scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
  offset = -cos_outer * scale;
}

Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  return QuadLightIrradiance(QuadLightCorners(light), p, n);
}

}  // namespace adaptrace

namespace adaptrace {

TriangleLightGeometry::TriangleLightGeometry(const TriangleLight& light)
    : vertices(light.vertices),
      normal(light.Cross()),
      unit_normal(light.Normal()),
      centroid(light.Centroid()),
      area(light.Area()),
      radiance(light.radiance) {}

bool TriangleLightReaches(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n) {
  if (!(Dot(p - light.vertices[0], light.normal) > 0)) return false;
  for (const Vec3& v : light.vertices)
    if (Dot(v - p, n) > 0) return true;
  return false;
}

int TriangleLightAboveHorizon(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n,
                              std::array<Vec3, 4>& polygon) {
  const std::array<Vec3, 3> corners = {light.vertices[0] - p, light.vertices[1] - p,
                                       light.vertices[2] - p};
  return ClipToHemisphere(corners, n, polygon);
}

Vec3 TriangleLightCentreAboveHorizon(const TriangleLightGeometry& light, const Vec3& p,
                                     const Vec3& n) {
  std::array<Vec3, 4> clipped;
  const int count = TriangleLightAboveHorizon(light, p, n, clipped);
  if (count == 0) return light.centroid;
  Vec3 sum(0.0f);
  for (int i = 0; i < count; ++i) sum += clipped[i];
  return p + sum / static_cast<float>(count);
}

Rgb TriangleLightIrradiance(const TriangleLightGeometry& light, const Vec3& p, const Vec3& n) {
  if (!(Dot(p - light.vertices[0], light.normal) > 0)) return Rgb(0.0f);  // its back
  std::array<Vec3, 4> clipped;
  const int count = TriangleLightAboveHorizon(light, p, n, clipped);
  if (count < 3) return Rgb(0.0f);
  // Lambert, as for quads; the winding seen from the lit side makes the sum negative.
  return light.radiance * (0.5f * std::abs(PolygonFormFactorSum(clipped, count, n)));
}

}  // namespace adaptrace
