#pragma once
// glTF's metallic-roughness materials as adaptrace's (docs/scene-format.md, "glTF materials"):
// the mapping, used once for an untextured material and at every hit of a textured one
// (render/textures.h), and the reading of assimp's materials and their textures.

#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

struct aiMaterial;
struct aiScene;

namespace adaptrace {

// Sets m's diffuse, specular, shininess, reflective, roughness, emission, transmissive from
// glTF's parameters (base colour, metallic, roughness, transmission, emissive); ior is left.
void ApplyMetallicRoughness(const MetallicRoughness& p, Material& m);

// The textures of one glTF file, each decoded once however many materials use it.
class GltfTextures {
 public:
  GltfTextures(const std::filesystem::path& file, const aiScene& scene,
               std::vector<Texture>& textures)
      : file_(file), scene_(scene), textures_(textures) {}

  // The index in `textures` of material m's texture of assimp type `type` (slot 0), or -1
  // without one. Throws InputError naming the file for a missing or corrupt image.
  int Find(const aiMaterial& m, int type, bool srgb);

  // Textures that use a second set of texture coordinates (only set 0 is read).
  int other_uv_sets = 0;

 private:
  const std::filesystem::path& file_;
  const aiScene& scene_;
  std::vector<Texture>& textures_;
  std::map<std::tuple<std::string, bool, int, float, float, float, float, float>, int> known_;
};

// assimp's glTF material as adaptrace's, named `name`.
Material MaterialFromGltf(const aiMaterial& material, const std::string& name,
                          GltfTextures& textures);

}  // namespace adaptrace
