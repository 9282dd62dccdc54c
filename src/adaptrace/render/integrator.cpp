#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/render/dielectric.h>
#include <adaptrace/render/glossy_auto.h>
#include <adaptrace/render/glossy_light_sampling.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/lobe_gate.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/nested_auto.h>
#include <adaptrace/render/reflection_rays.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/sampling.h>
#include <adaptrace/render/surface_setup.h>
#include <adaptrace/render/textures.h>
#include <adaptrace/util/effect_timer.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace adaptrace {

Vec3 OffsetRayOrigin(const SurfaceHit& hit, const Vec3& face_normal, const Vec3& direction) {
  // hit.scale already covers the point's own coordinates (Accelerator fills it so).
  const float distance = kRayOffsetPerScale * hit.scale + 1e-30f;
  const Vec3 offset = face_normal * distance;
  return Dot(direction, face_normal) >= 0 ? hit.point + offset : hit.point - offset;
}

Integrator::Integrator(const Scene& scene, const RenderSettings& settings)
    : scene_(scene),
      settings_(settings),
      direct_(scene, settings.shadows, settings.light_sampling,
              settings.shadows.method == Method::kAuto
                  ? NestedAutoSettings(settings, Effect::kShadows)
                  : AutoSettings{}),
      glossy_auto_(settings.glossy.method == Method::kAuto
                       ? NestedAutoSettings(settings, Effect::kGlossy)
                       : AutoSettings{}),
      draws_from_paths_(settings.shadows.method != Method::kBaseline ||
                        settings.glossy.method != Method::kBaseline ||
                        direct_.PicksTriangleLights() || direct_.environment()),
      max_depth_(scene.description().max_depth) {
  for (const Material& m : scene.description().materials) material_paths_.push_back(PathsFor(m));
  const SceneDescription& d = scene.description();
  texture_spread_ = 2 * std::tan(d.camera.vertical_fov_degrees * kPi / 360) /
                    static_cast<float>(std::max(d.image.height, 1));
}

Integrator::MaterialPaths Integrator::PathsFor(const Material& m) const {
  const bool transmits = MaxComponent(m.transmissive) > 0;
  return {transmits, !transmits && IsMirror(m),
          m.roughness > 0 && settings_.glossy.method != Method::kBaseline,
          m.emission + m.diffuse * scene_.description().ambient, m.textures.Any()};
}

void Integrator::LookUpTextures(const Ray& ray, const SurfaceHit& hit, const Vec3& wo,
                                const Vec3& face_normal, Material* textured) const {
  const float width =
      TextureFootprint(texture_spread_, hit.t, ray.direction, wo, face_normal, hit.uv_density);
  TexturedMaterial(scene_.description().textures, scene_.material(hit.material), hit.u, hit.v,
                   width, textured);
}

Rgb Integrator::Li(const Ray& ray, const PathState& state, const RandomStream& random,
                   PixelCounts& counts) const {
  SurfaceHit hit;
  const bool found = scene_.accelerator().Intersect(ray, &hit);
  return Shade(ray, found ? &hit : nullptr, state, random, counts);
}

Rgb Integrator::Shade(const Ray& ray, const SurfaceHit* hit, const PathState& state,
                      const RandomStream& random, PixelCounts& counts) const {
  return Finite(ShadeSurface(ray, hit, state, random, counts), counts);
}

Rgb Integrator::Finite(const Rgb& radiance, PixelCounts& counts) {
  if (IsFinite(radiance)) [[likely]]
    return radiance;
  // Never let a NaN or infinity reach the image: count it (stats) and stop it here.
  assert(!"non-finite radiance");
  ++counts.nonfinite;
  return Rgb(0.0f);
}

Rgb Integrator::SeenLight(const Ray& ray, const SurfaceHit& hit) const {
  const float facing = Dot(hit.geometric_normal, Normalize(-ray.direction));
  if (!(facing > 0)) return Rgb(0.0f);
  const SceneDescription& scene = scene_.description();
  const size_t quads = scene.quad_lights.size();
  const size_t light = static_cast<size_t>(hit.light);
  return light < quads ? scene.quad_lights[light].radiance
                       : scene.triangle_lights[light - quads].radiance;
}

bool Integrator::BeginSurface(const Ray& ray, const SurfaceHit* hit, Rgb* radiance,
                              ShadingPoint* sp, Vec3* face_normal,
                              std::optional<Material>* textured) const {
  if (!hit) {
    *radiance = Background(ray);
    return false;
  }
  if (hit->light >= 0) {  // looking at an area light
    *radiance = SeenLight(ray, *hit);
    return false;
  }
  const float direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const float geometric[3] = {hit->geometric_normal.x, hit->geometric_normal.y,
                              hit->geometric_normal.z};
  const float shading[3] = {hit->shading_normal.x, hit->shading_normal.y, hit->shading_normal.z};
  const float point[3] = {hit->point.x, hit->point.y, hit->point.z};
  const SurfaceFrame<float> s = SetUpSurface(direction, geometric, shading, point, hit->scale);
  const Material& m = scene_.material(hit->material);
  sp->point = hit->point;
  sp->normal = {s.normal[0], s.normal[1], s.normal[2]};
  sp->origin = {s.origin[0], s.origin[1], s.origin[2]};
  sp->wo = {s.wo[0], s.wo[1], s.wo[2]};
  sp->material = &m;
  sp->time = ray.time;
  *face_normal = {s.face[0], s.face[1], s.face[2]};
  if (PathsOf(m).textured) [[unlikely]] {
    LookUpTextures(ray, *hit, sp->wo, *face_normal, &textured->emplace());
    sp->material = &**textured;
  }
  *radiance = PathsOf(*sp->material).emitted;
  return true;
}

Rgb Integrator::ShadeSurface(const Ray& ray, const SurfaceHit* hit, const PathState& state,
                             const RandomStream& random, PixelCounts& counts) const {
  Rgb radiance;
  ShadingPoint sp;
  Vec3 face_normal;
  std::optional<Material> textured;  // the hit's own material, when its material is textured
  if (!BeginSurface(ray, hit, &radiance, &sp, &face_normal, &textured)) return radiance;
  radiance += direct_.Estimate(sp, random, counts);
  AddIndirect(ray, *hit, sp, face_normal, state, random, counts, radiance);
  return radiance;
}

bool Integrator::Reflects(const Material& m, const PathState& state) const {
  return state.depth < max_depth_ && PathsOf(m).reflects;
}

bool Integrator::ReflectsGlossy(const Material& m) const { return PathsOf(m).glossy; }

bool Integrator::MirrorReflects(const Material& m, const PathState& state) const {
  return Reflects(m, state) && !ReflectsGlossy(m);
}

bool Integrator::GlossyContinues(const Material& m, const PathState& state) const {
  return state.glossy_branched && Reflects(m, state) && ReflectsGlossy(m);
}

void Integrator::AddIndirect(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                             const Vec3& face_normal, const PathState& state,
                             const RandomStream& random, PixelCounts& counts, Rgb& radiance) const {
  if (state.depth >= max_depth_) return;
  const Material& m = *sp.material;
  if (PathsOf(m).transmits) {
    radiance += Dielectric(ray, hit, sp, state, random, counts);
  } else if (Reflects(m, state)) {
    radiance += Reflection(ray, sp, face_normal, state, random, counts);
  }
}

Rgb Integrator::Reflection(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                           const PathState& state, const RandomStream& random,
                           PixelCounts& counts) const {
  const Material& m = *sp.material;
  if (ReflectsGlossy(m)) return Glossy(ray, sp, face_normal, state, random, counts);
  // Perfect mirror (also a rough material when glossy reflection is off): a lane of
  // TraceMirrorBounces, through the packet query so the ray gets the bits it gets there.
  Ray reflected;
  MirrorRay(sp, face_normal, ray.time, counts, &reflected);
  HitPacket hits;
  scene_.accelerator().IntersectPacket(&reflected, 1, &hits);
  const SurfaceHit hit = hits[0];
  const PathState next{state.depth + 1, state.glossy_branched};
  return m.reflective * Shade(reflected, hits.found[0] ? &hit : nullptr, next,
                              Branch(random, streams::kBounce), counts);
}

Rgb Integrator::Glossy(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                       const PathState& state, const RandomStream& random,
                       PixelCounts& counts) const {
  if (state.glossy_branched)  // deeper: one ray, no branching, as a packet's lane would
    return TraceGlossyContinuation(ray, sp, face_normal, state, random, counts);
  const Material& m = *sp.material;
  const GlossyLobe lobe{MirrorDirection(sp), GlossyExponent(m.roughness),
                        random.Child(streams::kGlossy)};
  const EffectTimer timer(EffectTimer::Bit(Effect::kGlossy));
  const EffectSettings& glossy = settings_.glossy;
  const uint32_t light_rays_before = counts.glossy_light_rays;
  // With MIS the lights are sampled too (glossy_light_sampling.h); it needs a sample of each
  // kind, so at least two.
  std::optional<GlossyLights> lights;
  // Triangle lights too, unless there are so many that direct light picks among them.
  static const std::vector<TriangleLightGeometry> kNoTriangles;
  const auto& triangles = direct_.PicksTriangleLights() ? kNoTriangles : direct_.triangle_lights();
  // Auto samples the lobe alone where no light can add to it (lobe_gate.h): light samples
  // there cost their sampling and shadow rays and add nothing the lobe's misses.
  const bool lobe_only = glossy.method == Method::kAuto && triangles.empty() &&
                         !direct_.environment() &&
                         !EmitterInLobe(direct_.light_corners(), sp.point, lobe.mirror,
                                        lobe.exponent, kLobeOnlyDensity);
  const bool pairs =
      settings_.glossy_mis && glossy.rays >= 2 &&
      !(direct_.light_corners().empty() && triangles.empty() && !direct_.environment());
  if (pairs && !lobe_only) {
    lights.emplace(scene_.description().quad_lights, direct_.light_corners(), triangles, sp,
                   face_normal, lobe.mirror, lobe.exponent, direct_.light_sampling(),
                   direct_.environment());
    if (lights->empty()) lights.reset();
  }
  // Glossy ray j goes along lobe sample j and continues on path stream kGlossyPath + j.
  // Rays [begin, end) (at most kMaxSortedLobeSamples) into colours[0, end - begin).
  const auto trace = [&](int begin, int end, Rgb* colours, SurfaceKey* keys = nullptr) {
    TraceLobeSamples(lobe, sp, face_normal, ray.time, state, random, begin, end, counts, colours,
                     lights ? &*lights : nullptr, keys);
  };
  // Light samples [begin, end): what each adds into values[0, end - begin), their shadow
  // rays traced in packets (a sample that can add nothing shoots none).
  const RandomStream light_stream = random.Child(streams::kGlossyLight);
  const auto light_samples = [&](int begin, int end, Rgb* values) {
    constexpr int kLanes = RayPacket::kSize;
    for (int j0 = begin; j0 < end; j0 += kLanes) {
      const int n = std::min(kLanes, end - j0);
      RayPacket rays;
      bool active[kLanes] = {};
      Rgb value[kLanes];
      GlossyLights::Sample s;
      for (int i = 0; i < kLanes; ++i) {  // lanes past n repeat the last sample, inactive
        if (i < n) s = lights->Draw(light_stream.Uniform2D(static_cast<uint64_t>(j0 + i)));
        const Vec3& t = s.target.point;
        ShadowRayTo(rays, i, sp.origin, ray.time, t.x, t.y, t.z, s.target.inverse_distance);
        if (s.infinite) {  // the environment's: along its direction, to infinity
          rays.direction_x[i] = s.direction.x, rays.direction_y[i] = s.direction.y;
          rays.direction_z[i] = s.direction.z;
          rays.tmax[i] = std::numeric_limits<float>::infinity();
        }
        value[i] = s.value;
        active[i] = i < n && MaxComponent(s.value) > 0;
      }
      bool occluded[kLanes];
      scene_.accelerator().OccludedPacket(rays, active, occluded);
      for (int i = 0; i < n; ++i) {
        counts.rays.shadow += active[i];
        counts.glossy_light_rays += active[i];
        values[j0 - begin + i] = active[i] && !occluded[i] ? value[i] : Rgb(0.0f);
      }
    }
  };

  // The lobe as adaptive glossy's domain (adaptive/adaptive_glossy.h). Lobe only: sample k
  // is glossy ray k, the estimate their mean. With MIS: sample k is lobe sample k / 2 (even
  // k) or light sample k / 2 (odd k), the estimate the mean of each kind, added.
  struct Lobe {
    const decltype(trace)& trace_rays;
    const decltype(light_samples)& light_rays;
    bool mis;
    Rgb sum{0.0f}, light_sum{0.0f};
    int drawn = 0;
    static int Lobes(int k) { return (k + 1) / 2; }  // lobe samples among the first k
    void Draw(int begin, int end) {
      if (mis) {
        DrawLobe(Lobes(begin), Lobes(end));
        for (int j0 = begin / 2; j0 < end / 2; j0 += kMaxSortedLobeSamples) {
          const int j1 = std::min(end / 2, j0 + kMaxSortedLobeSamples);
          Rgb values[kMaxSortedLobeSamples];
          light_rays(j0, j1, values);
          for (int j = j0; j < j1; ++j) light_sum += values[j - j0];
        }
      } else {
        DrawLobe(begin, end);
      }
      drawn = end;
    }
    void DrawLobe(int begin, int end) {
      for (int k0 = begin; k0 < end; k0 += kMaxSortedLobeSamples) {
        const int k1 = std::min(end, k0 + kMaxSortedLobeSamples);
        Rgb colours[kMaxSortedLobeSamples];
        trace_rays(k0, k1, colours);
        for (int k = k0; k < k1; ++k) sum += colours[k - k0];
      }
    }
    // The four test samples, each scaled so that their mean is the estimate.
    std::array<Rgb, 4> Probe() {
      std::array<Rgb, 4> test;
      if (!mis) {
        trace_rays(0, 4, test.data());
        for (int k = 0; k < 4; ++k) sum += test[k];
      } else {
        Rgb lobe[2];
        trace_rays(0, 2, lobe);
        Rgb light[2];
        light_rays(0, 2, light);
        sum = lobe[0] + lobe[1], light_sum = light[0] + light[1];
        test = {lobe[0] * 2.0f, light[0] * 2.0f, lobe[1] * 2.0f, light[1] * 2.0f};
      }
      drawn = 4;
      return test;
    }
    Rgb Sum() const { return Estimate() * static_cast<float>(drawn); }
    Rgb Estimate() const {
      if (!mis) return sum / static_cast<float>(drawn);
      const int lights = drawn / 2;
      const Rgb lobe = sum / static_cast<float>(Lobes(drawn));
      return lights > 0 ? lobe + light_sum / static_cast<float>(lights) : lobe;
    }
  } lobe_domain{trace, light_samples, lights.has_value()};
  if (glossy.method == Method::kAuto) {
    // Auto's pairs of a lobe and a light sample, checks and gates: glossy_auto.h.
    const bool mis = lights.has_value();
    const auto draw = [&](int begin, int end, Rgb* values, SurfaceKey* keys) {
      for (int k0 = begin; k0 < end; k0 += kMaxSortedLobeSamples) {
        const int k1 = std::min(end, k0 + kMaxSortedLobeSamples);
        Rgb light[kMaxSortedLobeSamples];
        trace(k0, k1, values + (k0 - begin), keys + (k0 - begin));
        if (mis) light_samples(k0, k1, light);
        for (int k = k0; k < k1; ++k)
          values[k - begin] =
              m.reflective * (mis ? values[k - begin] + light[k - k0] : values[k - begin]);
      }
    };
    // (lobe_only: no light reaches even the wider lobe, so none is in the gate's.)
    GlossyAutoDomain<decltype(draw)> domain{
        draw,
        !lobe_only && EmitterInLobe(direct_.light_corners(), sp.point, lobe.mirror, lobe.exponent),
        {}};
    AutoSettings stopping = glossy_auto_;
    if (settings_.sampler != SampleSequence::kIndependent)
      stopping.variance_exponent = kGlossyAutoVarianceExponent;
    // Pairs of rays (or lobe samples where pairs would be): half the counts.
    if (mis || (lobe_only && pairs)) {
      stopping.min_samples = std::max(1, stopping.min_samples / 2);
      stopping.max_samples = std::max(1, stopping.max_samples / 2);
      stopping.gated_samples = std::max(stopping.min_samples, stopping.gated_samples / 2);
    }
    ScaleGlossyAutoMinimum(stopping);
    const AutoResult result = Auto(domain, stopping);
    BasicEffectCounts<uint32_t>& glossy_counts = counts.effect(Effect::kGlossy);
    glossy_counts.AddPoint(
        static_cast<uint32_t>(result.samples) + (counts.glossy_light_rays - light_rays_before),
        result.refined);
    glossy_counts.AddError(result.error);
    return result.colour;
  }
  Refinement refinement;
  if (glossy.method == Method::kAdaptive) {
    refinement = AdaptiveGlossy(lobe_domain, glossy.rays, glossy.eps);
  } else {
    lobe_domain.Draw(0, glossy.rays);
    refinement.samples = glossy.rays;
  }
  // The rays shot: the lobe's, and the light samples' that could add light.
  const uint32_t rays =
      static_cast<uint32_t>(lights ? Lobe::Lobes(refinement.samples) : refinement.samples);
  counts.effect(Effect::kGlossy)
      .AddPoint(rays + (counts.glossy_light_rays - light_rays_before), refinement.refined);
  if (!lights) return m.reflective * lobe_domain.sum / static_cast<float>(refinement.samples);
  return m.reflective * lobe_domain.Estimate();
}

Rgb Integrator::Dielectric(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                           const PathState& state, const RandomStream& random,
                           PixelCounts& counts) const {
  const Material& m = *sp.material;
  const Vec3 d = Normalize(ray.direction);
  // Entering when the ray meets the outward geometric normal head-on.
  const bool entering = Dot(d, hit.geometric_normal) < 0;
  const Vec3 facing = entering ? hit.geometric_normal : -hit.geometric_normal;
  const float eta = entering ? 1.0f / m.ior : m.ior;
  const float fresnel = FresnelDielectric(-Dot(d, facing), eta);
  const PathState next{state.depth + 1, state.glossy_branched};
  Rgb radiance(0.0f);

  Ray reflected;
  reflected.direction = Reflect(d, facing);
  reflected.origin = OffsetRayOrigin(hit, facing, reflected.direction);
  reflected.time = ray.time;
  ++counts.rays.reflection;
  radiance +=
      Rgb(fresnel) * Li(reflected, next, Branch(random, streams::kReflectionBranch), counts);

  if (const auto refracted = Refract(d, facing, eta); refracted && fresnel < 1) {
    Ray transmitted;
    transmitted.direction = *refracted;
    transmitted.origin = OffsetRayOrigin(hit, facing, transmitted.direction);
    transmitted.time = ray.time;
    ++counts.rays.refraction;
    radiance += m.transmissive * (1 - fresnel) *
                Li(transmitted, next, Branch(random, streams::kRefractionBranch), counts);
  }
  return radiance;
}

}  // namespace adaptrace
