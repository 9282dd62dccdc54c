#include <adaptrace/render/motion_footprint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace adaptrace {

namespace {

struct Box {
  Vec3 min{std::numeric_limits<float>::infinity()};
  Vec3 max{-std::numeric_limits<float>::infinity()};
  void Add(const Vec3& p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
  }
  bool Empty() const { return !(min.x <= max.x); }
};

// The swept bounds of an object whose points are `points` at rest: each point at shutter
// open and at shutter close (the motion is linear, as the accelerator's two time steps).
template <class Points>
Box Swept(const CameraDescription& camera, const Vec3& velocity, Points&& for_each_point) {
  Box box;
  const Vec3 open = velocity * camera.shutter_open, close = velocity * camera.shutter_close;
  for_each_point([&](const Vec3& p) {
    box.Add(p + open);
    box.Add(p + close);
  });
  return box;
}

std::vector<Box> MovingBoxes(const SceneDescription& scene) {
  std::vector<Box> boxes;
  const CameraDescription& camera = scene.camera;
  const auto moves = [](const Vec3& v) { return !(v == Vec3(0.0f)); };
  for (const Sphere& s : scene.spheres)
    if (moves(s.velocity))
      boxes.push_back(Swept(camera, s.velocity, [&](auto add) {
        add(s.center - Vec3(s.radius));
        add(s.center + Vec3(s.radius));
      }));
  for (const Quad& q : scene.quads)
    if (moves(q.velocity))
      boxes.push_back(Swept(camera, q.velocity, [&](auto add) {
        add(q.corner), add(q.corner + q.edge_u), add(q.corner + q.edge_v);
        add(q.corner + q.edge_u + q.edge_v);
      }));
  for (const TriangleMesh& m : scene.meshes)
    if (moves(m.velocity))
      boxes.push_back(Swept(camera, m.velocity, [&](auto add) {
        for (const Vec3& p : m.positions) add(p);
      }));
  return boxes;
}

}  // namespace

std::vector<uint8_t> MovingObjectFootprint(const SceneDescription& scene, int width, int height) {
  std::vector<uint8_t> mask(static_cast<size_t>(width) * height, 0);
  // The camera's frame as render/camera.cpp makes it.
  const CameraDescription& c = scene.camera;
  const Vec3 forward = Normalize(c.target - c.eye);
  const Vec3 right = Normalize(Cross(forward, c.up));
  const Vec3 up = Cross(right, forward);
  const float half_height = std::tan(0.5f * c.vertical_fov_degrees * kPi / 180.0f);
  const float half_width = half_height * static_cast<float>(width) / static_cast<float>(height);
  const float aperture = c.aperture_radius;
  const float focus = c.focus_distance > 0 ? c.focus_distance : Length(c.target - c.eye);
  for (const Box& box : MovingBoxes(scene)) {
    if (box.Empty()) continue;
    // Film rectangle of the box's corners in normalised device coordinates, widened by the
    // lens: a point at depth z seen from lens offset l lands l * |1/f - 1/z| off its pinhole
    // position (on the image plane at distance 1).
    float lo_x = std::numeric_limits<float>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    float blur = 0;
    bool behind = false;
    for (int k = 0; k < 8; ++k) {
      const Vec3 p{k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                   k & 4 ? box.max.z : box.min.z};
      const Vec3 d = p - c.eye;
      const float z = Dot(d, forward);
      if (z <= 1e-4f * (1.0f + Length(d))) {
        behind = true;  // at or behind the eye: it may be anywhere in the view
        break;
      }
      const float x = Dot(d, right) / z, y = Dot(d, up) / z;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
      if (aperture > 0) blur = std::max(blur, aperture * std::abs(1.0f / focus - 1.0f / z));
    }
    int x0 = 0, x1 = width - 1, y0 = 0, y1 = height - 1;
    if (!behind) {
      // ndc x = x / half_width, film x = (ndc x + 1) width / 2; film y runs downwards. One
      // pixel of margin each side covers the rounding and the pixel's own extent.
      // Clamped so that a box near the eye plane casts no float too large for an int.
      const float w = static_cast<float>(width), h = static_cast<float>(height);
      const auto film_x = [&](float v) {
        return std::clamp((v / half_width + 1.0f) * 0.5f * w, -2.0f, w + 2.0f);
      };
      const auto film_y = [&](float v) {
        return std::clamp((1.0f - v / half_height) * 0.5f * h, -2.0f, h + 2.0f);
      };
      const float fx0 = film_x(lo_x - blur), fx1 = film_x(hi_x + blur);
      const float fy0 = film_y(hi_y + blur), fy1 = film_y(lo_y - blur);
      if (fx1 < -1 || fy1 < -1 || fx0 > width + 1 || fy0 > height + 1) continue;
      x0 = std::max(0, static_cast<int>(std::floor(fx0)) - 1);
      x1 = std::min(width - 1, static_cast<int>(std::floor(fx1)) + 1);
      y0 = std::max(0, static_cast<int>(std::floor(fy0)) - 1);
      y1 = std::min(height - 1, static_cast<int>(std::floor(fy1)) + 1);
    }
    for (int y = y0; y <= y1; ++y)
      std::fill(mask.begin() + static_cast<size_t>(y) * width + x0,
                mask.begin() + static_cast<size_t>(y) * width + x1 + 1, uint8_t{1});
  }
  return mask;
}

}  // namespace adaptrace
