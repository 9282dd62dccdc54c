#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/render/auto_light.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/effect_timer.h>

#include <optional>

namespace adaptrace {

DirectLighting::DirectLighting(const Scene& scene, const EffectSettings& shadows,
                               LightSampling light_sampling, const AutoSettings& auto_settings)
    : scene_(scene),
      shadows_(shadows),
      light_sampling_(light_sampling),
      auto_settings_(auto_settings) {
  for (const QuadLight& light : scene.description().quad_lights) light_corners_.emplace_back(light);
  for (const SpotLight& light : scene.description().spot_lights) spot_cones_.emplace_back(light);
  spot_or_directional_ =
      !scene.description().spot_lights.empty() || !scene.description().directional_lights.empty();
  SetUpTriangleLights();
  if (scene.description().environment) environment_.emplace(*scene.description().environment);
}

namespace {
// `inverse_distance` is 1 / |target - origin|, when the caller has it (or close to it).
bool Visible(const Accelerator& accelerator, const Vec3& origin, const Vec3& target, float time,
             PixelCounts& counts, float inverse_distance = 0) {
  if (inverse_distance <= 0) inverse_distance = 1.0f / Length(target - origin);
  ++counts.rays.shadow;
  return !accelerator.Occluded(ShadowRayTowards(origin, target, time, inverse_distance));
}

// Visible() from one origin to up to RayPacket::kSize targets (coordinate arrays) at once,
// as one packet: visible[j] for the active lanes. inverse_distance[j] is Visible's argument
// (null: each is worked out from its ray). Rays leaving one point for one light are as
// coherent as rays get.
void VisibleTargets(const Accelerator& accelerator, const Vec3& origin, float time, const float* tx,
                    const float* ty, const float* tz, const float* inverse_distance,
                    const bool* active, PixelCounts& counts, bool* visible) {
  constexpr int kLanes = RayPacket::kSize;
  RayPacket rays;
  for (int j = 0; j < kLanes; ++j) {
    const float dx = tx[j] - origin.x, dy = ty[j] - origin.y, dz = tz[j] - origin.z;
    const float inverse =
        inverse_distance ? inverse_distance[j] : 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    ShadowRayTo(rays, j, origin, time, tx[j], ty[j], tz[j], inverse);
  }
  bool occluded[kLanes];
  accelerator.OccludedPacket(rays, active, occluded);
  for (int j = 0; j < kLanes; ++j) {
    visible[j] = active[j] && !occluded[j];
    counts.rays.shadow += active[j];
  }
}

}  // namespace

Rgb DirectLighting::Estimate(const ShadingPoint& sp, const RandomStream& path,
                             PixelCounts& counts) const {
  Rgb radiance = PointLights(sp, counts);
  if (spot_or_directional_) radiance += SpotAndDirectionalLights(sp, counts);
  const auto& lights = scene_.description().quad_lights;
  for (int i = 0; i < static_cast<int>(lights.size()); ++i) {
    if (!QuadLightReaches(light_corners_[i], sp.point, sp.normal)) continue;
    radiance += EstimateQuadLight(i, sp, path, counts);
  }
  if (!triangle_lights_.empty()) radiance += TriangleLights(sp, path, counts);
  if (environment_) radiance += EnvironmentLighting(sp, path, counts);
  return radiance;
}

Rgb DirectLighting::PointLights(const ShadingPoint& sp, PixelCounts& counts) const {
  const Material& m = *sp.material;
  const bool specular = HasSpecularLobe(m);
  Rgb radiance(0.0f);
  for (const PointLight& light : scene_.description().point_lights) {
    const Vec3 to_light = light.position - sp.point;
    const float distance2 = Dot(to_light, to_light);
    const Vec3 wi = to_light / std::sqrt(distance2);
    const float cos_theta = Dot(sp.normal, wi);
    if (cos_theta <= 0) continue;
    if (!Visible(scene_.accelerator(), sp.origin, light.position, sp.time, counts)) continue;
    Rgb brdf = m.diffuse / kPi;
    if (specular) brdf += BlinnPhongSpecular(m, sp.normal, sp.wo, wi);
    radiance += brdf * light.intensity * (cos_theta / distance2);
  }
  return radiance;
}

Rgb DirectLighting::EstimateQuadLight(int index, const ShadingPoint& sp, const RandomStream& path,
                                      PixelCounts& counts) const {
  const bool timed = shadows_.method != Method::kBaseline;
  const EffectTimer timer(timed ? EffectTimer::Bit(Effect::kShadows) : 0);
  const int shadow_rays_before = static_cast<int>(counts.rays.shadow);
  LightEstimate estimate;
  // Derived only by the methods that sample: hashing it costs more than a hard shadow.
  const auto random = [&] { return path.Child(streams::kShadow + index); };
  switch (shadows_.method) {
    case Method::kBaseline:  // the paper's "perfect shadows": the centre decides for all the light
      estimate.sums = SampleQuadLightPoint(index, sp, HardShadowTarget(index, sp), false, counts);
      break;
    case Method::kFpm:
    case Method::kTpm:
      estimate = PenumbraMethod(index, sp, random(), counts);
      break;
    case Method::kSqm:
      estimate = QuadrantMethod(index, sp, random(), counts);
      break;
    case Method::kAuto:
      estimate = AutoMethod(index, sp, random(), counts);
      break;
    default: {
      const QuadLightSamples samples = SamplesOf(index, sp);
      AddUniformSamples(samples, sp, random(), 0, shadows_.rays, false, estimate.sums, counts);
      estimate.by_solid_angle = samples.by_solid_angle();
    }
  }
  if (!estimate.umbra && !estimate.by_solid_angle)
    DecideAboveHorizon(index, sp, estimate.sums, counts);
  const int rays = static_cast<int>(counts.rays.shadow) - shadow_rays_before;
  counts.effect(Effect::kShadows).AddPoint(static_cast<uint32_t>(rays), estimate.refined);
  if (estimate.umbra) return Rgb(0.0f);
  const LightSampleSums& sums = estimate.sums;
  if (!estimate.irradiance) return QuadLightRadiance(index, sp, sums);
  // QuadLightRadiance without working out the irradiance again.
  if (sums.count <= 0 || sums.visible_weight <= 0) return Rgb(0.0f);
  return QuadLightRadianceFrom(sp, light_corners_[index], *estimate.irradiance, sums);
}

Vec3 DirectLighting::HardShadowTarget(int index, const ShadingPoint& sp) const {
  const QuadLight& light = scene_.description().quad_lights[index];
  const Vec3 centre = QuadLightPoint(light, 0.5f, 0.5f);
  const SampleGeometry geometry =
      LightSampleGeometry(centre - sp.point, sp.normal, light_corners_[index].unit_normal);
  return geometry.weight > 0 ? centre : QuadLightCentreAboveHorizon(light, sp.point, sp.normal);
}

bool DirectLighting::DecideAboveHorizon(int index, const ShadingPoint& sp, LightSampleSums& sums,
                                        PixelCounts& counts) const {
  if (sums.total_weight > 0) return false;
  const QuadLight& light = scene_.description().quad_lights[index];
  sums = SampleQuadLightPoint(index, sp, QuadLightCentreAboveHorizon(light, sp.point, sp.normal),
                              false, counts);
  return true;
}

QuadLightSamples DirectLighting::SamplesOf(int index, const ShadingPoint& sp) const {
  return QuadLightSamples(scene_.description().quad_lights[index],
                          light_corners_[index].unit_normal, sp.point, sp.normal, light_sampling_);
}

template <class OnSample>
void DirectLighting::ForUniformSamples(const QuadLightSamples& samples, const ShadingPoint& sp,
                                       const RandomStream& random, int begin, int end,
                                       bool assume_visible, PixelCounts& counts,
                                       OnSample&& on_sample) const {
  // Blocks of samples: first the geometry of a block (SampleBlock), then the shadow rays
  // (one packet) and the sums in sample order, so the sums are the same bits as adding
  // SampleQuadLight's one by one.
  constexpr int kBlock = SampleBlock::kSize;
  const QuadLight& light = samples.light();
  const bool specular = HasSpecularLobe(*sp.material);
  for (int k0 = begin; k0 < end; k0 += kBlock) {
    const int n = std::min(kBlock, end - k0);
    const SampleBlock block(samples, sp, random, k0, n);
    const float *tx = block.tx, *ty = block.ty, *tz = block.tz;
    const float *inverse_distance = block.inverse_distance, *weight = block.weight;
    bool visible[kBlock];
    if (!assume_visible) {
      bool active[kBlock];
      for (int j = 0; j < kBlock; ++j) active[j] = j < n;
      VisibleTargets(scene_.accelerator(), sp.origin, sp.time, tx, ty, tz, inverse_distance, active,
                     counts, visible);
    }
    for (int j = 0; j < n; ++j) {
      const Vec3 target(tx[j], ty[j], tz[j]);
      const SampleGeometry geometry{inverse_distance[j], weight[j]};
      on_sample(SampleSums(sp, light, target - sp.point, geometry, assume_visible || visible[j],
                           specular));
    }
  }
}

void DirectLighting::AddUniformSamples(const QuadLightSamples& samples, const ShadingPoint& sp,
                                       const RandomStream& random, int begin, int end,
                                       bool assume_visible, LightSampleSums& sums,
                                       PixelCounts& counts) const {
  ForUniformSamples(samples, sp, random, begin, end, assume_visible, counts,
                    [&](const LightSampleSums& sample) { sums += sample; });
}

LightCertificate CertifyLight(const Accelerator& accelerator, const ShadingPoint& sp,
                              const std::array<Vec3, 4>& corners, int light, PixelCounts& counts) {
  // The volume tests need the whole light above the surface through the rays' origin.
  if (!LightAbovePlane(sp.origin, sp.normal, corners)) return LightCertificate::kNone;
  const LightPyramid pyramid = MakeLightPyramid(sp.origin, sp.normal, corners, kShadowRayEnd);
  if (!accelerator.MayBlock(pyramid, sp.time, light)) return LightCertificate::kLit;
  ++counts.rays.shadow;  // the umbra test traces the ray to the first corner
  return accelerator.BlocksAll(pyramid, sp.time, light) ? LightCertificate::kBlocked
                                                        : LightCertificate::kNone;
}

DirectLighting::LightEstimate DirectLighting::AutoMethod(int index, const ShadingPoint& sp,
                                                         const RandomStream& random,
                                                         PixelCounts& counts) const {
  const QuadLightCorners& light = light_corners_[index];
  const LightCertificate certificate = CertifyLight(
      scene_.accelerator(), sp,
      {light.corner(0), light.corner(1), light.corner(2), light.corner(3)}, index, counts);
  const bool lit = certificate == LightCertificate::kLit;
  LightEstimate estimate;
  if (certificate == LightCertificate::kBlocked) {  // the umbra: exactly zero
    estimate.umbra = true;
    return estimate;
  }
  if (lit && !HasSpecularLobe(*sp.material)) {  // the exact unoccluded light, as FPM's lit points
    estimate.sums = {1, 1, Rgb(0.0f), 1};
    return estimate;
  }
  const QuadLightSamples samples = SamplesOf(index, sp);
  estimate.irradiance = QuadLightIrradiance(light, sp.point, sp.normal);
  auto domain = MakeAutoLightDomain(
      [&](int begin, int end, bool assume_visible, const auto& on_sample) {
        ForUniformSamples(samples, sp, random, begin, end, assume_visible, counts, on_sample);
      },
      lit, sp.material->diffuse / kPi * *estimate.irradiance, light.area);
  const AutoResult result = Auto(domain, auto_settings_);
  counts.effect(Effect::kShadows).AddError(result.error);
  estimate.sums = domain.sums;
  estimate.refined = result.refined;
  estimate.by_solid_angle = samples.by_solid_angle();
  return estimate;
}

DirectLighting::LightEstimate DirectLighting::PenumbraMethod(int index, const ShadingPoint& sp,
                                                             const RandomStream& random,
                                                             PixelCounts& counts) const {
  // The light as FPM and TPM's domain (adaptive/penumbra_methods.h): sample k is sample k of
  // the uniform pattern, the estimate its sums.
  struct PenumbraLight {
    const DirectLighting& lighting;
    int index;
    const ShadingPoint& sp;
    const RandomStream& random;
    PixelCounts& counts;
    LightSampleSums sums;
    std::optional<QuadLightSamples> placed;  // made at the first sample: tests may need none

    const QuadLightSamples& Samples() {
      if (!placed) placed.emplace(lighting.SamplesOf(index, sp));
      return *placed;
    }
    void Draw(int begin, int end) {
      lighting.AddUniformSamples(Samples(), sp, random, begin, end, false, sums, counts);
    }
    Rgb Estimate() const { return lighting.QuadLightRadiance(index, sp, sums); }
    // Diffuse-only: the visible fraction is exactly 1, as uniform sampling finds it when no
    // ray is blocked, so skip the samples. A specular lobe needs them (without rays).
    void AssumeLit(int n) {
      if (HasSpecularLobe(*sp.material))
        lighting.AddUniformSamples(Samples(), sp, random, 0, n, true, sums, counts);
      else
        sums = {1, 1, Rgb(0.0f), 1};
    }
    // A corner below the point's horizon is hidden by the surface itself (the exact
    // irradiance already leaves that part of the light out), not by an occluder: only the
    // corners above the horizon are tested. QuadLightReaches guarantees there is one.
    // The corners' rays go as one packet.
    CornerTest Corners() {
      const QuadLight& light = lighting.scene_.description().quad_lights[index];
      constexpr int kLanes = RayPacket::kSize;
      alignas(32) float cx[kLanes] = {}, cy[kLanes] = {}, cz[kLanes] = {};
      bool tested[kLanes] = {}, visible[kLanes];
      int corner = 0;
      CornerTest test;
      for (const Vec2 st : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 1}, Vec2{1, 1}}) {
        const Vec3 c = QuadLightPoint(light, st.x, st.y);
        cx[corner] = c.x, cy[corner] = c.y, cz[corner] = c.z;
        tested[corner] = Dot(sp.normal, c - sp.point) > 0;
        test.tested += tested[corner++];
      }
      for (int j = corner; j < kLanes; ++j) cx[j] = cx[0], cy[j] = cy[0], cz[j] = cz[0];
      if (test.tested > 0) {
        VisibleTargets(lighting.scene_.accelerator(), sp.origin, sp.time, cx, cy, cz, nullptr,
                       tested, counts, visible);
        for (int j = 0; j < corner; ++j) test.visible += visible[j];
      }
      return test;
    }
  } domain{*this, index, sp, random, counts, {}, {}};
  const PenumbraResult result = shadows_.method == Method::kFpm
                                    ? Fpm(domain, shadows_.rays)
                                    : Tpm(domain, shadows_.rays, shadows_.eps);
  LightEstimate estimate;
  estimate.sums = domain.sums;
  estimate.umbra = result.region == PenumbraRegion::kUmbra;
  estimate.refined = result.refined();
  estimate.by_solid_angle = domain.placed && domain.placed->by_solid_angle();
  return estimate;
}

DirectLighting::LightEstimate DirectLighting::QuadrantMethod(int index, const ShadingPoint& sp,
                                                             const RandomStream& random,
                                                             PixelCounts& counts) const {
  // The light as SQM's domain (adaptive/sqm.h): a sample at light parameters (s, t).
  struct QuadrantLight {
    using Value = LightSampleSums;
    const DirectLighting& lighting;
    int index;
    const ShadingPoint& sp;
    PixelCounts& counts;
    QuadLightSamples samples;
    LightSampleSums Sample(uint64_t, Vec2 u) {
      return lighting.SampleTarget(index, sp, samples.At(u), false, counts);
    }
    Rgb Colour(const LightSampleSums& sums) const {
      return lighting.QuadLightRadiance(index, sp, sums);
    }
    static LightSampleSums Average(const std::array<LightSampleSums, 4>& v) {
      LightSampleSums sum = v[0];
      sum += v[1];
      sum += v[2];
      sum += v[3];
      return sum * 0.25f;
    }
  } domain{*this, index, sp, counts, SamplesOf(index, sp)};
  const SqmSettings sqm{shadows_.sqm_depth, shadows_.sqm_reuse, shadows_.eps};
  SqmResult result;
  LightEstimate estimate;
  estimate.sums = Sqm(domain, sqm, random, &result);
  estimate.refined = result.refined;
  estimate.by_solid_angle = domain.samples.by_solid_angle();
  return estimate;
}

LightSampleSums DirectLighting::SampleQuadLight(int index, const ShadingPoint& sp, Vec2 st,
                                                bool assume_visible, PixelCounts& counts) const {
  const QuadLight& light = scene_.description().quad_lights[index];
  return SampleQuadLightPoint(index, sp, QuadLightPoint(light, st.x, st.y), assume_visible, counts);
}

LightSampleSums DirectLighting::SampleQuadLightPoint(int index, const ShadingPoint& sp,
                                                     const Vec3& target, bool assume_visible,
                                                     PixelCounts& counts) const {
  const SampleGeometry geometry =
      LightSampleGeometry(target - sp.point, sp.normal, light_corners_[index].unit_normal);
  return SampleTarget(index, sp, {target, geometry.inverse_distance, geometry.weight},
                      assume_visible, counts);
}

LightSampleSums DirectLighting::SampleTarget(int index, const ShadingPoint& sp,
                                             const LightTarget& target, bool assume_visible,
                                             PixelCounts& counts) const {
  const QuadLight& light = scene_.description().quad_lights[index];
  const bool visible = assume_visible || Visible(scene_.accelerator(), sp.origin, target.point,
                                                 sp.time, counts, target.inverse_distance);
  return SampleSums(sp, light, target.point - sp.point, {target.inverse_distance, target.weight},
                    visible, HasSpecularLobe(*sp.material));
}

Rgb DirectLighting::QuadLightRadiance(int index, const ShadingPoint& sp,
                                      const LightSampleSums& sums) const {
  if (sums.count <= 0 || sums.visible_weight <= 0) return Rgb(0.0f);
  const QuadLightCorners& light = light_corners_[index];
  return QuadLightRadianceFrom(sp, light, QuadLightIrradiance(light, sp.point, sp.normal), sums);
}

}  // namespace adaptrace
