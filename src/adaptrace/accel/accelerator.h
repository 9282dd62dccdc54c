#pragma once
// The one door to Embree: builds the BVH of a scene's spheres, quads, meshes and quad
// lights (with linear motion where objects move) and answers closest-hit and occlusion
// queries. No other file sees an Embree handle.

#include <adaptrace/accel/light_volume.h>
#include <adaptrace/accel/ray.h>
#include <adaptrace/scene/scene_description.h>

#include <memory>
#include <vector>

namespace adaptrace {

class Accelerator {
 public:
  // Camera rays are traced this many at a time (Embree's 8-wide packets).
  static constexpr int kPacketSize = RayPacket::kSize;

  // Keeps a reference to `scene`: it must outlive the accelerator.
  explicit Accelerator(const SceneDescription& scene);
  ~Accelerator();
  Accelerator(const Accelerator&) = delete;
  Accelerator& operator=(const Accelerator&) = delete;

  // Closest hit in (tmin, tmax); fills `hit` and returns true when there is one.
  bool Intersect(const Ray& ray, SurfaceHit* hit) const;
  // Whether anything blocks the ray within (tmin, tmax).
  bool Occluded(const Ray& ray) const;
  // Closest hits of `count` <= kPacketSize coherent rays; hits->found[i] says whether ray i
  // hit.
  void IntersectPacket(const Ray* rays, int count, HitPacket* hits) const;
  // Occlusion of the packet's rays i with active[i] at once (Embree's 8-wide packets):
  // occluded[i] is what Occluded(packet.ray(i)) says; false for inactive lanes.
  void OccludedPacket(const RayPacket& packet, const bool* active, bool* occluded) const;

  // Whether anything may block some shadow ray inside `pyramid` (light_volume.h) at shutter
  // fraction `time`, quad light `light` itself aside: false is a certificate that every
  // ray from the apex to the light gets through; true may be a false alarm (a primitive
  // close to the pyramid, or too many near it to test).
  bool MayBlock(const LightPyramid& pyramid, float time, int light) const;
  // Whether the first primitive that the ray to the pyramid's first corner meets blocks
  // every ray in the pyramid (light_volume.h's BlocksAll tests): true is a certificate that
  // no part of the light is visible. Traces one ray.
  bool BlocksAll(const LightPyramid& pyramid, float time, int light) const;

  // Raw throughput probes for the benchmarks: trace without building a SurfaceHit.
  bool IntersectRaw(const Ray& ray) const;
  int IntersectPacketRaw(const Ray* rays, int count) const;
  bool OccludedRaw(const Ray& ray) const { return Occluded(ray); }

  // Benchmark support: rays recorded by the benchmarks (bench/ray_recorder.h), to be traced
  // again with no shading at all.
  struct RayLog {
    std::vector<std::vector<Ray>> packets;            // coherent closest-hit queries
    std::vector<Ray> closest;                         // single closest-hit queries
    std::vector<Ray> occlusion;                       // shadow rays
    std::vector<std::vector<Ray>> occlusion_packets;  // shadow rays traced as packets
    size_t size() const;
  };
  // Traces a log's rays again and returns how many hit: the same calls (packets as
  // packets), or with `single_rays` every query one ray at a time.
  size_t Replay(const RayLog& log, size_t begin_fraction_of_1000 = 0,
                size_t end_fraction_of_1000 = 1000, bool single_rays = false) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptrace
