// A packet's direct light: DirectLighting::EstimatePacket and the packet forms of the hard
// and the few-sample uniform methods, bit for bit what DirectLighting::Estimate gives each
// point.
#include <adaptrace/packets/shading_packet.h>
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/light_sample.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/effect_timer.h>

#include <array>
#include <optional>

namespace adaptrace {

void DirectLighting::EstimatePacket(const ShadingPacket& sp, const bool* active, int count,
                                    const RandomStream* paths, PixelCounts* const* counts,
                                    Rgb* direct) const {
  const bool few_uniform = shadows_.method == Method::kUniform && shadows_.rays < RayPacket::kSize;
  if (shadows_.method != Method::kBaseline && !few_uniform) {  // their own blocks per point
    for (int i = 0; i < count; ++i)
      if (active[i]) direct[i] = Estimate(sp[i], paths[i], *counts[i]);
    return;
  }
  const bool point_lights = !scene_.description().point_lights.empty();
  for (int i = 0; i < count; ++i)
    if (active[i]) direct[i] = point_lights ? PointLights(sp[i], *counts[i]) : Rgb(0.0f);
  if (spot_or_directional_)
    for (int i = 0; i < count; ++i)
      if (active[i]) direct[i] += SpotAndDirectionalLights(sp[i], *counts[i]);
  for (int light = 0; light < static_cast<int>(light_corners_.size()); ++light) {
    if (few_uniform)
      UniformShadowPacket(light, sp, active, count, paths, counts, direct);
    else
      HardShadowPacket(light, sp, active, count, paths, counts, direct);
  }
  if (!triangle_lights_.empty())  // point by point, after the quad lights as in Estimate
    for (int i = 0; i < count; ++i)
      if (active[i]) direct[i] += TriangleLights(sp[i], paths[i], *counts[i]);
  if (environment_)
    for (int i = 0; i < count; ++i)
      if (active[i]) direct[i] += EnvironmentLighting(sp[i], paths[i], *counts[i]);
}

void DirectLighting::UniformShadowPacket(int index, const ShadingPacket& sp, const bool* active,
                                         int count, const RandomStream* paths,
                                         PixelCounts* const* counts, Rgb* direct) const {
  constexpr int kLanes = RayPacket::kSize;
  const EffectTimer timer(EffectTimer::Bit(Effect::kShadows));
  const QuadLight& light = scene_.description().quad_lights[index];
  const int n = shadows_.rays;  // < kLanes
  // Each reaching point's samples, as EstimateQuadLight's AddUniformSamples draws them.
  std::array<std::optional<SampleBlock>, kLanes> blocks;
  bool by_solid_angle[kLanes];
  for (int i = 0; i < count; ++i) {
    if (!active[i] || !QuadLightReaches(light_corners_[index], sp[i].point, sp[i].normal)) continue;
    const QuadLightSamples samples = SamplesOf(index, sp[i]);
    blocks[i].emplace(samples, sp[i], paths[i].Child(streams::kShadow + index), 0, n);
    by_solid_angle[i] = samples.by_solid_angle();
  }
  // Their shadow rays, point after point, in full packets.
  bool occluded[kLanes][kLanes];  // [point][sample]
  RayPacket rays;
  bool slot_active[kLanes] = {};
  int slot_point[kLanes], slot_sample[kLanes], filled = 0;
  const auto flush = [&] {
    for (int k = filled; k < kLanes; ++k) {  // unused lanes hold a copy of the first ray
      for (float* field : {rays.origin_x, rays.origin_y, rays.origin_z, rays.direction_x,
                           rays.direction_y, rays.direction_z, rays.tmin, rays.tmax, rays.time})
        field[k] = field[0];
      slot_active[k] = false;
    }
    bool result[kLanes];
    scene_.accelerator().OccludedPacket(rays, slot_active, result);
    for (int k = 0; k < filled; ++k) occluded[slot_point[k]][slot_sample[k]] = result[k];
    filled = 0;
  };
  for (int i = 0; i < count; ++i) {
    if (!blocks[i]) continue;
    for (int j = 0; j < n; ++j) {
      ShadowRayTo(rays, filled, sp[i].origin, sp[i].time, blocks[i]->tx[j], blocks[i]->ty[j],
                  blocks[i]->tz[j], blocks[i]->inverse_distance[j]);
      slot_active[filled] = true, slot_point[filled] = i, slot_sample[filled] = j;
      if (++filled == kLanes) flush();
    }
  }
  if (filled > 0) flush();
  // Each point's sums in sample order, then EstimateQuadLight's ending.
  for (int i = 0; i < count; ++i) {
    if (!blocks[i]) continue;
    const SampleBlock& block = *blocks[i];
    counts[i]->rays.shadow += static_cast<uint32_t>(n);
    const bool specular = HasSpecularLobe(*sp[i].material);
    LightSampleSums sums;
    for (int j = 0; j < n; ++j)
      sums += SampleSums(sp[i], light, block.target(j) - sp[i].point,
                         {block.inverse_distance[j], block.weight[j]}, !occluded[i][j], specular);
    const bool decided = !by_solid_angle[i] && DecideAboveHorizon(index, sp[i], sums, *counts[i]);
    counts[i]->effect(Effect::kShadows).AddPoint(static_cast<uint32_t>(n + decided), false);
    direct[i] += QuadLightRadiance(index, sp[i], sums);
  }
}

void DirectLighting::HardShadowPacket(int index, const ShadingPacket& sp, const bool* active,
                                      int count, const RandomStream* paths,
                                      PixelCounts* const* counts, Rgb* direct) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  const QuadLight& light = scene_.description().quad_lights[index];
  const QuadLightCorners& corners = light_corners_[index];
  const Vec3 target = QuadLightPoint(light, 0.5f, 0.5f);
  const float target_scale = MaxAbsComponent(target);
  // The points' coordinate arrays as ShadePacket stored them (whole vectors).
  const float *px = sp.point.x, *py = sp.point.y, *pz = sp.point.z;
  const float *nx = sp.normal.x, *ny = sp.normal.y, *nz = sp.normal.z;
  RayPacket rays;
  simd::CopyEightLanes(sp.origin.x, rays.origin_x);
  simd::CopyEightLanes(sp.origin.y, rays.origin_y);
  simd::CopyEightLanes(sp.origin.z, rays.origin_z);
  simd::CopyEightLanes(sp.time, rays.time);
  // QuadLightReaches and SampleQuadLightPoint's geometry of the centre, lane by lane (the
  // compiler vectorises this loop).
  alignas(32) float inverse_distance[kLanes], weight[kLanes];
  alignas(32) int reaches[kLanes];
  const Vec3& ln = corners.unit_normal;
  for (int i = 0; i < kLanes; ++i) {
    reaches[i] = QuadLightReachesAt(corners, px[i], py[i], pz[i], nx[i], ny[i], nz[i]);
    const SampleWeight<float> w =
        LightSampleWeight(target.x - px[i], target.y - py[i], target.z - pz[i], nx[i], ny[i], nz[i],
                          ln.x, ln.y, ln.z);
    inverse_distance[i] = w.inverse_distance;
    weight[i] = w.weight;
  }
  // Shadow rays of the lanes whose centre is above the horizon, as one packet (as in
  // Visible()); the others fall back to the scalar method.
  bool shoot[kLanes];
  int ray_count = 0;
  for (int i = 0; i < kLanes; ++i) {
    rays.direction_x[i] = target.x - rays.origin_x[i];
    rays.direction_y[i] = target.y - rays.origin_y[i];
    rays.direction_z[i] = target.z - rays.origin_z[i];
    rays.tmin[i] = 0;
    rays.tmax[i] = ShadowRayEnd(target_scale, inverse_distance[i]);
  }
  // Where the centre is below the horizon the ray aims at the centre of the part above it
  // (HardShadowTarget), in the same packet.
  bool below_horizon[kLanes] = {};
  Vec3 above_target[kLanes];
  for (int i = 0; i < kLanes; ++i) {
    shoot[i] = i < count && active[i] && reaches[i];
    if (!shoot[i]) continue;
    if (!(weight[i] > 0)) {
      above_target[i] = QuadLightCentreAboveHorizon(light, sp[i].point, sp[i].normal);
      const SampleGeometry geometry =
          LightSampleGeometry(above_target[i] - sp[i].point, sp[i].normal, corners.unit_normal);
      if (!(geometry.weight > 0)) {  // degenerate: the scalar method's retry
        direct[i] += EstimateQuadLight(index, sp[i], paths[i], *counts[i]);
        shoot[i] = false;
        continue;
      }
      below_horizon[i] = true;
      inverse_distance[i] = geometry.inverse_distance, weight[i] = geometry.weight;
      ShadowRayTo(rays, i, sp[i].origin, sp[i].time, above_target[i].x, above_target[i].y,
                  above_target[i].z, geometry.inverse_distance);
    }
    ++ray_count;
    ++counts[i]->rays.shadow;
    counts[i]->effect(Effect::kShadows).AddPoint(1, false);
  }
  if (ray_count == 0) return;
  bool occluded[kLanes];
  scene_.accelerator().OccludedPacket(rays, shoot, occluded);
  // The lit lanes' irradiance, together.
  alignas(32) float lx[kLanes], ly[kLanes], lz[kLanes], lnx[kLanes], lny[kLanes], lnz[kLanes];
  int lit[kLanes];
  int lit_count = 0;
  for (int i = 0; i < count; ++i) {
    if (!shoot[i]) continue;
    if (below_horizon[i]) {  // rare: the scalar method's sums and radiance
      const LightSampleSums sums =
          SampleSums(sp[i], light, above_target[i] - sp[i].point, {inverse_distance[i], weight[i]},
                     !occluded[i], HasSpecularLobe(*sp[i].material));
      direct[i] += QuadLightRadiance(index, sp[i], sums);
      continue;
    }
    if (occluded[i]) {
      direct[i] += Rgb(0.0f);  // what EstimateQuadLight returns (keeps -0 as the scalar path)
      continue;
    }
    lx[lit_count] = px[i], ly[lit_count] = py[i], lz[lit_count] = pz[i];
    lnx[lit_count] = nx[i], lny[lit_count] = ny[i], lnz[lit_count] = nz[i];
    lit[lit_count++] = i;
  }
  Rgb irradiance[kLanes];
  QuadLightIrradiancePacket(corners, lit_count, lx, ly, lz, lnx, lny, lnz, irradiance);
  for (int k = 0; k < lit_count; ++k) {
    const int i = lit[k];
    const Vec3 to_light = target - sp[i].point;
    const SampleGeometry geometry{inverse_distance[i], weight[i]};
    const LightSampleSums sums =
        SampleSums(sp[i], light, to_light, geometry, true, HasSpecularLobe(*sp[i].material));
    direct[i] += QuadLightRadianceFrom(sp[i], corners, irradiance[k], sums);
  }
}

}  // namespace adaptrace
