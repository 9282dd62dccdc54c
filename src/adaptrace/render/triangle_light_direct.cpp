// Triangle lights at a shading point, by every shadow method: the estimates of
// direct_lighting.h (exact unoccluded irradiance times the visible fraction of the samples'
// weights, plus the specular sum), over a triangle. The methods are adaptive/'s templates;
// a triangle light is one more domain of theirs:
//   hard     one ray to the centroid (to the centre of the part above the horizon where the
//            centroid is below it)
//   uniform  N rays placed by area or solid angle (TriangleLightSamples)
//   FPM/TPM  the corner test over the triangle's 3 vertices, then the uniform pattern
//   SQM      the triangle's 4 midpoint sub-triangles as its quadrants (TriangleQuadtreePoint),
//            by area whatever light_sampling says
//   auto     the quad lights' certificates and stopping (auto_light.h) over the triangle
#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/render/auto_light.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/triangle_light_sampling.h>
#include <adaptrace/util/effect_timer.h>

#include <algorithm>
#include <optional>

namespace adaptrace {

namespace {

// One triangle light at one shading point: its samples' sums and their radiance.
struct TriangleAtPoint {
  const Accelerator& accelerator;
  const TriangleLightGeometry& light;
  const ShadingPoint& sp;
  PixelCounts& counts;
  bool specular;

  LightSampleSums Sums(const LightTarget& t, bool visible) const {
    LightSampleSums sums;
    sums.count = 1;
    sums.total_weight = t.weight;
    if (!visible || t.weight <= 0) return sums;
    sums.visible_weight = t.weight;
    if (specular) {
      const Vec3 wi = (t.point - sp.point) * t.inverse_distance;
      sums.specular =
          BlinnPhongSpecular(*sp.material, sp.normal, sp.wo, wi) * light.radiance * t.weight;
    }
    return sums;
  }
  LightTarget Target(const Vec3& point) const {
    const SampleGeometry g = LightSampleGeometry(point - sp.point, sp.normal, light.unit_normal);
    return {point, g.inverse_distance, g.weight};
  }
  // One sample with its shadow ray (unless assume_visible).
  LightSampleSums Sample(const LightTarget& t, bool assume_visible) const {
    bool visible = assume_visible;
    if (!visible) {
      ++counts.rays.shadow;
      visible =
          !accelerator.Occluded(ShadowRayTowards(sp.origin, t.point, sp.time, t.inverse_distance));
    }
    return Sums(t, visible);
  }
  // Up to RayPacket::kSize targets' shadow rays as one packet; visible[j] for j < n.
  void VisibleTargets(const LightTarget* targets, int n, bool* visible) const {
    constexpr int kLanes = RayPacket::kSize;
    RayPacket rays;
    bool active[kLanes];
    for (int j = 0; j < kLanes; ++j) {
      const LightTarget& t = targets[j < n ? j : 0];
      ShadowRayTo(rays, j, sp.origin, sp.time, t.point.x, t.point.y, t.point.z, t.inverse_distance);
      active[j] = j < n;
    }
    bool occluded[kLanes];
    accelerator.OccludedPacket(rays, active, occluded);
    for (int j = 0; j < n; ++j) visible[j] = !occluded[j];
    counts.rays.shadow += static_cast<uint32_t>(n);
  }
  // Samples [begin, end) of the uniform pattern, their rays in packets, each one's sums
  // given to on_sample in order.
  template <class OnSample>
  void ForSamples(const TriangleLightSamples& samples, const RandomStream& random, int begin,
                  int end, bool assume_visible, OnSample&& on_sample) const {
    constexpr int kBlock = RayPacket::kSize;
    for (int k0 = begin; k0 < end; k0 += kBlock) {
      const int n = std::min(kBlock, end - k0);
      LightTarget targets[kBlock];
      for (int j = 0; j < n; ++j)
        targets[j] = samples.At(random.Uniform2D(static_cast<uint64_t>(k0 + j)));
      bool visible[kBlock];
      if (!assume_visible) VisibleTargets(targets, n, visible);
      for (int j = 0; j < n; ++j) on_sample(Sums(targets[j], assume_visible || visible[j]));
    }
  }
  // Samples [begin, end) of the uniform pattern added to sums.
  void AddSamples(const TriangleLightSamples& samples, const RandomStream& random, int begin,
                  int end, bool assume_visible, LightSampleSums& sums) const {
    ForSamples(samples, random, begin, end, assume_visible,
               [&](const LightSampleSums& sample) { sums += sample; });
  }
  Rgb Radiance(const LightSampleSums& sums) const {
    if (sums.count <= 0 || sums.visible_weight <= 0) return Rgb(0.0f);
    const Rgb irradiance = TriangleLightIrradiance(light, sp.point, sp.normal);
    const float visible_fraction = sums.visible_weight / sums.total_weight;
    return sp.material->diffuse / kPi * irradiance * visible_fraction +
           sums.specular * (light.area / sums.count);
  }
  // The hard method's target: the centroid, or the centre of the part above the horizon.
  LightTarget HardTarget() const {
    const LightTarget centroid = Target(light.centroid);
    if (centroid.weight > 0) return centroid;
    return Target(TriangleLightCentreAboveHorizon(light, sp.point, sp.normal));
  }
};

// The triangle as FPM and TPM's domain (adaptive/penumbra_methods.h).
struct PenumbraTriangle {
  const TriangleAtPoint& at;
  LightSampling sampling;
  const RandomStream& random;
  LightSampleSums sums;
  std::optional<TriangleLightSamples> placed;

  const TriangleLightSamples& Samples() {
    if (!placed) placed.emplace(at.light, at.sp.point, at.sp.normal, sampling);
    return *placed;
  }
  void Draw(int begin, int end) { at.AddSamples(Samples(), random, begin, end, false, sums); }
  Rgb Estimate() const { return at.Radiance(sums); }
  void AssumeLit(int n) {
    if (at.specular)
      at.AddSamples(Samples(), random, 0, n, true, sums);
    else
      sums = {1, 1, Rgb(0.0f), 1};
  }
  // The vertices above the point's horizon, one ray each (one packet).
  CornerTest Corners() {
    LightTarget targets[3];
    int tested = 0;
    for (const Vec3& v : at.light.vertices)
      if (Dot(at.sp.normal, v - at.sp.point) > 0) targets[tested++] = at.Target(v);
    CornerTest test;
    test.tested = tested;
    if (tested == 0) return test;
    bool visible[3];
    at.VisibleTargets(targets, tested, visible);
    for (int j = 0; j < tested; ++j) test.visible += visible[j];
    return test;
  }
};

// The triangle as SQM's domain (adaptive/sqm.h): quadrants are midpoint sub-triangles.
struct QuadrantTriangle {
  using Value = LightSampleSums;
  const TriangleAtPoint& at;
  LightSampleSums Sample(uint64_t, Vec2 u) {
    return at.Sample(at.Target(TriangleQuadtreePoint(at.light.vertices, u)), false);
  }
  Rgb Colour(const LightSampleSums& sums) const { return at.Radiance(sums); }
  static LightSampleSums Average(const std::array<LightSampleSums, 4>& v) {
    LightSampleSums sum = v[0];
    sum += v[1];
    sum += v[2];
    sum += v[3];
    return sum * 0.25f;
  }
};

}  // namespace

void DirectLighting::SetUpTriangleLights() {
  const auto& lights = scene_.description().triangle_lights;
  for (const TriangleLight& light : lights) triangle_lights_.emplace_back(light);
  if (static_cast<int>(lights.size()) <= kLoopedTriangleLights) return;
  double total = 0;
  for (const TriangleLightGeometry& l : triangle_lights_) {
    total += std::max(0.0, double(Luminance(l.radiance)) * l.area);
    triangle_cdf_.push_back(total);
  }
  if (!(total > 0)) {  // nothing emits: nothing to pick
    triangle_cdf_.assign(triangle_lights_.size(), 0.0);
    return;
  }
  for (double& c : triangle_cdf_) c /= total;
}

Rgb DirectLighting::TriangleLights(const ShadingPoint& sp, const RandomStream& path,
                                   PixelCounts& counts) const {
  const int count = static_cast<int>(triangle_lights_.size());
  if (!PicksTriangleLights()) {
    Rgb radiance(0.0f);
    for (int i = 0; i < count; ++i)
      if (TriangleLightReaches(triangle_lights_[i], sp.point, sp.normal))
        radiance += EstimateTriangleLight(i, sp, path, counts);
    return radiance;
  }
  if (!(triangle_cdf_.back() > 0)) return Rgb(0.0f);
  // One light, by power, from the stream after the lights' own.
  const uint64_t pick_stream = streams::kShadow + light_corners_.size() + triangle_lights_.size();
  const double u = path.Child(pick_stream).Uniform(0);
  const int i = static_cast<int>(std::upper_bound(triangle_cdf_.begin(), triangle_cdf_.end(), u) -
                                 triangle_cdf_.begin());
  const int picked = std::min(i, count - 1);
  const double probability = triangle_cdf_[picked] - (picked > 0 ? triangle_cdf_[picked - 1] : 0.0);
  if (!(probability > 0) || !TriangleLightReaches(triangle_lights_[picked], sp.point, sp.normal))
    return Rgb(0.0f);
  return EstimateTriangleLight(picked, sp, path, counts) * static_cast<float>(1.0 / probability);
}

Rgb DirectLighting::EstimateTriangleLight(int index, const ShadingPoint& sp,
                                          const RandomStream& path, PixelCounts& counts) const {
  const bool timed = shadows_.method != Method::kBaseline;
  const EffectTimer timer(timed ? EffectTimer::Bit(Effect::kShadows) : 0);
  const int shadow_rays_before = static_cast<int>(counts.rays.shadow);
  const TriangleAtPoint at{scene_.accelerator(), triangle_lights_[index], sp, counts,
                           HasSpecularLobe(*sp.material)};
  const auto random = [&] {
    return path.Child(streams::kShadow + light_corners_.size() + static_cast<uint64_t>(index));
  };
  LightSampleSums sums;
  bool umbra = false, refined = false, by_solid_angle = false;
  switch (shadows_.method) {
    case Method::kBaseline:
      sums = at.Sample(at.HardTarget(), false);
      break;
    case Method::kFpm:
    case Method::kTpm: {
      const RandomStream stream = random();
      PenumbraTriangle domain{at, light_sampling_, stream, {}, {}};
      const PenumbraResult result = shadows_.method == Method::kFpm
                                        ? Fpm(domain, shadows_.rays)
                                        : Tpm(domain, shadows_.rays, shadows_.eps);
      sums = domain.sums;
      umbra = result.region == PenumbraRegion::kUmbra;
      refined = result.refined();
      by_solid_angle = domain.placed && domain.placed->by_solid_angle();
      break;
    }
    case Method::kSqm: {
      QuadrantTriangle domain{at};
      const SqmSettings sqm{shadows_.sqm_depth, shadows_.sqm_reuse, shadows_.eps};
      SqmResult result;
      sums = Sqm(domain, sqm, random(), &result);
      refined = result.refined;
      break;
    }
    case Method::kAuto: {  // as for quad lights (auto_light.h), the triangle's corners
      const auto& v = at.light.vertices;
      const LightCertificate certificate =
          CertifyLight(scene_.accelerator(), sp, {v[0], v[1], v[2], v[2]},
                       static_cast<int>(light_corners_.size()) + index, counts);
      const bool lit = certificate == LightCertificate::kLit;
      if (certificate == LightCertificate::kBlocked) {
        umbra = true;
      } else if (lit && !at.specular) {
        sums = {1, 1, Rgb(0.0f), 1};
      } else {
        const TriangleLightSamples samples(at.light, sp.point, sp.normal, light_sampling_);
        const RandomStream stream = random();
        auto domain = MakeAutoLightDomain(
            [&](int begin, int end, bool assume_visible, const auto& on_sample) {
              at.ForSamples(samples, stream, begin, end, assume_visible, on_sample);
            },
            lit,
            sp.material->diffuse / kPi * TriangleLightIrradiance(at.light, sp.point, sp.normal),
            at.light.area);
        const AutoResult result = Auto(domain, auto_settings_);
        counts.effect(Effect::kShadows).AddError(result.error);
        sums = domain.sums;
        refined = result.refined;
        by_solid_angle = samples.by_solid_angle();
      }
      break;
    }
    default: {
      const TriangleLightSamples samples(at.light, sp.point, sp.normal, light_sampling_);
      at.AddSamples(samples, random(), 0, shadows_.rays, false, sums);
      by_solid_angle = samples.by_solid_angle();
    }
  }
  // Every sample below the horizon (by area): one ray to the part above it decides.
  if (!umbra && !by_solid_angle && !(sums.total_weight > 0)) {
    const LightTarget above =
        at.Target(TriangleLightCentreAboveHorizon(at.light, sp.point, sp.normal));
    sums = at.Sample(above, false);
  }
  const int rays = static_cast<int>(counts.rays.shadow) - shadow_rays_before;
  counts.effect(Effect::kShadows).AddPoint(static_cast<uint32_t>(rays), refined);
  return umbra ? Rgb(0.0f) : at.Radiance(sums);
}

}  // namespace adaptrace
