#pragma once
// Direct light at a shading point: point lights with one shadow ray each, quad lights
// either as the paper's "perfect shadows" (one ray to the centre) or with N shadow rays to
// random points of the light (soft shadows).
//
// Radiometry: the diffuse term always uses the light's exact unoccluded irradiance
// (QuadLightIrradiance); shadow rays only estimate the visible fraction of it, weighted by
// the irradiance integrand g = cos(theta) cos(theta_light) / r^2:
//     diffuse  = kd / pi * E_exact * (sum_k V_k g_k) / (sum_k g_k)
//     specular = A / N * sum_k f_s(w_k) L V_k g_k
// so a point known to be fully lit gets the exact, noise-free diffuse contribution, and a
// point in the umbra gets exactly zero. Both converge to the true integral as N grows.
//
// Where the samples go on the light: uniformly over its area, or (the default) over the
// solid angle of its part above the point's horizon, with the weights of
// quad_light_sampling.h in place of g. By area, when every sample lands on the part of the
// light below the point's horizon (their weights are all zero), one more ray goes to the
// centre of the part above it; by solid angle no sample lands there.
//
// Methods (the paper's names):
//   hard     one ray to the centre ("perfect shadows"); where the centre is below the
//            point's horizon, to the centre of the part of the light above it
//   uniform  N rays to uniformly random points of the light (or of its solid angle)
//   FPM      rays to the 4 corners: all unblocked = fully lit (the N samples are taken
//            without rays, so the result equals uniform's wherever uniform sees no
//            occluder), all blocked = umbra (zero), otherwise the penumbra: the full N
//   TPM      the corner test, then in the penumbra 4, 8, 16, ... rays until the light's
//            contribution moves by < eps, or N
//   SQM      one ray per light quadrant, recursing into quadrants whose contribution
//            differs from the mean by > eps, to sqm_depth levels
//   auto     certificates first: when nothing in the scene comes near the volume that the
//            point's shadow rays sweep (accel/light_volume.h), the light is fully visible
//            and needs no ray; when the first thing the ray to a corner meets blocks every
//            ray of that volume, the point is in the umbra. Otherwise statistical stopping
//            (adaptive/auto_method.h): a forced minimum, doubling until the estimated relMSE
//            of the light's share is below the point's target (render/nested_auto.h);
//            samples that disagree (some blocked, some not) raise the floor to the gated
//            count, and samples that all agree are charged the error they cannot show

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/render/environment_light.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/quad_light_sampling.h>
#include <adaptrace/render/ray_counts.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/render_settings.h>

#include <optional>
#include <vector>

namespace adaptrace {

// What direct lighting needs to know about the point being shaded.
struct ShadingPoint {
  Vec3 point;
  Vec3 normal;  // shading normal, turned towards the viewer
  Vec3 origin;  // where rays leaving the point start (offset against acne)
  Vec3 wo;      // towards the viewer
  const Material* material;
  float time;  // shutter fraction of the ray that found the point
};

struct ShadingPacket;  // packets/shading_packet.h

// Sums over shadow samples of one quad light at one point; the estimate follows from them.
struct LightSampleSums {
  float visible_weight = 0;  // sum of V_k g_k
  float total_weight = 0;    // sum of g_k
  Rgb specular{0.0f};        // sum of f_s(w_k) L V_k g_k
  float count = 0;           // samples (SQM averages quadrants, so it need not be whole)

  LightSampleSums& operator+=(const LightSampleSums& o) {
    visible_weight += o.visible_weight, total_weight += o.total_weight;
    specular += o.specular, count += o.count;
    return *this;
  }
  LightSampleSums operator*(float w) const {
    return {visible_weight * w, total_weight * w, specular * w, count * w};
  }
};

// EstimatePacket and its helpers are defined with the SIMD executor in
// packets/packet_direct_light.cpp.
class DirectLighting {
 public:
  // `auto_settings`: the stopping settings of --shadows auto (render/nested_auto.h).
  DirectLighting(const Scene& scene, const EffectSettings& shadows,
                 LightSampling light_sampling = LightSampling::kArea,
                 const AutoSettings& auto_settings = {});

  Rgb Estimate(const ShadingPoint& sp, const RandomStream& path, PixelCounts& counts) const;
  // Estimate() at up to kPacketSize points at once: direct[i] for each i < count with
  // active[i], bit for bit and count for count what Estimate gives lane by lane. With hard
  // shadows the points go through the light's closed forms together (SIMD lanes) and their
  // shadow rays to Embree as one packet per light; with a few uniform samples per point
  // the points' shadow rays fill packets together.
  void EstimatePacket(const ShadingPacket& sp, const bool* active, int count,
                      const RandomStream* paths, PixelCounts* const* counts, Rgb* direct) const;

  // One shadow sample of quad light `light` at light parameters (s, t) (by area); traces a
  // shadow ray unless `assume_visible`. Public for the tests and the adaptive methods.
  LightSampleSums SampleQuadLight(int light, const ShadingPoint& sp, Vec2 st, bool assume_visible,
                                  PixelCounts& counts) const;
  // Where the samples of quad light `light` go, seen from sp, by the configured sampling.
  QuadLightSamples SamplesOf(int light, const ShadingPoint& sp) const;
  LightSampling light_sampling() const { return light_sampling_; }
  // Per quad light (as SceneDescription::quad_lights), worked out once.
  const std::vector<QuadLightCorners>& light_corners() const { return light_corners_; }
  // Radiance from the sums: the formulas above.
  Rgb QuadLightRadiance(int light, const ShadingPoint& sp, const LightSampleSums& sums) const;

  // Triangle lights (triangle_light_direct.cpp): per light, as SceneDescription::
  // triangle_lights, worked out once.
  const std::vector<TriangleLightGeometry>& triangle_lights() const { return triangle_lights_; }
  // Triangle light `light` at sp by the configured method, counted once for the shadows
  // effect, as EstimateQuadLight; its samples come from stream kShadow + (quad lights) + light.
  Rgb EstimateTriangleLight(int light, const ShadingPoint& sp, const RandomStream& path,
                            PixelCounts& counts) const;
  // With more than this many triangle lights a point estimates one, picked in proportion to
  // its power (radiance luminance x area), divided by its probability; up to it, every one.
  static constexpr int kLoopedTriangleLights = 8;
  bool PicksTriangleLights() const { return !triangle_cdf_.empty(); }
  // The environment light, or null (environment_light_direct.cpp).
  const EnvironmentSampler* environment() const { return environment_ ? &*environment_ : nullptr; }

 private:
  // What a method found at a point for one light, before it becomes radiance.
  struct LightEstimate {
    LightSampleSums sums;
    bool umbra = false;           // the corner test says no part of the light is visible
    bool refined = false;         // the method's test asked for more rays
    bool by_solid_angle = false;  // the samples were placed by solid angle (none below the horizon)
    std::optional<Rgb> irradiance;  // the light's exact irradiance, where the method needed it
  };

  Rgb PointLights(const ShadingPoint& sp, PixelCounts& counts) const;
  // Spot and directional lights, one shadow ray each, like point lights; added after them
  // where the scene has any (punctual_lights.cpp).
  Rgb SpotAndDirectionalLights(const ShadingPoint& sp, PixelCounts& counts) const;
  // All triangle lights (or the one picked) at sp; added after the quad lights.
  Rgb TriangleLights(const ShadingPoint& sp, const RandomStream& path, PixelCounts& counts) const;
  void SetUpTriangleLights();
  // The environment's samples at sp (every method: see environment_light_direct.cpp).
  Rgb EnvironmentLighting(const ShadingPoint& sp, const RandomStream& path,
                          PixelCounts& counts) const;
  // One quad light by the configured method, counted once for the shadows effect. Its
  // samples come from the path's stream kShadow + light.
  Rgb EstimateQuadLight(int light, const ShadingPoint& sp, const RandomStream& path,
                        PixelCounts& counts) const;
  // Samples [begin, end) of the uniform pattern, each one's sums given to on_sample in
  // order (defined in direct_lighting.cpp).
  template <class OnSample>
  void ForUniformSamples(const QuadLightSamples& samples, const ShadingPoint& sp,
                         const RandomStream& random, int begin, int end, bool assume_visible,
                         PixelCounts& counts, OnSample&& on_sample) const;
  // Samples [begin, end) of the uniform pattern added to `sums`.
  void AddUniformSamples(const QuadLightSamples& samples, const ShadingPoint& sp,
                         const RandomStream& random, int begin, int end, bool assume_visible,
                         LightSampleSums& sums, PixelCounts& counts) const;
  LightEstimate PenumbraMethod(int light, const ShadingPoint& sp, const RandomStream& random,
                               PixelCounts& counts) const;
  LightEstimate QuadrantMethod(int light, const ShadingPoint& sp, const RandomStream& random,
                               PixelCounts& counts) const;
  // --shadows auto; adds the point's estimated relMSE to the shadows' counts.
  LightEstimate AutoMethod(int light, const ShadingPoint& sp, const RandomStream& random,
                           PixelCounts& counts) const;
  LightSampleSums SampleQuadLightPoint(int light, const ShadingPoint& sp, const Vec3& target,
                                       bool assume_visible, PixelCounts& counts) const;
  LightSampleSums SampleTarget(int light, const ShadingPoint& sp, const LightTarget& target,
                               bool assume_visible, PixelCounts& counts) const;
  // Where the hard method's one ray aims: the light's centre, or, when the centre is below
  // the point's horizon (where a ray to it could not change the estimate), the centre of the
  // part of the light above it.
  Vec3 HardShadowTarget(int light, const ShadingPoint& sp) const;
  // When every sample (or the centre) fell on the part of the light below the horizon they
  // say nothing about the part above it: one more ray, to that part's centre, replaces
  // `sums`. Returns whether it shot that ray.
  bool DecideAboveHorizon(int light, const ShadingPoint& sp, LightSampleSums& sums,
                          PixelCounts& counts) const;
  // The uniform method's EstimateQuadLight with fewer than 8 rays at the active points of a
  // packet, added to direct: the points' shadow rays fill whole packets together.
  void UniformShadowPacket(int light, const ShadingPacket& sp, const bool* active, int count,
                           const RandomStream* paths, PixelCounts* const* counts,
                           Rgb* direct) const;
  // The hard method's EstimateQuadLight at the active points of a packet, added to direct.
  void HardShadowPacket(int light, const ShadingPacket& sp, const bool* active, int count,
                        const RandomStream* paths, PixelCounts* const* counts, Rgb* direct) const;

  const Scene& scene_;
  EffectSettings shadows_;
  LightSampling light_sampling_;
  AutoSettings auto_settings_;
  std::vector<QuadLightCorners> light_corners_;  // per quad light, computed once
  std::vector<SpotCone> spot_cones_;             // per spot light, computed once
  bool spot_or_directional_ = false;             // the scene has a spot or directional light
  std::vector<TriangleLightGeometry> triangle_lights_;
  std::vector<double> triangle_cdf_;  // power below light i + 1, over the total; picking only
  std::optional<EnvironmentSampler> environment_;
};

// Shadow rays stop just short of the point they aim at, so they do not hit the light itself.
inline constexpr float kShadowRayEnd = 1.0f - 1e-4f;

}  // namespace adaptrace
