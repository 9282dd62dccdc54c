#pragma once
// Whitted-style recursive ray tracing: emission, direct light from point and quad lights
// with shadow rays, perfect mirror reflection up to a maximum depth, background and an
// optional ambient term.

#include <adaptrace/random.h>
#include <adaptrace/ray.h>
#include <adaptrace/ray_counts.h>
#include <adaptrace/scene.h>

namespace adaptrace {

class Integrator {
 public:
  explicit Integrator(const Scene& scene) : scene_(scene) {}

  // Radiance arriving along `ray` (depth 0 = a camera ray).
  Rgb Li(const Ray& ray, int depth, const RandomStream& random, RayCounts& counts) const;

  // The same, when the closest hit of the ray is already known (`hit` null = it escaped),
  // e.g. because camera rays were traced as a packet.
  Rgb Shade(const Ray& ray, const SurfaceHit* hit, int depth, const RandomStream& random,
            RayCounts& counts) const;

 private:
  Rgb DirectLight(const SurfaceHit& hit, const Material& m, const Vec3& n, const Vec3& wo,
                  const Vec3& origin, RayCounts& counts) const;

  const Scene& scene_;
};

// Where a ray leaving a surface should start so it does not hit the surface it leaves:
// pushed off along the face normal by an amount that grows with the coordinates.
Vec3 OffsetRayOrigin(const Vec3& point, const Vec3& face_normal, const Vec3& direction);

}  // namespace adaptrace
