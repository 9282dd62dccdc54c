#include <adaptrace/scene/framing.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {

// `p` at the shutter's opening and closing times (accelerator.cpp moves objects by
// velocity x time).
void AddSwept(Bounds& bounds, const Vec3& p, const Vec3& velocity, const CameraDescription& c) {
  bounds.Add(p + velocity * c.shutter_open);
  bounds.Add(p + velocity * c.shutter_close);
}

}  // namespace

Bounds SceneBounds(const SceneDescription& scene) {
  Bounds bounds;
  const CameraDescription& c = scene.camera;
  for (const Sphere& s : scene.spheres)
    for (float sign : {-1.0f, 1.0f})
      AddSwept(bounds, s.center + Vec3(sign * s.radius), s.velocity, c);
  for (const Quad& q : scene.quads)
    for (const Vec3& p :
         {q.corner, q.corner + q.edge_u, q.corner + q.edge_v, q.corner + q.edge_u + q.edge_v})
      AddSwept(bounds, p, q.velocity, c);
  for (const TriangleMesh& mesh : scene.meshes) {
    // Only the vertices the triangles use: a file may hold stray ones.
    for (const auto& triangle : mesh.triangles)
      for (uint32_t v : triangle)
        if (v < mesh.positions.size()) AddSwept(bounds, mesh.positions[v], mesh.velocity, c);
  }
  return bounds;
}

std::string FormatBounds(const Bounds& bounds) {
  if (bounds.Empty()) return "empty";
  return fmt::format("[{:.4g}, {:.4g}, {:.4g}] to [{:.4g}, {:.4g}, {:.4g}]", bounds.min.x,
                     bounds.min.y, bounds.min.z, bounds.max.x, bounds.max.y, bounds.max.z);
}

void FrameBounds(const Bounds& bounds, int width, int height, CameraDescription& camera) {
  if (bounds.Empty()) throw InputError("--frame: the scene has no objects to frame");
  const Vec3 centre = 0.5f * (bounds.min + bounds.max);
  // A flat or point-like box still needs a distance: at least a little radius.
  const float radius = std::max(0.5f * Length(bounds.max - bounds.min), 1e-3f);
  const Vec3 direction = Normalize(camera.target - camera.eye);
  // The narrower of the vertical and horizontal half-angles must hold the sphere.
  const double half_vertical = 0.5 * camera.vertical_fov_degrees * kPi / 180.0;
  const double half_horizontal =
      std::atan(std::tan(half_vertical) * static_cast<double>(width) / std::max(1, height));
  const double half_angle = std::min(half_vertical, half_horizontal);
  const float distance = static_cast<float>(radius / std::sin(half_angle));
  camera.target = centre;
  camera.eye = centre - direction * distance;
  camera.focus_distance = 0;
}

}  // namespace adaptrace
