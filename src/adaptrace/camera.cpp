#include <adaptrace/camera.h>

namespace adaptrace {

Camera::Camera(const CameraDescription& d, int width, int height)
    : eye_(d.eye), width_(width), height_(height) {
  forward_ = Normalize(d.target - d.eye);
  right_ = Normalize(Cross(forward_, d.up));
  up_ = Cross(right_, forward_);
  half_height_ = std::tan(0.5f * d.vertical_fov_degrees * kPi / 180.0f);
  half_width_ = half_height_ * static_cast<float>(width) / static_cast<float>(height);
  aperture_radius_ = d.aperture_radius;
  focus_distance_ = d.focus_distance > 0 ? d.focus_distance : Length(d.target - d.eye);
}

void Camera::ThinLens(const Vec3& direction, const CameraSample& sample, Ray& ray) const {
  // Every ray through the lens meets the pinhole ray on the plane of focus.
  const Vec3 focus_point = eye_ + direction * focus_distance_;
  const Vec2 disc = SampleUnitDisc(sample.lens);
  ray.origin = eye_ + (right_ * disc.x + up_ * disc.y) * aperture_radius_;
  ray.direction = Normalize(focus_point - ray.origin);
}

namespace {
// cos and sin of x in [-pi/4, pi/4] by their Taylor series, within 3e-7: a third of a
// thin-lens ray's time went to libm's sincosf.
Vec2 CosSinQuarterPi(float x) {
  const float x2 = x * x;
  const float c =
      1 + x2 * (-1.0f / 2 + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320))));
  const float s = x * (1 + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040))));
  return {c, s};
}
}  // namespace

Vec2 SampleUnitDisc(Vec2 u) {
  const float a = 2 * u.x - 1, b = 2 * u.y - 1;
  if (a == 0 && b == 0) return {0, 0};
  // |a| > |b|: radius a, phi = pi/4 * b/a. Otherwise radius b, phi = pi/2 - theta with
  // theta = pi/4 * a/b, so cos(phi) = sin(theta) and sin(phi) = cos(theta). Selects, not
  // branches: the side is a coin toss per sample, and mispredicting it showed in profiles.
  const bool wide = std::abs(a) > std::abs(b);
  const float radius = wide ? a : b;
  const Vec2 cs = CosSinQuarterPi((kPi / 4) * ((wide ? b : a) / radius));
  return {radius * (wide ? cs.x : cs.y), radius * (wide ? cs.y : cs.x)};
}

}  // namespace adaptrace
