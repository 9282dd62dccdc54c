#pragma once
// Where the shadow samples of one triangle light go, as one shading point sees it: the
// triangle light's QuadLightSamples (quad_light_sampling.h), with the same two weights, so
// direct_lighting.h's estimates hold unchanged:
//
//   area         uniform over the triangle's area: weight g = cos(theta) cos(theta_light) / r^2
//   solid angle  uniform over the solid angle of the part above the point's horizon (Arvo's
//                spherical triangle, or a fan of two where the horizon cuts the triangle):
//                weight cos(theta) Omega / A
//
// TriangleQuadtreePoint is the map SQM uses instead (by area): the four quadrants of the unit
// square go to the triangle's four midpoint sub-triangles, recursively, so SQM's quadrants
// are sub-triangles of a quarter of the area each.

#include <adaptrace/render/lights.h>
#include <adaptrace/render/quad_light_sampling.h>
#include <adaptrace/render/spherical_triangle.h>
#include <adaptrace/scene/render_settings.h>

#include <array>
#include <optional>

namespace adaptrace {

// The point of triangle (a, b, c) for u in [0, 1)^2, uniform by area: u's quadrant picks a
// midpoint sub-triangle (0: at a, 1: at b, 2: at c, 3: the middle one), u is stretched over
// the quadrant and the rule repeats for a few levels; then the square-root map.
Vec3 TriangleQuadtreePoint(const std::array<Vec3, 3>& triangle, Vec2 u);
// The plain square-root map: barycentrics (1 - sqrt(u.x), sqrt(u.x) (1 - u.y), sqrt(u.x) u.y).
Vec3 TrianglePoint(const std::array<Vec3, 3>& triangle, Vec2 u);

class TriangleLightSamples {
 public:
  // The light seen from `point` (normal `normal`); the light reaches the point
  // (TriangleLightReaches).
  TriangleLightSamples(const TriangleLightGeometry& light, const Vec3& point, const Vec3& normal,
                       LightSampling sampling);

  bool by_solid_angle() const { return shape_ == Shape::kTriangles; }
  LightTarget At(Vec2 u) const;
  // The density of At's samples with respect to solid angle at `target`, seen along unit
  // `direction` (1 / Omega by solid angle, r^2 / (A cos(theta_light)) by area).
  float SolidAnglePdf(const Vec3& target, const Vec3& direction) const;
  double solid_angle() const { return solid_angle_; }
  const TriangleLightGeometry& light() const { return *light_; }

 private:
  enum class Shape : uint8_t { kArea, kTriangles };
  void SetAreaSolidAngle();
  static constexpr double kSmallestSolidAngle = 1e-7;  // as QuadLightSamples

  const TriangleLightGeometry* light_;
  Vec3 point_, normal_;
  Shape shape_ = Shape::kArea;
  float weight_scale_ = 0;  // Omega / A
  float inverse_solid_angle_ = 0;
  std::array<std::optional<SphericalTriangle>, 2> triangles_;
  double first_solid_angle_ = 0;  // of triangles_[0]
  int triangle_count_ = 0;
  double solid_angle_ = 0;
};

// Where a ray from p along d meets the triangle light's front: the point, or nothing.
std::optional<Vec3> TriangleLightFrontHit(const TriangleLightGeometry& light, const Vec3& p,
                                          const Vec3& d);

}  // namespace adaptrace
