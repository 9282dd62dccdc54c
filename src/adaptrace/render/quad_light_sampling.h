#pragma once
// Where the shadow samples of one quad light go, as one shading point sees the light
// (RenderSettings::light_sampling):
//
//   area         uniform over the light's area: pdf 1 / A; a sample's weight is the
//                irradiance integrand g = cos(theta) cos(theta_light) / r^2
//   solid angle  uniform over the solid angle of the part of the light above the point's
//                horizon: pdf 1 / Omega; a sample's weight is cos(theta) Omega / A
//
// Both weights have the same expectation, E / (L A), so direct_lighting.h's estimates hold
// unchanged for either. By solid angle no sample falls below the horizon (every sample
// counts, so N samples are exactly N rays) and the cos(theta_light) / r^2 factor, which
// varies over a near light, leaves the weights: their noise is cos(theta)'s alone.
// A rectangle wholly above the horizon is sampled as a spherical rectangle; any other part
// of the light (clipped by the horizon, or a parallelogram) as a fan of spherical
// triangles, each picked in proportion to its solid angle.

#include <adaptrace/render/spherical_rectangle.h>
#include <adaptrace/render/spherical_triangle.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/scene_description.h>

#include <array>
#include <optional>

namespace adaptrace {

// One sample's point on the light, seen from the shading point.
struct LightTarget {
  Vec3 point{0.0f};
  float inverse_distance = 0;  // 1 / |point - shading point|
  float weight = 0;            // the sampling's weight (above)
};

class QuadLightSamples {
 public:
  // The light (with its unit normal) seen from `point`, whose normal is `normal`; the point
  // is in front of the light and some of it is above the horizon (QuadLightReaches).
  QuadLightSamples(const QuadLight& light, const Vec3& light_normal, const Vec3& point,
                   const Vec3& normal, LightSampling sampling);

  // Whether the samples are placed by solid angle. Area sampling is used when asked for, and
  // where the light's solid angle is too small to be worked out (then the two agree anyway).
  bool by_solid_angle() const { return shape_ != Shape::kArea; }
  // The sample for u in [0, 1)^2.
  LightTarget At(Vec2 u) const;
  // The density of At's samples with respect to solid angle at `target` (a point of the
  // light seen above the horizon along unit direction `direction`): 1 / Omega by solid
  // angle, r^2 / (A cos(theta_light)) by area.
  float SolidAnglePdf(const Vec3& target, const Vec3& direction) const;
  // The solid angle sampled (by area: the light's, from its centre).
  double solid_angle() const { return solid_angle_; }

  const QuadLight& light() const { return *light_; }
  const Vec3& light_normal() const { return light_normal_; }

 private:
  enum class Shape : uint8_t { kArea, kRectangle, kTriangles };
  // By area: the light's solid angle as its centre sees it, A cos / r^2.
  void SetAreaSolidAngle();
  // Solid angles below this (steradians) go by area: a light 0.1 wide 100 away subtends 1e-6.
  static constexpr double kSmallestSolidAngle = 1e-7;

  const QuadLight* light_;
  Vec3 light_normal_, point_, normal_;
  Shape shape_ = Shape::kArea;
  float weight_scale_ = 0;  // Omega / A
  float inverse_solid_angle_ = 0;
  std::optional<SphericalRectangle> rectangle_;
  std::array<std::optional<SphericalTriangle>, 3> triangles_;
  std::array<double, 3> solid_angle_below_{};  // the fan's solid angle before triangle i
  std::array<double, 3> solid_angle_of_{};
  int triangle_count_ = 0;
  double solid_angle_ = 0;
};

}  // namespace adaptrace
