#pragma once

#include <adaptrace/util/vecmath.h>

#include <limits>

namespace adaptrace {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // not necessarily unit length for shadow rays
  float tmin = 0;
  float tmax = std::numeric_limits<float>::infinity();
  float time = 0;  // fraction of the shutter interval, in [0, 1]
};

// Up to 8 rays as coordinate arrays, the layout of Embree's packets: filled lane by lane in
// loops the compiler vectorises. Trivial (no initialisers): a packet is made per shading
// packet, and every lane is written before it is read.
struct RayPacket {
  static constexpr int kSize = 8;
  alignas(32) float origin_x[kSize], origin_y[kSize], origin_z[kSize];
  alignas(32) float direction_x[kSize], direction_y[kSize], direction_z[kSize];
  alignas(32) float tmin[kSize], tmax[kSize], time[kSize];

  Ray ray(int i) const {
    Ray r;
    r.origin = {origin_x[i], origin_y[i], origin_z[i]};
    r.direction = {direction_x[i], direction_y[i], direction_z[i]};
    r.tmin = tmin[i], r.tmax = tmax[i], r.time = time[i];
    return r;
  }
};

// Eight 3-vectors as coordinate arrays, each read and written as a whole vector.
struct Vec3Lanes {
  static constexpr int kLanes = RayPacket::kSize;
  alignas(32) float x[kLanes], y[kLanes], z[kLanes];

  Vec3 operator[](int i) const { return {x[i], y[i], z[i]}; }
  void Set(int i, const Vec3& v) { x[i] = v.x, y[i] = v.y, z[i] = v.z; }
};

// Where a ray met a surface.
struct SurfaceHit {
  float t = 0;
  Vec3 point;
  Vec3 geometric_normal;  // unit, as the surface is oriented (not flipped towards the ray)
  Vec3 shading_normal;    // unit, interpolated for meshes with normals, else = geometric
  int material = 0;
  int light = -1;  // the area light this surface is (quad lights, then triangle lights), or -1
  // Size of the numbers `point` and a ray leaving it are computed from (the point's
  // coordinates, the sphere's radius, the triangle's extent): float rounding errors are
  // relative to it, so OffsetRayOrigin pushes leaving rays off by a small multiple of it.
  float scale = 0;
  // Texture coordinates at the point (v down the image), and how many texture-coordinate
  // units one scene unit on the surface spans there (0 where the surface has none): with the
  // ray's footprint they choose a texture's mip level (render/textures.h).
  float u = 0, v = 0;
  float uv_density = 0;
};

// The closest hits of a packet of rays as lane arrays (Accelerator::IntersectPacket), with
// the rays' directions and times beside them: shading reads them all as vectors. Lanes with no
// hit, and lanes past the packet's rays, hold finite stand-ins. Trivial, as RayPacket.
struct HitPacket {
  static constexpr int kLanes = RayPacket::kSize;
  alignas(32) float t[kLanes];
  Vec3Lanes point, geometric_normal, shading_normal;  // as in SurfaceHit
  alignas(32) float scale[kLanes];
  alignas(32) int material[kLanes], light[kLanes];
  alignas(32) float u[kLanes], v[kLanes], uv_density[kLanes];
  Vec3Lanes direction;  // the rays'
  alignas(32) float time[kLanes];
  bool found[kLanes];  // whether ray i hit anything

  void Set(int i, const SurfaceHit& h) {
    t[i] = h.t, scale[i] = h.scale, material[i] = h.material, light[i] = h.light;
    point.Set(i, h.point), geometric_normal.Set(i, h.geometric_normal);
    shading_normal.Set(i, h.shading_normal);
    u[i] = h.u, v[i] = h.v, uv_density[i] = h.uv_density;
  }
  SurfaceHit operator[](int i) const {
    return {t[i], point[i], geometric_normal[i], shading_normal[i], material[i], light[i], scale[i],
            u[i], v[i],     uv_density[i]};
  }
};

// Rays leaving a surface start this many times the hit's scale off it (about 16 float
// spacings), and shadow rays stop at least this many times their target's coordinates short
// of it: more than the rounding, less than any feature a float scene can hold at that scale.
inline constexpr float kRayOffsetPerScale = 2e-6f;

}  // namespace adaptrace
