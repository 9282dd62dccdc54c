#pragma once
// The scene as plain data: what a scene file, a built-in scene or a test describes.
// Nothing here knows about Embree; Scene (scene.h) turns this into something renderable.
// Every struct compares member by member (floats with ==, so -0 equals 0).

#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/texture_data.h>
#include <adaptrace/util/vecmath.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace adaptrace {

// Normalised Blinn-Phong plus perfect mirror, the paper's homework material, with room for
// glossy (roughness) and dielectric (transmission) extensions.
struct Material {
  std::string name;
  Rgb diffuse{0.5f};       // Lambertian albedo kd
  Rgb specular{0.0f};      // Blinn-Phong ks
  float shininess = 0;     // Blinn-Phong exponent
  Rgb reflective{0.0f};    // perfect-mirror reflectance kr
  Rgb emission{0.0f};      // emitted radiance
  float roughness = 0;     // 0 = perfect mirror; > 0 blurs reflections (glossy)
  Rgb transmissive{0.0f};  // dielectric transmittance (refraction)
  float ior = 1.5f;
  // Textures multiplying the colours above, and glTF's parameters (scene/texture_data.h).
  MaterialTextures textures{};
  MetallicRoughness metallic_roughness{};
  bool operator==(const Material&) const = default;
};

// Scale, then rotate about x, y, z (degrees, in that order), then translate.
struct Transform {
  Vec3 translate{0.0f};
  Vec3 rotate_degrees{0.0f};
  Vec3 scale{1.0f};
  Vec3 ApplyToPoint(const Vec3& p) const;
  bool IsIdentity() const;
  bool operator==(const Transform&) const = default;
};

struct Sphere {
  Vec3 center;
  float radius = 1;
  int material = 0;
  Vec3 velocity{0.0f};  // scene units per unit of shutter time (motion blur)
  bool operator==(const Sphere&) const = default;
};

// A parallelogram: corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v.
struct Quad {
  Vec3 corner, edge_u, edge_v;
  int material = 0;
  Vec3 velocity{0.0f};
  bool operator==(const Quad&) const = default;
};

struct TriangleMesh {
  std::string source;  // file it came from, or a name; used in messages
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // empty, or one unit normal per position
  std::vector<std::array<uint32_t, 3>> triangles;
  int material = 0;
  Vec3 velocity{0.0f};
  // Normals computed smooth (split across creases) when the scene asked ("smooth": true);
  // the normals above are the result (smooth_normals.h).
  bool smooth = false;
  float crease_angle_degrees = 60;
  // Texture coordinates: empty, or one (u, v) per position; v runs down the image (glTF's).
  std::vector<std::array<float, 2>> uvs{};
  bool operator==(const TriangleMesh&) const = default;
};

// Radiant intensity in every direction; irradiance at distance r is intensity / r^2.
struct PointLight {
  Vec3 position;
  Rgb intensity{1.0f};
  bool operator==(const PointLight&) const = default;
};

// A one-sided emitter on a parallelogram, emitting towards edge_u x edge_v.
struct QuadLight {
  Vec3 corner, edge_u, edge_v;
  Rgb radiance{1.0f};
  bool operator==(const QuadLight&) const = default;
  Vec3 Centre() const { return corner + 0.5f * (edge_u + edge_v); }
  Vec3 Normal() const { return Normalize(Cross(edge_u, edge_v)); }
  float Area() const { return Length(Cross(edge_u, edge_v)); }
};

struct CameraDescription {
  Vec3 eye{0, 1, 5};
  Vec3 target{0, 1, 0};
  Vec3 up{0, 1, 0};
  float vertical_fov_degrees = 40;
  float aperture_radius = 0;  // 0 = pinhole; thin lens otherwise (depth of field)
  float focus_distance = 0;   // 0 = distance from eye to target
  float shutter_open = 0;     // shutter interval; motion = velocity * (close - open)
  float shutter_close = 1;
  bool operator==(const CameraDescription&) const = default;
};

struct ImageSettings {
  int width = 640;
  int height = 480;
  bool operator==(const ImageSettings&) const = default;
};

struct SceneDescription {
  std::string name;  // file path or builtin:NAME, for messages and stats
  CameraDescription camera;
  ImageSettings image;
  Rgb background{0.0f};
  Rgb ambient{0.0f};      // constant ambient light, added as kd * ambient
  int max_depth = 5;      // reflection recursion depth (camera ray = depth 0)
  RenderSettings render;  // how each distributed effect is sampled; CLI flags override it

  std::vector<Material> materials;
  std::vector<Sphere> spheres;
  std::vector<Quad> quads;
  std::vector<TriangleMesh> meshes;
  std::vector<PointLight> point_lights;
  std::vector<QuadLight> quad_lights;
  std::vector<Texture> textures;  // Material::textures index these
  // What importing a file (glTF) decided for the user: "no camera: framed automatically",
  // lights skipped... The CLI prints them after the render's summary.
  std::vector<std::string> import_notes;
  bool auto_framed = false;  // the camera was placed by FrameBounds, not taken from a file
  bool operator==(const SceneDescription&) const = default;

  size_t TriangleCount() const;

  // Appends a material; returns its index, for the shapes that use it.
  int AddMaterial(Material m) {
    materials.push_back(std::move(m));
    return static_cast<int>(materials.size()) - 1;
  }
};

}  // namespace adaptrace
