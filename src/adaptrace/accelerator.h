#pragma once
// The one door to Embree: builds the BVH of a scene's spheres, quads, meshes and quad
// lights (with linear motion where objects move) and answers closest-hit and occlusion
// queries. No other file sees an Embree handle.

#include <adaptrace/ray.h>
#include <adaptrace/scene_description.h>

#include <memory>

namespace adaptrace {

class Accelerator {
 public:
  // Camera rays are traced this many at a time (Embree's 8-wide packets).
  static constexpr int kPacketSize = 8;

  // Keeps a reference to `scene`: it must outlive the accelerator.
  explicit Accelerator(const SceneDescription& scene);
  ~Accelerator();
  Accelerator(const Accelerator&) = delete;
  Accelerator& operator=(const Accelerator&) = delete;

  // Closest hit in (tmin, tmax); fills `hit` and returns true when there is one.
  bool Intersect(const Ray& ray, SurfaceHit* hit) const;
  // Whether anything blocks the ray within (tmin, tmax).
  bool Occluded(const Ray& ray) const;
  // Closest hits of `count` <= kPacketSize coherent rays; found[i] says whether ray i hit.
  void IntersectPacket(const Ray* rays, int count, SurfaceHit* hits, bool* found) const;

  // Raw throughput probes for the benchmarks: trace without building a SurfaceHit.
  bool IntersectRaw(const Ray& ray) const;
  int IntersectPacketRaw(const Ray* rays, int count) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptrace
