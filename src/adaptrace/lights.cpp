#include <adaptrace/lights.h>

#include <array>

namespace adaptrace {

namespace {

// Sutherland-Hodgman clip of a polygon (points relative to the shading point) to the
// half-space n . x >= 0. A quad clipped by one plane has at most 5 vertices.
int ClipToHemisphere(const std::array<Vec3, 4>& in, const Vec3& n, std::array<Vec3, 5>& out) {
  int count = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % 4];
    const float da = Dot(a, n), db = Dot(b, n);
    if (da >= 0) out[count++] = a;
    if ((da >= 0) != (db >= 0)) out[count++] = a + (b - a) * (da / (da - db));
  }
  return count;
}

}  // namespace

Rgb QuadLightIrradiance(const QuadLight& light, const Vec3& p, const Vec3& n) {
  const Vec3 light_normal = Cross(light.edge_u, light.edge_v);
  // The light emits only from its front (towards edge_u x edge_v).
  if (Dot(p - light.corner, light_normal) <= 0) return Rgb(0.0f);
  const std::array<Vec3, 4> corners = {light.corner - p, light.corner + light.edge_u - p,
                                       light.corner + light.edge_u + light.edge_v - p,
                                       light.corner + light.edge_v - p};
  std::array<Vec3, 5> clipped;
  const int count = ClipToHemisphere(corners, n, clipped);
  if (count < 3) return Rgb(0.0f);
  // Lambert: E = L/2 * sum over edges of angle(v_i, v_i+1) * n . unit(v_i x v_i+1).
  float sum = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3 a = Normalize(clipped[i]);
    const Vec3 b = Normalize(clipped[(i + 1) % count]);
    const Vec3 c = Cross(a, b);
    const float sin_angle = Length(c);
    if (sin_angle < 1e-12f) continue;
    const float angle = std::atan2(sin_angle, Dot(a, b));
    sum += angle * Dot(n, c) / sin_angle;
  }
  // The corner order winds clockwise seen from the lit side, which makes the sum negative.
  return light.radiance * (0.5f * std::abs(sum));
}

}  // namespace adaptrace
