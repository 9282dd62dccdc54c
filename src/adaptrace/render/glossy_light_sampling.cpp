#include <adaptrace/render/glossy_light_sampling.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {
// Where the ray from p along d meets the parallelogram `light` from its front: the point, or
// nothing.
std::optional<Vec3> FrontHit(const QuadLight& light, const Vec3& p, const Vec3& d) {
  const Vec3 normal = Cross(light.edge_u, light.edge_v);
  const float facing = Dot(d, normal);
  if (!(facing < 0)) return std::nullopt;  // the back, or along the plane
  const float t = Dot(light.corner - p, normal) / facing;
  if (!(t > 0)) return std::nullopt;
  const Vec3 q = p + d * t;
  const Vec3 r = q - light.corner;
  // Light coordinates of q: r = s edge_u + t edge_v, by the dual basis.
  const float s_coordinate = Dot(Cross(r, light.edge_v), normal) / Dot(normal, normal);
  const float t_coordinate = Dot(Cross(light.edge_u, r), normal) / Dot(normal, normal);
  if (s_coordinate < 0 || s_coordinate > 1 || t_coordinate < 0 || t_coordinate > 1)
    return std::nullopt;
  return q;
}
}  // namespace

std::optional<Vec3> GlossyLights::Light::FrontHit(const Vec3& p, const Vec3& d) const {
  return quad ? adaptrace::FrontHit(*quad, p, d) : TriangleLightFrontHit(*triangle, p, d);
}

GlossyLights::GlossyLights(const std::vector<QuadLight>& lights,
                           const std::vector<QuadLightCorners>& corners, const ShadingPoint& sp,
                           const Vec3& face_normal, const Vec3& mirror, float exponent,
                           LightSampling sampling)
    : GlossyLights(lights, corners, {}, sp, face_normal, mirror, exponent, sampling) {}

GlossyLights::GlossyLights(const std::vector<QuadLight>& lights,
                           const std::vector<QuadLightCorners>& corners,
                           const std::vector<TriangleLightGeometry>& triangles,
                           const ShadingPoint& sp, const Vec3& face_normal, const Vec3& mirror,
                           float exponent, LightSampling sampling,
                           const EnvironmentSampler* environment)
    : point_(sp.point),
      normal_(sp.normal),
      face_normal_(face_normal),
      mirror_(mirror),
      exponent_(exponent),
      normalisation_((exponent + 1) / (2 * kPi)) {
  for (size_t i = 0; i < lights.size(); ++i) {
    if (!QuadLightReaches(corners[i], sp.point, sp.normal)) continue;
    QuadLightSamples samples(lights[i], corners[i].unit_normal, sp.point, sp.normal, sampling);
    const float power = Luminance(lights[i].radiance) * static_cast<float>(samples.solid_angle());
    if (!(power > 0)) continue;
    Light& light = lights_.emplace_back();
    light.quad = &lights[i];
    light.quad_samples.emplace(samples);
    light.probability = power;
    total_power_ += power;
  }
  for (const TriangleLightGeometry& triangle : triangles) {
    if (!TriangleLightReaches(triangle, sp.point, sp.normal)) continue;
    TriangleLightSamples samples(triangle, sp.point, sp.normal, sampling);
    const float power = Luminance(triangle.radiance) * static_cast<float>(samples.solid_angle());
    if (!(power > 0)) continue;
    Light& light = lights_.emplace_back();
    light.triangle = &triangle;
    light.triangle_samples.emplace(samples);
    light.probability = power;
    total_power_ += power;
  }
  for (Light& l : lights_) l.probability /= total_power_;
  if (environment && !environment->empty()) {
    const float power = environment->MeanLuminance() * (2 * kPi);
    if (power > 0) {
      environment_ = environment;
      environment_probability_ = power / (power + total_power_);
      for (Light& l : lights_) l.probability *= 1 - environment_probability_;
    }
  }
}

float GlossyLights::EnvironmentLobeWeight(const Vec3& d) const {
  if (!has_environment()) return 1;
  const float lobe = LobePdf(d);
  const float light =
      Dot(d, normal_) > 0 ? environment_probability_ * environment_->Pdf(d, normal_) : 0.0f;
  return light > 0 ? lobe * lobe / (lobe * lobe + light * light) : 1.0f;
}

float GlossyLights::LobePdf(const Vec3& d) const {
  const float above = Dot(d, face_normal_);
  if (!(above > 0)) return 0;
  // A lobe sample below the surface is mirrored above it: d comes from d or its mirror image.
  const auto raw = [&](const Vec3& x) {
    const float c = Dot(x, mirror_);
    return c > 0 ? normalisation_ * std::pow(c, exponent_) : 0.0f;
  };
  return raw(d) + raw(d - face_normal_ * (2 * above));
}

float GlossyLights::LightPdf(const Vec3& d) const {
  if (!(Dot(d, normal_) > 0)) return 0;  // the lights are sampled above the horizon only
  float pdf = 0;
  for (const Light& l : lights_)
    if (const std::optional<Vec3> q = l.FrontHit(point_, d))
      pdf += l.probability * l.SolidAnglePdf(*q, d);
  return pdf;
}

float GlossyLights::LobeWeight(const Vec3& d) const {
  const float lobe = LobePdf(d), light = LightPdf(d);
  return lobe * lobe / (lobe * lobe + light * light);
}

GlossyLights::Sample GlossyLights::Draw(Vec2 u) const {
  if (has_environment()) {
    if (u.x < environment_probability_ || lights_.empty()) {  // an environment sample
      const float within = std::clamp(u.x / environment_probability_, 0.0f, 0x1.fffffep-1f);
      const EnvironmentSampler::Sample s = environment_->Draw({within, u.y}, normal_);
      Sample sample;
      sample.infinite = true;
      sample.direction = s.direction;
      sample.target = {point_ + s.direction, 1.0f, 0.0f};
      if (!(s.pdf > 0) || !(Dot(s.direction, normal_) > 0)) return sample;
      const float lobe = LobePdf(s.direction);
      const float light = environment_probability_ * s.pdf;
      if (!(lobe > 0)) return sample;
      sample.value =
          environment_->Radiance(s.direction) * (lobe * light / (lobe * lobe + light * light));
      return sample;
    }
    u.x -= environment_probability_;  // the area lights' probabilities sum to 1 - q
  }
  // u.x picks a light by its probability, then is stretched back to [0, 1) within it.
  size_t i = 0;
  float below = 0;
  while (i + 1 < lights_.size() && u.x >= below + lights_[i].probability)
    below += lights_[i++].probability;
  const Light& l = lights_[i];
  const float within = std::clamp((u.x - below) / l.probability, 0.0f, 0x1.fffffep-1f);
  Sample sample;
  sample.target = l.At({within, u.y});
  const Vec3 d = (sample.target.point - point_) * sample.target.inverse_distance;
  const float lobe = LobePdf(d);
  if (!(lobe > 0)) return sample;
  float light = l.probability * l.SolidAnglePdf(sample.target.point, d);
  for (const Light& other : lights_)  // lights behind or in front of it along d
    if (&other != &l)
      if (const std::optional<Vec3> q = other.FrontHit(point_, d))
        light += other.probability * other.SolidAnglePdf(*q, d);
  if (!(light > 0)) return sample;
  sample.value = l.radiance() * (lobe * light / (lobe * lobe + light * light));
  return sample;
}

}  // namespace adaptrace
