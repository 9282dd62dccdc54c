#pragma once
// The scene as plain data: what a scene file, a built-in scene or a test describes.
// Nothing here knows about Embree; Scene (scene.h) turns this into something renderable.
// Every struct compares member by member (floats with ==, so -0 equals 0).

#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/texture_data.h>
#include <adaptrace/util/vecmath.h>

#include <array>
#include <cstdint>
#include <optional>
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

// A one-sided emitter on the triangle vertices[0..2], emitting towards
// (v1 - v0) x (v2 - v0). Emissive meshes become one of these per triangle.
struct TriangleLight {
  std::array<Vec3, 3> vertices;
  Rgb radiance{1.0f};
  bool operator==(const TriangleLight&) const = default;
  Vec3 Centroid() const { return (vertices[0] + vertices[1] + vertices[2]) / 3.0f; }
  Vec3 Cross() const {
    return adaptrace::Cross(vertices[1] - vertices[0], vertices[2] - vertices[0]);
  }
  Vec3 Normal() const { return Normalize(Cross()); }
  float Area() const { return 0.5f * Length(Cross()); }
};

// A cone of light from `position` along `direction` (unit; the way the light travels):
// radiant intensity `intensity` on the axis (the units of PointLight), scaled by the smooth
// falloff of glTF's KHR_lights_punctual between the inner and the outer cone half-angles
// (SpotFalloff, render/lights.h): full inside the inner, none outside the outer.
struct SpotLight {
  Vec3 position;
  Vec3 direction{0, -1, 0};
  Rgb intensity{1.0f};
  float inner_cone_degrees = 0;
  float outer_cone_degrees = 45;
  bool operator==(const SpotLight&) const = default;
};

// Parallel light from infinitely far away, travelling along unit `direction`: `irradiance`
// on a surface that faces it (glTF's lux), cos-weighted elsewhere.
struct DirectionalLight {
  Vec3 direction{0, -1, 0};
  Rgb irradiance{1.0f};
  bool operator==(const DirectionalLight&) const = default;
};

// For importers (glTF's KHR_lights_punctual): a spot from cone half-angles in radians, as
// glTF gives them (inner defaults to 0, outer to pi/4 there), and a direction of any length.
inline SpotLight MakeSpotLight(const Vec3& position, const Vec3& direction, const Rgb& intensity,
                               float inner_cone_radians, float outer_cone_radians) {
  constexpr float kDegrees = 57.29577951308232f;
  return {position, Normalize(direction), intensity, inner_cone_radians * kDegrees,
          outer_cone_radians * kDegrees};
}
inline DirectionalLight MakeDirectionalLight(const Vec3& direction, const Rgb& irradiance) {
  return {Normalize(direction), irradiance};
}

// Light from infinitely far in every direction: a constant radiance `colour`, or an
// equirectangular (latitude-longitude) map of radiance times `intensity`, turned by
// `rotation_degrees` about +y. The map's top row looks along +y, its centre column along -z,
// its columns go round towards +x (render/environment_light.h). Camera rays that miss
// everything see it (in place of the background).
struct EnvironmentLight {
  Rgb colour{0.0f};  // without a map
  std::string map;   // the map's file as the scene names it ("" = constant colour)
  int map_width = 0, map_height = 0;
  std::vector<Rgb> map_pixels;  // row-major, top row first, as read from the file
  float intensity = 1;
  float rotation_degrees = 0;
  bool operator==(const EnvironmentLight&) const = default;
  bool has_map() const { return !map_pixels.empty(); }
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
  std::vector<TriangleLight> triangle_lights;  // area lights after the quad lights
  std::vector<SpotLight> spot_lights;
  std::vector<DirectionalLight> directional_lights;
  std::optional<EnvironmentLight> environment;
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
