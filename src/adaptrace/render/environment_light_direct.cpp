// The environment light at a shading point. It has no corners, no quadrants and no closed
// form, so every shadow method samples it the same way (uniform's estimator): N directions
// drawn in proportion to it (EnvironmentSampler), one shadow ray to infinity each, and
//     L_d = 1/N sum_k f(w_k) L(w_k) V(w_k) cos(theta_k) / pdf(w_k)
// with N the method's `rays` (SQM, FPM, TPM: their maximum), one for hard shadows. A
// constant colour is drawn cosine-weighted, so an unoccluded diffuse point gets exactly kd L.
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/effect_timer.h>

#include <algorithm>
#include <limits>

namespace adaptrace {

Rgb DirectLighting::EnvironmentLighting(const ShadingPoint& sp, const RandomStream& path,
                                        PixelCounts& counts) const {
  const EnvironmentSampler& environment = *environment_;
  if (environment.empty()) return Rgb(0.0f);
  const bool timed = shadows_.method != Method::kBaseline;
  const EffectTimer timer(timed ? EffectTimer::Bit(Effect::kShadows) : 0);
  const int n = shadows_.method == Method::kBaseline ? 1 : std::max(1, shadows_.rays);
  // The stream after the area lights' own and the triangle pick's.
  const RandomStream random =
      path.Child(streams::kShadow + light_corners_.size() + triangle_lights_.size() + 1);
  const Material& m = *sp.material;
  const bool specular = HasSpecularLobe(m);
  constexpr int kLanes = RayPacket::kSize;
  Rgb sum(0.0f);
  uint32_t rays_shot = 0;
  for (int k0 = 0; k0 < n; k0 += kLanes) {
    const int count = std::min(kLanes, n - k0);
    RayPacket rays;
    bool active[kLanes] = {};
    Rgb value[kLanes];
    for (int j = 0; j < kLanes; ++j) {
      const EnvironmentSampler::Sample s = environment.Draw(
          random.Uniform2D(static_cast<uint64_t>(k0 + (j < count ? j : 0))), sp.normal);
      const float cos_theta = Dot(sp.normal, s.direction);
      rays.origin_x[j] = sp.origin.x, rays.origin_y[j] = sp.origin.y,
      rays.origin_z[j] = sp.origin.z;
      rays.direction_x[j] = s.direction.x, rays.direction_y[j] = s.direction.y;
      rays.direction_z[j] = s.direction.z;
      rays.tmin[j] = 0, rays.tmax[j] = std::numeric_limits<float>::infinity();
      rays.time[j] = sp.time;
      if (j >= count || !(cos_theta > 0) || !(s.pdf > 0)) continue;
      Rgb f = m.diffuse / kPi;
      if (specular) f += BlinnPhongSpecular(m, sp.normal, sp.wo, s.direction);
      value[j] = f * environment.Radiance(s.direction) * (cos_theta / s.pdf);
      active[j] = MaxComponent(value[j]) > 0;
    }
    bool occluded[kLanes];
    scene_.accelerator().OccludedPacket(rays, active, occluded);
    for (int j = 0; j < count; ++j) {
      if (!active[j]) continue;
      ++rays_shot;
      if (!occluded[j]) sum += value[j];
    }
  }
  counts.rays.shadow += rays_shot;
  counts.effect(Effect::kShadows).AddPoint(rays_shot, false);
  return sum / static_cast<float>(n);
}

}  // namespace adaptrace
