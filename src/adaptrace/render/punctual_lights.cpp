// Spot and directional lights at a shading point: one shadow ray each, as point lights.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/materials.h>

#include <limits>

namespace adaptrace {

Rgb DirectLighting::SpotAndDirectionalLights(const ShadingPoint& sp, PixelCounts& counts) const {
  const Material& m = *sp.material;
  const bool specular = HasSpecularLobe(m);
  const auto brdf = [&](const Vec3& wi) {
    Rgb f = m.diffuse / kPi;
    if (specular) f += BlinnPhongSpecular(m, sp.normal, sp.wo, wi);
    return f;
  };
  const Accelerator& accelerator = scene_.accelerator();
  Rgb radiance(0.0f);
  const auto& spots = scene_.description().spot_lights;
  for (size_t i = 0; i < spots.size(); ++i) {
    const SpotLight& light = spots[i];
    const Vec3 to_light = light.position - sp.point;
    const float distance2 = Dot(to_light, to_light);
    const float inverse = 1.0f / std::sqrt(distance2);
    const Vec3 wi = to_light * inverse;
    const float cos_theta = Dot(sp.normal, wi);
    if (cos_theta <= 0) continue;
    const float cos_axis = -Dot(light.direction, wi);
    if (cos_axis <= spot_cones_[i].cos_outer) continue;  // outside the cone: no ray
    const float falloff = spot_cones_[i].Falloff(cos_axis);
    if (!(falloff > 0)) continue;
    ++counts.rays.shadow;
    if (accelerator.Occluded(ShadowRayTowards(sp.origin, light.position, sp.time, inverse)))
      continue;
    radiance += brdf(wi) * light.intensity * (falloff * cos_theta / distance2);
  }
  for (const DirectionalLight& light : scene_.description().directional_lights) {
    const Vec3 wi = -light.direction;
    const float cos_theta = Dot(sp.normal, wi);
    if (cos_theta <= 0) continue;
    Ray shadow;  // to infinity
    shadow.origin = sp.origin;
    shadow.direction = wi;
    shadow.time = sp.time;
    ++counts.rays.shadow;
    if (accelerator.Occluded(shadow)) continue;
    radiance += brdf(wi) * light.irradiance * cos_theta;
  }
  return radiance;
}

}  // namespace adaptrace
