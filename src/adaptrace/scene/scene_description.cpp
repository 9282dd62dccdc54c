#include <adaptrace/scene/scene_description.h>

namespace adaptrace {

namespace {
Vec3 RotateAboutAxis(const Vec3& p, int axis, float degrees) {
  if (degrees == 0) return p;
  const float radians = degrees * kPi / 180.0f;
  const float c = std::cos(radians), s = std::sin(radians);
  switch (axis) {
    case 0:
      return {p.x, c * p.y - s * p.z, s * p.y + c * p.z};
    case 1:
      return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
    default:
      return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
  }
}
}  // namespace

Vec3 Transform::ApplyToPoint(const Vec3& p) const {
  Vec3 q = p * scale;
  q = RotateAboutAxis(q, 0, rotate_degrees.x);
  q = RotateAboutAxis(q, 1, rotate_degrees.y);
  q = RotateAboutAxis(q, 2, rotate_degrees.z);
  return q + translate;
}

bool Transform::IsIdentity() const {
  return translate == Vec3(0.0f) && rotate_degrees == Vec3(0.0f) && scale == Vec3(1.0f);
}

size_t SceneDescription::TriangleCount() const {
  size_t count = 0;
  for (const TriangleMesh& mesh : meshes) count += mesh.triangles.size();
  return count;
}

}  // namespace adaptrace
