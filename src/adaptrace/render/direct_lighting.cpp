#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/effect_timer.h>

#include <optional>

namespace adaptrace {

DirectLighting::DirectLighting(const Scene& scene, const EffectSettings& shadows)
    : scene_(scene), shadows_(shadows) {
  for (const QuadLight& light : scene.description().quad_lights) light_corners_.emplace_back(light);
}

namespace {
// Where a shadow ray towards a target of coordinates up to `target_scale` (its largest
// absolute one) stops, as a fraction of the way: short of the target by a part of the way,
// and far from the origin by at least the float spacing there, so the ray does not hit the
// light it aims at. `inverse_distance` is 1 / |target - point|.
inline float ShadowRayEnd(float target_scale, float inverse_distance) {
  const float gap = kRayOffsetPerScale * target_scale * inverse_distance;
  return std::min(kShadowRayEnd, 1.0f - gap);
}

// `inverse_distance` is 1 / |target - origin|, when the caller has it (or close to it).
bool Visible(const Accelerator& accelerator, const Vec3& origin, const Vec3& target, float time,
             PixelCounts& counts, float inverse_distance = 0) {
  Ray shadow;
  shadow.origin = origin;
  shadow.direction = target - origin;
  if (inverse_distance <= 0) inverse_distance = 1.0f / Length(shadow.direction);
  shadow.tmax = ShadowRayEnd(MaxAbsComponent(target), inverse_distance);
  shadow.time = time;
  ++counts.rays.shadow;
  return !accelerator.Occluded(shadow);
}

// Lane `j` of `rays`: the shadow ray from `origin` to (x, y, z) as Visible() makes it, given
// `inverse` = 1 / |target - point| (Visible's argument).
inline void ShadowRayTo(RayPacket& rays, int j, const Vec3& origin, float time, float x, float y,
                        float z, float inverse) {
  rays.origin_x[j] = origin.x, rays.origin_y[j] = origin.y, rays.origin_z[j] = origin.z;
  rays.direction_x[j] = x - origin.x, rays.direction_y[j] = y - origin.y;
  rays.direction_z[j] = z - origin.z;
  const float scale = std::max(std::abs(x), std::max(std::abs(y), std::abs(z)));
  rays.tmin[j] = 0, rays.tmax[j] = ShadowRayEnd(scale, inverse);
  rays.time[j] = time;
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

// Where a shadow sample lands, seen from the shading point: 1/r and the irradiance
// integrand g = cos(theta) cos(theta_light) / r^2. One square root and one division: this
// runs for every shadow ray.
struct SampleGeometry {
  float inverse_distance;
  float weight;
};
SampleGeometry LightSampleGeometry(const Vec3& to_light, const Vec3& normal,
                                   const Vec3& light_normal) {
  const float inverse_distance = 1.0f / std::sqrt(Dot(to_light, to_light));
  const float cos_theta = std::max(0.0f, Dot(normal, to_light)) * inverse_distance;
  const float cos_light = std::max(0.0f, -Dot(light_normal, to_light)) * inverse_distance;
  return {inverse_distance, cos_theta * cos_light * (inverse_distance * inverse_distance)};
}

// One sample's sums once its visibility is known; `specular`: the material has a lobe.
inline LightSampleSums SampleSums(const ShadingPoint& sp, const QuadLight& light,
                                  const Vec3& to_light, const SampleGeometry& geometry,
                                  bool visible, bool specular) {
  LightSampleSums sums;
  sums.count = 1;
  sums.total_weight = geometry.weight;
  if (!visible || geometry.weight <= 0) return sums;
  sums.visible_weight = geometry.weight;
  if (specular)
    sums.specular =
        BlinnPhongSpecular(*sp.material, sp.normal, sp.wo, to_light * geometry.inverse_distance) *
        light.radiance * geometry.weight;
  return sums;
}

// Uniform samples [k0, k0 + n) of a quad light seen from a point, n <= kSize: where they land
// and LightSampleGeometry for each, lane by lane in plain float arrays the compiler vectorises
// (the same operations in the same order as one at a time). Lanes past n aim at the centre.
struct SampleBlock {
  static constexpr int kSize = RayPacket::kSize;
  alignas(32) float tx[kSize], ty[kSize], tz[kSize], inverse_distance[kSize], weight[kSize];

  SampleBlock(const QuadLight& light, const Vec3& light_normal, const ShadingPoint& sp,
              const RandomStream& random, int k0, int n) {
    alignas(32) float s[kSize], t[kSize];
    for (int j = 0; j < n; ++j) {
      const Vec2 st = random.Uniform2D(static_cast<uint64_t>(k0 + j));
      s[j] = st.x, t[j] = st.y;
    }
    for (int j = 0; j < kSize; ++j) {  // all lanes: fixed trip count, no remainder loop
      const float sj = j < n ? s[j] : 0.5f, tj = j < n ? t[j] : 0.5f;
      tx[j] = (light.corner.x + light.edge_u.x * sj) + light.edge_v.x * tj;
      ty[j] = (light.corner.y + light.edge_u.y * sj) + light.edge_v.y * tj;
      tz[j] = (light.corner.z + light.edge_u.z * sj) + light.edge_v.z * tj;
      const float dx = tx[j] - sp.point.x, dy = ty[j] - sp.point.y, dz = tz[j] - sp.point.z;
      const float inverse = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
      const float cos_theta =
          std::max(0.0f, sp.normal.x * dx + sp.normal.y * dy + sp.normal.z * dz) * inverse;
      const float cos_light =
          std::max(0.0f, -(light_normal.x * dx + light_normal.y * dy + light_normal.z * dz)) *
          inverse;
      inverse_distance[j] = inverse;
      weight[j] = cos_theta * cos_light * (inverse * inverse);
    }
  }
  Vec3 target(int j) const { return {tx[j], ty[j], tz[j]}; }
};

// QuadLightRadiance once the unoccluded irradiance is known (and some sample was visible).
inline Rgb QuadLightRadianceFrom(const ShadingPoint& sp, const QuadLightCorners& light,
                                 const Rgb& irradiance, const LightSampleSums& sums) {
  const float visible_fraction = sums.visible_weight / sums.total_weight;
  const Rgb diffuse = sp.material->diffuse / kPi * irradiance * visible_fraction;
  return diffuse + sums.specular * (light.area / sums.count);
}
}  // namespace

Rgb DirectLighting::Estimate(const ShadingPoint& sp, const RandomStream& path,
                             PixelCounts& counts) const {
  Rgb radiance = PointLights(sp, counts);
  const auto& lights = scene_.description().quad_lights;
  for (int i = 0; i < static_cast<int>(lights.size()); ++i) {
    if (!QuadLightReaches(light_corners_[i], sp.point, sp.normal)) continue;
    radiance += EstimateQuadLight(i, sp, path, counts);
  }
  return radiance;
}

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
  for (int light = 0; light < static_cast<int>(light_corners_.size()); ++light) {
    if (few_uniform)
      UniformShadowPacket(light, sp, active, count, paths, counts, direct);
    else
      HardShadowPacket(light, sp, active, count, paths, counts, direct);
  }
}

void DirectLighting::UniformShadowPacket(int index, const ShadingPacket& sp, const bool* active,
                                         int count, const RandomStream* paths,
                                         PixelCounts* const* counts, Rgb* direct) const {
  constexpr int kLanes = RayPacket::kSize;
  const EffectTimer timer(EffectTimer::Bit(Effect::kShadows));
  const QuadLight& light = scene_.description().quad_lights[index];
  const Vec3& light_normal = light_corners_[index].unit_normal;
  const int n = shadows_.rays;  // < kLanes
  // Each reaching point's samples, as EstimateQuadLight's AddUniformSamples draws them.
  std::array<std::optional<SampleBlock>, kLanes> blocks;
  for (int i = 0; i < count; ++i)
    if (active[i] && QuadLightReaches(light_corners_[index], sp[i].point, sp[i].normal))
      blocks[i].emplace(light, light_normal, sp[i], paths[i].Child(streams::kShadow + index), 0, n);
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
    const bool decided = DecideAboveHorizon(index, sp[i], sums, *counts[i]);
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
  // QuadLightReaches and SampleQuadLightPoint's geometry of the centre, lane by lane in the
  // scalar code's operation order (the compiler vectorises these loops).
  alignas(32) float inverse_distance[kLanes], weight[kLanes];
  alignas(32) int reaches[kLanes];
  const Vec3& ln = corners.unit_normal;
  for (int i = 0; i < kLanes; ++i) {
    const float front = (px[i] - corners.x[0]) * corners.normal.x +
                        (py[i] - corners.y[0]) * corners.normal.y +
                        (pz[i] - corners.z[0]) * corners.normal.z;
    int above = 0;
    for (int c = 0; c < 4; ++c)
      above |= (corners.x[c] - px[i]) * nx[i] + (corners.y[c] - py[i]) * ny[i] +
                   (corners.z[c] - pz[i]) * nz[i] >
               0;
    reaches[i] = front > 0 && above;
    const float dx = target.x - px[i], dy = target.y - py[i], dz = target.z - pz[i];
    const float inverse = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    const float cos_theta = std::max(0.0f, nx[i] * dx + ny[i] * dy + nz[i] * dz) * inverse;
    const float cos_light = std::max(0.0f, -(ln.x * dx + ln.y * dy + ln.z * dz)) * inverse;
    inverse_distance[i] = inverse;
    weight[i] = cos_theta * cos_light * (inverse * inverse);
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
    default:
      AddUniformSamples(index, sp, random(), 0, shadows_.rays, false, estimate.sums, counts);
  }
  if (!estimate.umbra) DecideAboveHorizon(index, sp, estimate.sums, counts);
  const int rays = static_cast<int>(counts.rays.shadow) - shadow_rays_before;
  counts.effect(Effect::kShadows).AddPoint(static_cast<uint32_t>(rays), estimate.refined);
  return estimate.umbra ? Rgb(0.0f) : QuadLightRadiance(index, sp, estimate.sums);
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

void DirectLighting::AddUniformSamples(int index, const ShadingPoint& sp,
                                       const RandomStream& random, int begin, int end,
                                       bool assume_visible, LightSampleSums& sums,
                                       PixelCounts& counts) const {
  // Blocks of samples: first the geometry of a block (SampleBlock), then the shadow rays
  // (one packet) and the sums in sample order, so the sums are the same bits as adding
  // SampleQuadLight's one by one.
  constexpr int kBlock = SampleBlock::kSize;
  const QuadLight& light = scene_.description().quad_lights[index];
  const Vec3& light_normal = light_corners_[index].unit_normal;
  const bool specular = HasSpecularLobe(*sp.material);
  for (int k0 = begin; k0 < end; k0 += kBlock) {
    const int n = std::min(kBlock, end - k0);
    const SampleBlock block(light, light_normal, sp, random, k0, n);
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
      sums += SampleSums(sp, light, target - sp.point, geometry, assume_visible || visible[j],
                         specular);
    }
  }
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

    void Draw(int begin, int end) {
      lighting.AddUniformSamples(index, sp, random, begin, end, false, sums, counts);
    }
    Rgb Estimate() const { return lighting.QuadLightRadiance(index, sp, sums); }
    // Diffuse-only: the visible fraction is exactly 1, as uniform sampling finds it when no
    // ray is blocked, so skip the samples. A specular lobe needs them (without rays).
    void AssumeLit(int n) {
      if (HasSpecularLobe(*sp.material))
        lighting.AddUniformSamples(index, sp, random, 0, n, true, sums, counts);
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
  } domain{*this, index, sp, random, counts, {}};
  const PenumbraResult result = shadows_.method == Method::kFpm
                                    ? Fpm(domain, shadows_.rays)
                                    : Tpm(domain, shadows_.rays, shadows_.eps);
  LightEstimate estimate;
  estimate.sums = domain.sums;
  estimate.umbra = result.region == PenumbraRegion::kUmbra;
  estimate.refined = result.refined();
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
    LightSampleSums Sample(uint64_t, Vec2 st) {
      return lighting.SampleQuadLight(index, sp, st, false, counts);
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
  } domain{*this, index, sp, counts};
  const SqmSettings sqm{shadows_.sqm_depth, shadows_.sqm_reuse, shadows_.eps};
  SqmResult result;
  LightEstimate estimate;
  estimate.sums = Sqm(domain, sqm, random, &result);
  estimate.refined = result.refined;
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
  const QuadLight& light = scene_.description().quad_lights[index];
  const Vec3 to_light = target - sp.point;
  const SampleGeometry geometry =
      LightSampleGeometry(to_light, sp.normal, light_corners_[index].unit_normal);
  const bool visible = assume_visible || Visible(scene_.accelerator(), sp.origin, target, sp.time,
                                                 counts, geometry.inverse_distance);
  return SampleSums(sp, light, to_light, geometry, visible, HasSpecularLobe(*sp.material));
}

Rgb DirectLighting::QuadLightRadiance(int index, const ShadingPoint& sp,
                                      const LightSampleSums& sums) const {
  if (sums.count <= 0 || sums.visible_weight <= 0) return Rgb(0.0f);
  const QuadLightCorners& light = light_corners_[index];
  return QuadLightRadianceFrom(sp, light, QuadLightIrradiance(light, sp.point, sp.normal), sums);
}

}  // namespace adaptrace
