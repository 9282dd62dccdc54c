#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/quad_light_sampling.h>

#include <algorithm>

namespace adaptrace {

QuadLightSamples::QuadLightSamples(const QuadLight& light, const Vec3& light_normal,
                                   const Vec3& point, const Vec3& normal, LightSampling sampling)
    : light_(&light), light_normal_(light_normal), point_(point), normal_(normal) {
  if (sampling != LightSampling::kSolidAngle) {
    SetAreaSolidAngle();
    return;
  }
  std::array<Vec3, 5> polygon;  // relative to the point
  const int count = QuadLightAboveHorizon(light, point, normal, polygon);
  if (count < 3) return;
  // Wholly above the horizon: the clipped polygon is the light itself (a cut can also leave
  // four vertices).
  const Vec3 corners[4] = {light.corner, light.corner + light.edge_u,
                           light.corner + light.edge_u + light.edge_v, light.corner + light.edge_v};
  bool whole = true;
  for (const Vec3& c : corners) whole = whole && Dot(c - point, normal) >= 0;
  if (whole && IsRectangle(light.edge_u, light.edge_v)) {
    rectangle_.emplace(point, light.corner, light.edge_u, light.edge_v);
    solid_angle_ = rectangle_->solid_angle();
    shape_ = Shape::kRectangle;
  } else {
    for (int i = 1; i + 1 < count; ++i) {  // the fan around the first vertex
      const SphericalTriangle& t = triangles_[triangle_count_].emplace(
          point, point + polygon[0], point + polygon[i], point + polygon[i + 1]);
      solid_angle_below_[triangle_count_] = solid_angle_;
      solid_angle_of_[triangle_count_] = t.solid_angle();
      solid_angle_ += t.solid_angle();
      ++triangle_count_;
    }
    shape_ = Shape::kTriangles;
  }
  if (!(solid_angle_ >= kSmallestSolidAngle)) {
    shape_ = Shape::kArea;
    SetAreaSolidAngle();
    return;
  }
  weight_scale_ = static_cast<float>(solid_angle_ / light.Area());
  inverse_solid_angle_ = static_cast<float>(1.0 / solid_angle_);
}

void QuadLightSamples::SetAreaSolidAngle() {
  const Vec3 d = light_->Centre() - point_;
  const float distance2 = Dot(d, d);
  solid_angle_ =
      light_->Area() * std::max(-Dot(light_normal_, d), 0.0f) / (distance2 * std::sqrt(distance2));
}

float QuadLightSamples::SolidAnglePdf(const Vec3& target, const Vec3& direction) const {
  if (shape_ != Shape::kArea) return inverse_solid_angle_;
  const Vec3 d = target - point_;
  const float cos_light = -Dot(light_normal_, direction);
  return cos_light > 0 ? Dot(d, d) / (light_->Area() * cos_light) : 0.0f;
}

LightTarget QuadLightSamples::At(Vec2 u) const {
  Vec3 target;
  switch (shape_) {
    case Shape::kArea: {
      target = QuadLightPoint(*light_, u.x, u.y);
      const SampleGeometry g = LightSampleGeometry(target - point_, normal_, light_normal_);
      return {target, g.inverse_distance, g.weight};
    }
    case Shape::kRectangle:
      target = rectangle_->Sample(u);
      break;
    case Shape::kTriangles: {
      // u.x picks a triangle by solid angle, then sweeps solid angle within it.
      const double swept = u.x * solid_angle_;
      int i = 0;
      while (i + 1 < triangle_count_ && swept >= solid_angle_below_[i + 1]) ++i;
      const double within =
          solid_angle_of_[i] > 0 ? (swept - solid_angle_below_[i]) / solid_angle_of_[i] : 0.0;
      const float ux = static_cast<float>(std::clamp(within, 0.0, 1.0));
      target = triangles_[i]->Sample({std::min(ux, 0x1.fffffep-1f), u.y});
      break;
    }
  }
  const Vec3 d = target - point_;
  const float inverse = 1.0f / Length(d);
  const float cos_theta = std::max(Dot(normal_, d), 0.0f) * inverse;
  return {target, inverse, cos_theta * weight_scale_};
}

}  // namespace adaptrace
