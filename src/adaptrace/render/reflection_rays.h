#pragma once
// The rays a reflecting surface sends on: the perfect mirror's and a glossy lobe sample's,
// for one point (Integrator) and for a packet's lanes (packets/packet_shading.cpp) alike.

#include <adaptrace/accel/ray.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/ray_counts.h>

#include <limits>

namespace adaptrace {

// A glossy ray below the surface mirrored back above it: keeps the lobe's full energy (the
// white furnace integrates to kr) without rejecting samples.
inline Vec3 AboveSurface(const Vec3& direction, const Vec3& face_normal) {
  const float below = Dot(direction, face_normal);
  return below < 0 ? direction - face_normal * (2 * below) : direction;
}
inline Vec3 MirrorDirection(const ShadingPoint& sp) {
  return Normalize(Reflect(-sp.wo, sp.normal));
}
// The perfect mirror's ray from sp, at the time of the ray that found sp (reflected about the
// face normal where the shading normal would send it below the surface), counted; written
// into *out field by field (docs/benchmarks.md, "Stores and loads").
inline void MirrorRay(const ShadingPoint& sp, const Vec3& face_normal, float time,
                      PixelCounts& counts, Ray* out) {
  Vec3 direction = MirrorDirection(sp);
  if (Dot(direction, face_normal) <= 0) direction = Reflect(-sp.wo, face_normal);
  out->origin = sp.origin;  // on the face normal's side, as the reflected ray
  out->direction = direction;
  out->tmin = 0, out->tmax = std::numeric_limits<float>::infinity();
  out->time = time;
  ++counts.rays.reflection;
  // A rough surface with glossy reflection off is a mirror; it still counts as glossy.
  if (sp.material->roughness > 0) counts.effect(Effect::kGlossy).AddPoint(1, false);
}
// The glossy ray from sp along lobe direction `lobe`, at the time of the ray that found sp.
inline void GlossyRay(const ShadingPoint& sp, const Vec3& face_normal, const Vec3& lobe, float time,
                      Ray* out) {
  out->origin = sp.origin;  // on the face normal's side, as the reflected ray
  out->direction = AboveSurface(lobe, face_normal);
  out->tmin = 0, out->tmax = std::numeric_limits<float>::infinity();
  out->time = time;
}

}  // namespace adaptrace
