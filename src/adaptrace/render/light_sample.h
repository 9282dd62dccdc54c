#pragma once
// One shadow sample of a quad light: where its ray stops, its weight (the irradiance
// integrand) and its sums. Shared by one point's direct light (direct_lighting.cpp) and a
// packet's (packets/packet_direct_light.cpp), so both give the same bits.

#include <adaptrace/accel/ray.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/lights.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/quad_light_sampling.h>
#include <adaptrace/util/lane_math.h>
#include <adaptrace/util/random.h>

#include <algorithm>
#include <cstdint>

namespace adaptrace {

// Where a shadow ray towards a target of coordinates up to `target_scale` (its largest
// absolute one) stops, as a fraction of the way: short of the target by a part of the way,
// and far from the origin by at least the float spacing there, so the ray does not hit the
// light it aims at. `inverse_distance` is 1 / |target - point|.
inline float ShadowRayEnd(float target_scale, float inverse_distance) {
  const float gap = kRayOffsetPerScale * target_scale * inverse_distance;
  return std::min(kShadowRayEnd, 1.0f - gap);
}

// The shadow ray from `origin` to `target`, given `inverse` = 1 / |target - point| (or close
// to it).
inline Ray ShadowRayTowards(const Vec3& origin, const Vec3& target, float time, float inverse) {
  Ray shadow;
  shadow.origin = origin;
  shadow.direction = target - origin;
  shadow.tmax = ShadowRayEnd(MaxAbsComponent(target), inverse);
  shadow.time = time;
  return shadow;
}

// Lane `j` of `rays`: the shadow ray from `origin` to (x, y, z), given `inverse` =
// 1 / |target - point|.
inline void ShadowRayTo(RayPacket& rays, int j, const Vec3& origin, float time, float x, float y,
                        float z, float inverse) {
  rays.origin_x[j] = origin.x, rays.origin_y[j] = origin.y, rays.origin_z[j] = origin.z;
  rays.direction_x[j] = x - origin.x, rays.direction_y[j] = y - origin.y;
  rays.direction_z[j] = z - origin.z;
  const float scale = std::max(std::abs(x), std::max(std::abs(y), std::abs(z)));
  rays.tmin[j] = 0, rays.tmax[j] = ShadowRayEnd(scale, inverse);
  rays.time[j] = time;
}

// Where a light sample lands, seen from the shading point: 1/r and the irradiance integrand
// g = cos(theta) cos(theta_light) / r^2, for the offset d = sample - point, the point's
// normal n and the light's unit normal l. F is float, or lanes of many samples.
template <class F>
struct SampleWeight {
  F inverse_distance;
  F weight;
};
template <class F>
inline SampleWeight<F> LightSampleWeight(F dx, F dy, F dz, F nx, F ny, F nz, F lx, F ly, F lz) {
  const F inverse = F(1.0f) / Sqrt(Dot3(dx, dy, dz, dx, dy, dz));
  const F cos_theta = Max(Dot3(nx, ny, nz, dx, dy, dz), F(0.0f)) * inverse;
  const F cos_light = Max(-Dot3(lx, ly, lz, dx, dy, dz), F(0.0f)) * inverse;
  return {inverse, cos_theta * cos_light * (inverse * inverse)};
}
using SampleGeometry = SampleWeight<float>;
inline SampleGeometry LightSampleGeometry(const Vec3& to_light, const Vec3& normal,
                                          const Vec3& light_normal) {
  return LightSampleWeight(to_light.x, to_light.y, to_light.z, normal.x, normal.y, normal.z,
                           light_normal.x, light_normal.y, light_normal.z);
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

// Samples [k0, k0 + n) of a quad light seen from a point, n <= kSize: where they land and
// their weights, in plain float arrays. By area a loop the compiler vectorises, whose lanes
// past n aim at the centre; by solid angle lanes past n repeat the first.
struct SampleBlock {
  static constexpr int kSize = RayPacket::kSize;
  alignas(32) float tx[kSize], ty[kSize], tz[kSize], inverse_distance[kSize], weight[kSize];

  SampleBlock(const QuadLightSamples& samples, const ShadingPoint& sp, const RandomStream& random,
              int k0, int n) {
    if (!samples.by_solid_angle()) {
      ByArea(samples.light(), samples.light_normal(), sp, random, k0, n);
      return;
    }
    for (int j = 0; j < kSize; ++j) {
      const int from = j < n ? j : 0;
      if (from != j) {
        tx[j] = tx[0], ty[j] = ty[0], tz[j] = tz[0];
        inverse_distance[j] = inverse_distance[0], weight[j] = weight[0];
        continue;
      }
      const LightTarget t = samples.At(random.Uniform2D(static_cast<uint64_t>(k0 + j)));
      tx[j] = t.point.x, ty[j] = t.point.y, tz[j] = t.point.z;
      inverse_distance[j] = t.inverse_distance, weight[j] = t.weight;
    }
  }
  Vec3 target(int j) const { return {tx[j], ty[j], tz[j]}; }

 private:
  void ByArea(const QuadLight& light, const Vec3& light_normal, const ShadingPoint& sp,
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
      const SampleWeight<float> w = LightSampleWeight(
          tx[j] - sp.point.x, ty[j] - sp.point.y, tz[j] - sp.point.z, sp.normal.x, sp.normal.y,
          sp.normal.z, light_normal.x, light_normal.y, light_normal.z);
      inverse_distance[j] = w.inverse_distance;
      weight[j] = w.weight;
    }
  }
};

// QuadLightRadiance once the unoccluded irradiance is known (and some sample was visible).
inline Rgb QuadLightRadianceFrom(const ShadingPoint& sp, const QuadLightCorners& light,
                                 const Rgb& irradiance, const LightSampleSums& sums) {
  const float visible_fraction = sums.visible_weight / sums.total_weight;
  const Rgb diffuse = sp.material->diffuse / kPi * irradiance * visible_fraction;
  return diffuse + sums.specular * (light.area / sums.count);
}

}  // namespace adaptrace
