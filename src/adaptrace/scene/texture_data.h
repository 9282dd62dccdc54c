#pragma once
// Textures as plain data, the part of a scene description that shading looks colours up in:
// images decoded to linear RGB with their mip-maps (texture_loading.h makes them), and the
// procedural checker. render/textures.h does the filtered lookups.

#include <adaptrace/util/vecmath.h>

#include <array>
#include <string>
#include <vector>

namespace adaptrace {

// Texture coordinates are mapped by scale, then rotation (radians, counter-clockwise), then
// offset, as glTF's KHR_texture_transform does.
struct UvTransform {
  std::array<float, 2> offset{0, 0};
  float rotation = 0;
  std::array<float, 2> scale{1, 1};
  bool IsIdentity() const { return *this == UvTransform{}; }
  bool operator==(const UvTransform&) const = default;
};

// One level of a mip-map: width x height linear RGB texels, row by row from the image's top.
struct MipLevel {
  int width = 0;
  int height = 0;
  std::vector<Rgb> texels;
  bool operator==(const MipLevel&) const = default;
};

struct Texture {
  enum class Kind { kImage, kChecker };
  enum class Wrap { kRepeat, kClamp, kMirror };
  std::string source;  // file, "embedded texture N of FILE", or "checker"; for messages
  Kind kind = Kind::kImage;
  std::vector<MipLevel> levels;  // kImage: level 0 the image, each next one half the size
  // kChecker: squares of side 1 / checker_scale in texture coordinates, colours[0] where
  // floor(s u) + floor(s v) is even.
  float checker_scale = 1;
  std::array<Rgb, 2> checker_colours{Rgb(0.0f), Rgb(1.0f)};
  UvTransform transform;
  std::array<Wrap, 2> wrap{Wrap::kRepeat, Wrap::kRepeat};  // along u, along v
  bool operator==(const Texture&) const = default;
};

// Which of a material's colours are textured: indices into SceneDescription::textures, or
// -1. Each texture multiplies its colour; a glTF material's (MetallicRoughness below) are
// looked up before the metallic-roughness mapping instead.
struct MaterialTextures {
  int diffuse = -1;             // JSON "diffuse"; glTF base colour
  int specular = -1;            // JSON "specular"
  int reflective = -1;          // JSON "reflective"
  int emission = -1;            // JSON "emission"; glTF emissive
  int metallic_roughness = -1;  // glTF only: roughness in green, metallic in blue (linear)
  bool Any() const {
    return diffuse >= 0 || specular >= 0 || reflective >= 0 || emission >= 0 ||
           metallic_roughness >= 0;
  }
  bool operator==(const MaterialTextures&) const = default;
};

// glTF's metallic-roughness parameters, kept beside the material they were mapped to
// (scene/gltf_materials.h) so that a textured hit can map its texels the same way.
struct MetallicRoughness {
  bool used = false;  // the material came from glTF
  Rgb base_colour{1.0f};
  float metallic = 1;
  float roughness = 1;
  float transmission = 0;  // KHR_materials_transmission
  Rgb emissive{0.0f};      // emissive factor (times KHR_materials_emissive_strength)
  bool operator==(const MetallicRoughness&) const = default;
};

}  // namespace adaptrace
