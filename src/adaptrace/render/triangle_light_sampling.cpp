#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/triangle_light_sampling.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {
Vec3 Barycentric(const std::array<Vec3, 3>& t, float b1, float b2) {
  return t[0] + (t[1] - t[0]) * b1 + (t[2] - t[0]) * b2;
}
// Levels of midpoint subdivision before the square-root map: SQM's default depth (3) and a
// few more; each level spends one bit of each of u's coordinates.
constexpr int kQuadtreeLevels = 8;
}  // namespace

Vec3 TrianglePoint(const std::array<Vec3, 3>& triangle, Vec2 u) {
  const float root = std::sqrt(u.x);
  return Barycentric(triangle, root * (1 - u.y), root * u.y);
}

Vec3 TriangleQuadtreePoint(const std::array<Vec3, 3>& triangle, Vec2 u) {
  std::array<Vec3, 3> t = triangle;
  for (int level = 0; level < kQuadtreeLevels; ++level) {
    const int q = (u.x >= 0.5f ? 1 : 0) + (u.y >= 0.5f ? 2 : 0);
    u = {2 * u.x - (q & 1 ? 1.0f : 0.0f), 2 * u.y - (q & 2 ? 1.0f : 0.0f)};
    const Vec3 ab = 0.5f * (t[0] + t[1]), bc = 0.5f * (t[1] + t[2]), ca = 0.5f * (t[2] + t[0]);
    switch (q) {
      case 0:
        t = {t[0], ab, ca};
        break;
      case 1:
        t = {ab, t[1], bc};
        break;
      case 2:
        t = {ca, bc, t[2]};
        break;
      default:
        t = {bc, ca, ab};
        break;  // the middle one, turned
    }
  }
  return TrianglePoint(t, {std::min(u.x, 0x1.fffffep-1f), std::min(u.y, 0x1.fffffep-1f)});
}

TriangleLightSamples::TriangleLightSamples(const TriangleLightGeometry& light, const Vec3& point,
                                           const Vec3& normal, LightSampling sampling)
    : light_(&light), point_(point), normal_(normal) {
  if (sampling != LightSampling::kSolidAngle) {
    SetAreaSolidAngle();
    return;
  }
  std::array<Vec3, 4> polygon;  // relative to the point
  const int count = TriangleLightAboveHorizon(light, point, normal, polygon);
  if (count >= 3) {
    for (int i = 1; i + 1 < count; ++i) {  // the fan around the first vertex
      const SphericalTriangle& t = triangles_[triangle_count_++].emplace(
          point, point + polygon[0], point + polygon[i], point + polygon[i + 1]);
      if (i == 1) first_solid_angle_ = t.solid_angle();
      solid_angle_ += t.solid_angle();
    }
  }
  if (!(solid_angle_ >= kSmallestSolidAngle)) {
    solid_angle_ = 0;
    SetAreaSolidAngle();
    return;
  }
  shape_ = Shape::kTriangles;
  weight_scale_ = static_cast<float>(solid_angle_ / light.area);
  inverse_solid_angle_ = static_cast<float>(1.0 / solid_angle_);
}

void TriangleLightSamples::SetAreaSolidAngle() {
  const Vec3 d = light_->centroid - point_;
  const float distance2 = Dot(d, d);
  solid_angle_ = light_->area * std::max(-Dot(light_->unit_normal, d), 0.0f) /
                 (distance2 * std::sqrt(distance2));
}

float TriangleLightSamples::SolidAnglePdf(const Vec3& target, const Vec3& direction) const {
  if (shape_ != Shape::kArea) return inverse_solid_angle_;
  const Vec3 d = target - point_;
  const float cos_light = -Dot(light_->unit_normal, direction);
  return cos_light > 0 ? Dot(d, d) / (light_->area * cos_light) : 0.0f;
}

LightTarget TriangleLightSamples::At(Vec2 u) const {
  if (shape_ == Shape::kArea) {
    const Vec3 target = TrianglePoint(light_->vertices, u);
    const SampleGeometry g = LightSampleGeometry(target - point_, normal_, light_->unit_normal);
    return {target, g.inverse_distance, g.weight};
  }
  // u.x picks one of the fan's triangles by solid angle, then sweeps solid angle within it.
  int i = 0;
  double within = u.x;
  if (triangle_count_ == 2) {
    const double swept = u.x * solid_angle_;
    if (swept >= first_solid_angle_ && solid_angle_ > first_solid_angle_) {
      i = 1;
      within = (swept - first_solid_angle_) / (solid_angle_ - first_solid_angle_);
    } else {
      within = first_solid_angle_ > 0 ? swept / first_solid_angle_ : 0.0;
    }
  }
  const float ux = static_cast<float>(std::clamp(within, 0.0, 1.0));
  const Vec3 target = triangles_[i]->Sample({std::min(ux, 0x1.fffffep-1f), u.y});
  const Vec3 d = target - point_;
  const float inverse = 1.0f / Length(d);
  const float cos_theta = std::max(Dot(normal_, d), 0.0f) * inverse;
  return {target, inverse, cos_theta * weight_scale_};
}

std::optional<Vec3> TriangleLightFrontHit(const TriangleLightGeometry& light, const Vec3& p,
                                          const Vec3& d) {
  const float facing = Dot(d, light.normal);
  if (!(facing < 0)) return std::nullopt;  // the back, or along the plane
  const float t = Dot(light.vertices[0] - p, light.normal) / facing;
  if (!(t > 0)) return std::nullopt;
  const Vec3 q = p + d * t;
  // Barycentrics of q by the edge functions.
  const Vec3& n = light.normal;
  const float n2 = Dot(n, n);
  const Vec3 r = q - light.vertices[0];
  const float b1 = Dot(Cross(r, light.vertices[2] - light.vertices[0]), n) / n2;
  const float b2 = Dot(Cross(light.vertices[1] - light.vertices[0], r), n) / n2;
  if (b1 < 0 || b2 < 0 || b1 + b2 > 1) return std::nullopt;
  return q;
}

}  // namespace adaptrace
