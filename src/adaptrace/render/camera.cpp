#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/camera.h>

#include <algorithm>
#include <limits>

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

// The concentric map: |a| > |b|: radius a, phi = pi/4 * b/a. Otherwise radius b,
// phi = pi/2 - theta with theta = pi/4 * a/b, so cos(phi) = sin(theta) and
// sin(phi) = cos(theta). Selects, not branches: the side is a coin toss per sample.
// cos and sin within pi/4 by their Taylor series, within 3e-7 (libm's sincosf was a third of
// a thin-lens ray's time).
#if defined(__SSE2__)
namespace {

using simd::Select;
constexpr auto Splat = simd::Splat<__m128>;

void SampleUnitDiscLanes(__m128 u, __m128 v, __m128* disc_x, __m128* disc_y) {
  const __m128 a = _mm_sub_ps(_mm_mul_ps(Splat(2), u), Splat(1));
  const __m128 b = _mm_sub_ps(_mm_mul_ps(Splat(2), v), Splat(1));
  const __m128 sign = Splat(-0.0f);
  const __m128 wide = _mm_cmpgt_ps(_mm_andnot_ps(sign, a), _mm_andnot_ps(sign, b));
  const __m128 radius = Select(wide, a, b);
  const __m128 x = _mm_mul_ps(Splat(kPi / 4), _mm_div_ps(Select(wide, b, a), radius));
  const __m128 x2 = _mm_mul_ps(x, x);
  __m128 c = _mm_add_ps(Splat(-1.0f / 720), _mm_mul_ps(x2, Splat(1.0f / 40320)));
  c = _mm_add_ps(Splat(1.0f / 24), _mm_mul_ps(x2, c));
  c = _mm_add_ps(Splat(-1.0f / 2), _mm_mul_ps(x2, c));
  c = _mm_add_ps(Splat(1), _mm_mul_ps(x2, c));
  __m128 s = _mm_add_ps(Splat(1.0f / 120), _mm_mul_ps(x2, Splat(-1.0f / 5040)));
  s = _mm_add_ps(Splat(-1.0f / 6), _mm_mul_ps(x2, s));
  s = _mm_mul_ps(x, _mm_add_ps(Splat(1), _mm_mul_ps(x2, s)));
  // The centre (a = b = 0) divided 0 by 0 above: it maps to itself.
  const __m128 centre =
      _mm_and_ps(_mm_cmpeq_ps(a, _mm_setzero_ps()), _mm_cmpeq_ps(b, _mm_setzero_ps()));
  *disc_x = _mm_andnot_ps(centre, _mm_mul_ps(radius, Select(wide, c, s)));
  *disc_y = _mm_andnot_ps(centre, _mm_mul_ps(radius, Select(wide, s, c)));
}

}  // namespace
#else
namespace {
Vec2 CosSinQuarterPi(float x) {
  const float x2 = x * x;
  const float c =
      1 + x2 * (-1.0f / 2 + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320))));
  const float s = x * (1 + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040))));
  return {c, s};
}
}  // namespace
#endif

Vec2 SampleUnitDisc(Vec2 u) {
#if defined(__SSE2__)
  __m128 x, y;
  SampleUnitDiscLanes(_mm_set1_ps(u.x), _mm_set1_ps(u.y), &x, &y);
  return {_mm_cvtss_f32(x), _mm_cvtss_f32(y)};
#else
  const float a = 2 * u.x - 1, b = 2 * u.y - 1;
  if (a == 0 && b == 0) return {0, 0};
  const bool wide = std::abs(a) > std::abs(b);
  const float radius = wide ? a : b;
  const Vec2 cs = CosSinQuarterPi((kPi / 4) * ((wide ? b : a) / radius));
  return {radius * (wide ? cs.x : cs.y), radius * (wide ? cs.y : cs.x)};
#endif
}

void Camera::ThinLensRays(const CameraSample* samples, int count, Ray* rays) const {
  // Every ray through the lens meets the pinhole ray on the plane of focus:
  //   focus point = eye + pinhole direction * focus distance,
  //   origin = eye + (right * disc.x + up * disc.y) * aperture radius.
#if defined(__SSE2__)
  for (int i0 = 0; i0 < count; i0 += 4) {
    // Four lanes from i0; past `count` they repeat the last sample (and are not written).
    const int i1 = std::min(i0 + 1, count - 1), i2 = std::min(i0 + 2, count - 1),
              i3 = std::min(i0 + 3, count - 1);
    const auto load = [&](auto field) {
      return _mm_setr_ps(field(samples[i0]), field(samples[i1]), field(samples[i2]),
                         field(samples[i3]));
    };
    const __m128 film_x = load([](const CameraSample& s) { return s.film.x; });
    const __m128 film_y = load([](const CameraSample& s) { return s.film.y; });
    __m128 disc_x, disc_y;
    SampleUnitDiscLanes(load([](const CameraSample& s) { return s.lens.x; }),
                        load([](const CameraSample& s) { return s.lens.y; }), &disc_x, &disc_y);
    // The same operations in the same order as the pinhole's GenerateRay.
    const __m128 ndc_x = _mm_sub_ps(
        _mm_div_ps(_mm_mul_ps(Splat(2), film_x), Splat(static_cast<float>(width_))), Splat(1));
    const __m128 ndc_y = _mm_sub_ps(
        Splat(1), _mm_div_ps(_mm_mul_ps(Splat(2), film_y), Splat(static_cast<float>(height_))));
    const __m128 across = _mm_mul_ps(ndc_x, Splat(half_width_));
    const __m128 along = _mm_mul_ps(ndc_y, Splat(half_height_));
    __m128 origin[3], direction[3];
    for (int c = 0; c < 3; ++c) {
      const __m128 pinhole =
          _mm_add_ps(_mm_add_ps(Splat(forward_[c]), _mm_mul_ps(Splat(right_[c]), across)),
                     _mm_mul_ps(Splat(up_[c]), along));
      const __m128 focus = _mm_add_ps(Splat(eye_[c]), _mm_mul_ps(pinhole, Splat(focus_distance_)));
      const __m128 offset =
          _mm_add_ps(_mm_mul_ps(Splat(right_[c]), disc_x), _mm_mul_ps(Splat(up_[c]), disc_y));
      origin[c] = _mm_add_ps(Splat(eye_[c]), _mm_mul_ps(offset, Splat(aperture_radius_)));
      direction[c] = _mm_sub_ps(focus, origin[c]);
    }
    const __m128 length_squared = _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(direction[0], direction[0]), _mm_mul_ps(direction[1], direction[1])),
        _mm_mul_ps(direction[2], direction[2]));
    const __m128 inverse_length = _mm_div_ps(Splat(1), _mm_sqrt_ps(length_squared));
    alignas(16) float lanes[6][4];
    for (int c = 0; c < 3; ++c) {
      _mm_store_ps(lanes[c], origin[c]);
      _mm_store_ps(lanes[3 + c], _mm_mul_ps(direction[c], inverse_length));
    }
    for (int k = 0; k < 4 && i0 + k < count; ++k) {
      Ray& ray = rays[i0 + k];
      ray.origin = {lanes[0][k], lanes[1][k], lanes[2][k]};
      ray.direction = {lanes[3][k], lanes[4][k], lanes[5][k]};
      ray.tmin = 0;
      ray.tmax = std::numeric_limits<float>::infinity();
      ray.time = samples[i0 + k].time;
    }
  }
#else
  for (int i = 0; i < count; ++i) {
    const CameraSample& sample = samples[i];
    const float ndc_x = 2.0f * sample.film.x / static_cast<float>(width_) - 1.0f;
    const float ndc_y = 1.0f - 2.0f * sample.film.y / static_cast<float>(height_);
    const Vec3 pinhole = forward_ + right_ * (ndc_x * half_width_) + up_ * (ndc_y * half_height_);
    const Vec3 focus_point = eye_ + pinhole * focus_distance_;
    const Vec2 disc = SampleUnitDisc(sample.lens);
    Ray& ray = rays[i];
    ray.origin = eye_ + (right_ * disc.x + up_ * disc.y) * aperture_radius_;
    ray.direction = Normalize(focus_point - ray.origin);
    ray.tmin = 0;
    ray.tmax = std::numeric_limits<float>::infinity();
    ray.time = sample.time;
  }
#endif
}

}  // namespace adaptrace
