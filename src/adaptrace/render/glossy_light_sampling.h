#pragma once
// Glossy reflection that samples the lights too (--glossy-mis on), combined with the lobe's
// samples by multiple importance sampling with the power heuristic (Veach and Guibas 1995).
//
// Glossy reflection is kr times the integral of L(w) p_lobe(w) over directions: the lobe's
// samples average what they see. A small bright light in the lobe is a tiny part of that
// integral's domain that lobe samples rarely hit. So a glossy point's samples alternate:
// even k a lobe sample, odd k a light sample (a quad light picked in proportion to its
// radiance times the solid angle it covers, then a point of it as light_sampling places
// shadow rays). With p_l and p_s the two strategies' densities at w:
//   lobe sample   L(w); where it meets a light's front, the emitted L_e weighted by
//                 p_l^2 / (p_l^2 + p_s^2)
//   light sample  L_e V(w) p_l / p_s * p_s^2 / (p_l^2 + p_s^2) = L_e V p_l p_s / (p_l^2 + p_s^2)
// and the estimate is S_lobe / n_lobe + S_light / n_light: the weights sum to one at every
// w, so it is unbiased for any counts of at least one each.

#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/environment_light.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/quad_light_sampling.h>
#include <adaptrace/render/triangle_light_sampling.h>

#include <optional>
#include <vector>

namespace adaptrace {

class GlossyLights {
 public:
  // The quad lights (and their corners) as the glossy point sp sees them, its lobe around
  // unit `mirror` with Phong exponent `exponent`; lobe samples are folded above
  // `face_normal` (AboveSurface).
  GlossyLights(const std::vector<QuadLight>& lights, const std::vector<QuadLightCorners>& corners,
               const ShadingPoint& sp, const Vec3& face_normal, const Vec3& mirror, float exponent,
               LightSampling sampling);
  // The same with triangle lights too (after the quad lights), each picked in proportion to
  // its radiance times its solid angle like a quad light.
  // With an environment light too: a light sample is an environment sample with
  // probability q (its power, mean luminance x 2 pi, against the area lights'), and the two
  // kinds of emission get MIS weights of their own: area lights' emission between the lobe
  // and the area lights' density (times 1 - q), the environment's between the lobe and q
  // times its density. Each pair's weights sum to one, so the estimate stays unbiased.
  GlossyLights(const std::vector<QuadLight>& lights, const std::vector<QuadLightCorners>& corners,
               const std::vector<TriangleLightGeometry>& triangles, const ShadingPoint& sp,
               const Vec3& face_normal, const Vec3& mirror, float exponent, LightSampling sampling,
               const EnvironmentSampler* environment = nullptr);

  // Whether any light can be sampled: otherwise the lobe alone.
  bool empty() const { return total_power_ <= 0 && !(environment_probability_ > 0); }

  // The density of lobe samples along unit direction d (solid angle).
  float LobePdf(const Vec3& d) const;
  // The density of light samples along unit direction d (solid angle): the sum over the
  // lights whose sampled part d meets.
  float LightPdf(const Vec3& d) const;
  // The MIS weight of the emission a lobe ray along unit d finds on a light's front.
  float LobeWeight(const Vec3& d) const;
  // The MIS weight of the environment a lobe ray along unit d sees when it escapes (1 with
  // no environment among the lights).
  float EnvironmentLobeWeight(const Vec3& d) const;
  bool has_environment() const { return environment_probability_ > 0; }

  // A light sample: where its shadow ray aims and what it adds if nothing blocks it.
  struct Sample {
    LightTarget target;
    Rgb value{0.0f};        // L_e p_l p_s / (p_l^2 + p_s^2); zero: no ray needed
    bool infinite = false;  // the environment's: a ray along `direction` to infinity
    Vec3 direction{0.0f};
  };
  Sample Draw(Vec2 u) const;

 private:
  // A quad light or a triangle light, with where its samples go.
  struct Light {
    const QuadLight* quad = nullptr;
    std::optional<QuadLightSamples> quad_samples;
    const TriangleLightGeometry* triangle = nullptr;
    std::optional<TriangleLightSamples> triangle_samples;
    float probability = 0;  // of picking it
    const Rgb& radiance() const { return quad ? quad->radiance : triangle->radiance; }
    LightTarget At(Vec2 u) const { return quad ? quad_samples->At(u) : triangle_samples->At(u); }
    float SolidAnglePdf(const Vec3& target, const Vec3& d) const {
      return quad ? quad_samples->SolidAnglePdf(target, d)
                  : triangle_samples->SolidAnglePdf(target, d);
    }
    // Where the ray from p along d meets the light's front, if it does.
    std::optional<Vec3> FrontHit(const Vec3& p, const Vec3& d) const;
  };
  const Vec3 point_, normal_, face_normal_, mirror_;
  float exponent_;
  float normalisation_;  // (n + 1) / (2 pi)
  std::vector<Light> lights_;
  float total_power_ = 0;
  const EnvironmentSampler* environment_ = nullptr;
  float environment_probability_ = 0;  // q above
};

}  // namespace adaptrace
