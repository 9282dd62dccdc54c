#include <adaptrace/integrator.h>
#include <adaptrace/lights.h>
#include <adaptrace/materials.h>

namespace adaptrace {

namespace {
// Shadow rays stop just short of the point they aim at, so they do not hit the light itself.
constexpr float kShadowRayEnd = 1.0f - 1e-4f;
}  // namespace

Vec3 OffsetRayOrigin(const Vec3& point, const Vec3& face_normal, const Vec3& direction) {
  const float scale = 1e-4f * (1.0f + MaxAbsComponent(point));
  const Vec3 offset = face_normal * scale;
  return Dot(direction, face_normal) >= 0 ? point + offset : point - offset;
}

Rgb Integrator::Li(const Ray& ray, int depth, const RandomStream& random, RayCounts& counts) const {
  SurfaceHit hit;
  const bool found = scene_.accelerator().Intersect(ray, &hit);
  return Shade(ray, found ? &hit : nullptr, depth, random, counts);
}

Rgb Integrator::Shade(const Ray& ray, const SurfaceHit* hit, int depth, const RandomStream& random,
                      RayCounts& counts) const {
  const SceneDescription& scene = scene_.description();
  if (!hit) return scene.background;

  const Vec3 wo = Normalize(-ray.direction);
  if (hit->light >= 0) {  // looking at an area light: its radiance, from the front only
    return Dot(hit->geometric_normal, wo) > 0 ? scene.quad_lights[hit->light].radiance : Rgb(0.0f);
  }
  // Surfaces are two-sided: shade with the normals turned towards the viewer.
  const Vec3 face_normal = Dot(hit->geometric_normal, wo) >= 0 ? hit->geometric_normal
                                                                : -hit->geometric_normal;
  Vec3 n = hit->shading_normal;
  if (Dot(n, face_normal) < 0) n = -n;

  const Material& m = scene_.material(hit->material);
  Rgb radiance = m.emission + m.diffuse * scene.ambient;
  const Vec3 origin = OffsetRayOrigin(hit->point, face_normal, face_normal);
  radiance += DirectLight(*hit, m, n, wo, origin, counts);

  if (IsMirror(m) && depth < scene.max_depth) {
    Ray reflected;
    reflected.direction = Normalize(Reflect(-wo, n));
    reflected.origin = OffsetRayOrigin(hit->point, face_normal, reflected.direction);
    reflected.time = ray.time;
    ++counts.reflection;
    radiance += m.reflective * Li(reflected, depth + 1, random.Child(depth + 1), counts);
  }
  return radiance;
}

Rgb Integrator::DirectLight(const SurfaceHit& hit, const Material& m, const Vec3& n, const Vec3& wo,
                            const Vec3& origin, RayCounts& counts) const {
  const SceneDescription& scene = scene_.description();
  const Accelerator& accelerator = scene_.accelerator();
  const bool specular = HasSpecularLobe(m);
  const Rgb diffuse_brdf = m.diffuse / kPi;
  Rgb radiance(0.0f);

  auto visible = [&](const Vec3& target) {
    Ray shadow;
    shadow.origin = origin;
    shadow.direction = target - origin;
    shadow.tmax = kShadowRayEnd;
    ++counts.shadow;
    return !accelerator.Occluded(shadow);
  };

  for (const PointLight& light : scene.point_lights) {
    const Vec3 to_light = light.position - hit.point;
    const float distance2 = Dot(to_light, to_light);
    const Vec3 wi = to_light / std::sqrt(distance2);
    const float cos_theta = Dot(n, wi);
    if (cos_theta <= 0 || !visible(light.position)) continue;
    Rgb brdf = diffuse_brdf;
    if (specular) brdf += BlinnPhongSpecular(m, n, wo, wi);
    radiance += brdf * light.intensity * (cos_theta / distance2);
  }

  // The paper's "perfect shadows": one shadow ray to the light's centre decides visibility
  // of the whole light. The diffuse term uses the exact unoccluded irradiance; the
  // specular lobe is evaluated towards the centre as for a small light.
  for (const QuadLight& light : scene.quad_lights) {
    if (!QuadLightReaches(light, hit.point, n)) continue;
    const Vec3 centre = light.Centre();
    if (!visible(centre)) continue;
    radiance += diffuse_brdf * QuadLightIrradiance(light, hit.point, n);
    if (specular) {
      const Vec3 to_light = centre - hit.point;
      const float distance2 = Dot(to_light, to_light);
      const Vec3 wi = to_light / std::sqrt(distance2);
      const float cos_light = -Dot(light.Normal(), wi);
      const float cos_theta = Dot(n, wi);
      if (cos_light > 0 && cos_theta > 0)
        radiance += BlinnPhongSpecular(m, n, wo, wi) * light.radiance *
                    (light.Area() * cos_light * cos_theta / distance2);
    }
  }
  return radiance;
}

}  // namespace adaptrace
