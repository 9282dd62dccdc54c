#include <adaptrace/render/lobe_gate.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

bool EmitterInLobe(const std::vector<QuadLightCorners>& lights, const Vec3& point,
                   const Vec3& mirror, float exponent, float density) {
  // cos^n(theta) >= density  <=>  theta <= acos(density^(1/n)): the lobe's cone.
  const float lobe_angle = std::acos(std::clamp(std::pow(density, 1.0f / exponent), 0.0f, 1.0f));
  for (const QuadLightCorners& light : lights) {
    Vec3 centre(0.0f);
    for (int i = 0; i < 4; ++i) centre = centre + light.corner(i) * 0.25f;
    const Vec3 to_centre = centre - point;
    if (!(Dot(to_centre, light.normal) < 0)) continue;  // its back, or edge on
    const float distance = Length(to_centre);
    float radius = 0;
    for (int i = 0; i < 4; ++i) radius = std::max(radius, Length(light.corner(i) - centre));
    if (!(distance > radius)) return true;  // the point is inside the light's bounding sphere
    const float light_angle = std::asin(radius / distance);
    const float axis_angle = std::acos(std::clamp(Dot(to_centre / distance, mirror), -1.0f, 1.0f));
    if (axis_angle - light_angle <= lobe_angle) return true;
  }
  return false;
}

}  // namespace adaptrace
