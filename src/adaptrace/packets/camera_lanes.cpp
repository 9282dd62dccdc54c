// Camera rays in lanes: the thin lens's rays four at a time, and the concentric disc map
// they use (SampleUnitDisc is one lane of it).
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/camera.h>

#include <algorithm>
#include <limits>

namespace adaptrace {

// The concentric map: |a| > |b|: radius a, phi = pi/4 * b/a. Otherwise radius b,
// phi = pi/2 - theta with theta = pi/4 * a/b, so cos(phi) = sin(theta) and
// sin(phi) = cos(theta). Selects, not branches: the side is a coin toss per sample.
// cos and sin within pi/4 by their Taylor series, within 3e-7.
#if defined(ADAPTRACE_SIMD_4)
namespace {

using namespace simd;
constexpr auto Lanes = simd::Splat<Float4>;

void SampleUnitDiscLanes(Float4 u, Float4 v, Float4* disc_x, Float4* disc_y) {
  const Float4 a = Sub(Mul(Lanes(2), u), Lanes(1));
  const Float4 b = Sub(Mul(Lanes(2), v), Lanes(1));
  const Float4 sign = Lanes(-0.0f);
  const Float4 wide = Greater(AndNot(sign, a), AndNot(sign, b));
  const Float4 radius = Select(wide, a, b);
  const Float4 x = Mul(Lanes(kPi / 4), Div(Select(wide, b, a), radius));
  const Float4 x2 = Mul(x, x);
  Float4 c = Add(Lanes(-1.0f / 720), Mul(x2, Lanes(1.0f / 40320)));
  c = Add(Lanes(1.0f / 24), Mul(x2, c));
  c = Add(Lanes(-1.0f / 2), Mul(x2, c));
  c = Add(Lanes(1), Mul(x2, c));
  Float4 s = Add(Lanes(1.0f / 120), Mul(x2, Lanes(-1.0f / 5040)));
  s = Add(Lanes(-1.0f / 6), Mul(x2, s));
  s = Mul(x, Add(Lanes(1), Mul(x2, s)));
  // The centre (a = b = 0) divided 0 by 0 above: it maps to itself.
  const Float4 centre = And(Equal(a, Lanes(0)), Equal(b, Lanes(0)));
  *disc_x = AndNot(centre, Mul(radius, Select(wide, c, s)));
  *disc_y = AndNot(centre, Mul(radius, Select(wide, s, c)));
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
#if defined(ADAPTRACE_SIMD_4)
  Float4 x, y;
  SampleUnitDiscLanes(Lanes(u.x), Lanes(u.y), &x, &y);
  return {FirstLane(x), FirstLane(y)};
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
#if defined(ADAPTRACE_SIMD_4)
  for (int i0 = 0; i0 < count; i0 += 4) {
    // Four lanes from i0; past `count` they repeat the last sample (and are not written).
    const int i1 = std::min(i0 + 1, count - 1), i2 = std::min(i0 + 2, count - 1),
              i3 = std::min(i0 + 3, count - 1);
    const auto load = [&](auto field) {
      return LanesOf(field(samples[i0]), field(samples[i1]), field(samples[i2]),
                     field(samples[i3]));
    };
    const Float4 film_x = load([](const CameraSample& s) { return s.film.x; });
    const Float4 film_y = load([](const CameraSample& s) { return s.film.y; });
    Float4 disc_x, disc_y;
    SampleUnitDiscLanes(load([](const CameraSample& s) { return s.lens.x; }),
                        load([](const CameraSample& s) { return s.lens.y; }), &disc_x, &disc_y);
    // The same operations in the same order as the pinhole's GenerateRay.
    const Float4 ndc_x =
        Sub(Div(Mul(Lanes(2), film_x), Lanes(static_cast<float>(width_))), Lanes(1));
    const Float4 ndc_y =
        Sub(Lanes(1), Div(Mul(Lanes(2), film_y), Lanes(static_cast<float>(height_))));
    const Float4 across = Mul(ndc_x, Lanes(half_width_));
    const Float4 along = Mul(ndc_y, Lanes(half_height_));
    Float4 origin[3], direction[3];
    for (int c = 0; c < 3; ++c) {
      const Float4 pinhole =
          Add(Add(Lanes(forward_[c]), Mul(Lanes(right_[c]), across)), Mul(Lanes(up_[c]), along));
      const Float4 focus = Add(Lanes(eye_[c]), Mul(pinhole, Lanes(focus_distance_)));
      const Float4 offset = Add(Mul(Lanes(right_[c]), disc_x), Mul(Lanes(up_[c]), disc_y));
      origin[c] = Add(Lanes(eye_[c]), Mul(offset, Lanes(aperture_radius_)));
      direction[c] = Sub(focus, origin[c]);
    }
    const Float4 length_squared =
        Add(Add(Mul(direction[0], direction[0]), Mul(direction[1], direction[1])),
            Mul(direction[2], direction[2]));
    const Float4 inverse_length = Div(Lanes(1), Sqrt(length_squared));
    alignas(16) float lanes[6][4];
    for (int c = 0; c < 3; ++c) {
      Store(lanes[c], origin[c]);
      Store(lanes[3 + c], Mul(direction[c], inverse_length));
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
