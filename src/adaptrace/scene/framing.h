#pragma once
// The box a scene's objects occupy, and a camera placed so that the box fills the view
// (`adaptrace render --frame`): for a mesh the scene's camera does not see.

#include <adaptrace/scene/scene_description.h>

#include <limits>
#include <string>

namespace adaptrace {

struct Bounds {
  Vec3 min{std::numeric_limits<float>::infinity()};
  Vec3 max{-std::numeric_limits<float>::infinity()};
  bool Empty() const { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
  void Add(const Vec3& p) {
    min = Min(min, p);
    max = Max(max, p);
  }
};

// The objects' bounds (spheres, quads, triangles and meshes; not the lights), swept over
// the shutter interval for moving ones. Empty when the scene has no objects.
Bounds SceneBounds(const SceneDescription& scene);

// "[-6, 0, -4] to [6, 6, 6]"
std::string FormatBounds(const Bounds& bounds);

// Moves the camera, keeping its direction, up and field of view, so that the sphere around
// `bounds` just fits the view of a width x height image; it looks at and focuses on the
// box's centre (focus_distance 0). Throws InputError when `bounds` is empty.
void FrameBounds(const Bounds& bounds, int width, int height, CameraDescription& camera);

}  // namespace adaptrace
