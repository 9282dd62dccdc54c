#include <adaptrace/scene/gltf_materials.h>
#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/texture_loading.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <assimp/GltfMaterial.h>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {

// glTF's uris may be percent-encoded ("my%20wood.png").
std::string DecodeUri(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// assimp stores KHR_texture_transform re-expressed for its own flipped v and its rotation
// about the image's centre (glTF2Importer.cpp); this undoes that, giving glTF's offset,
// rotation and scale, which apply to glTF's (unflipped) coordinates as the mesh keeps them.
UvTransform GltfTransform(const aiUVTransform& t) {
  UvTransform result;
  const float rotation = -t.mRotation;
  const float c = std::cos(rotation), s = std::sin(rotation);
  result.scale = {t.mScaling.x, t.mScaling.y};
  result.rotation = rotation;
  result.offset[0] = t.mTranslation.x - 0.5f * t.mScaling.x * (-c + s + 1);
  result.offset[1] = -(t.mTranslation.y - 0.5f * t.mScaling.y * (s + c - 1) - 1 + t.mScaling.y);
  return result;
}

Texture::Wrap WrapOf(int mode) {
  switch (mode) {
    case aiTextureMapMode_Clamp:
      return Texture::Wrap::kClamp;
    case aiTextureMapMode_Mirror:
      return Texture::Wrap::kMirror;
    default:
      return Texture::Wrap::kRepeat;
  }
}

}  // namespace

void ApplyMetallicRoughness(const MetallicRoughness& p, Material& m) {
  const float metallic = std::clamp(p.metallic, 0.0f, 1.0f);
  const float roughness = std::clamp(p.roughness, 0.0f, 1.0f);
  const float transmission = std::clamp(p.transmission, 0.0f, 1.0f);
  const float dielectric = 1 - metallic;
  m.diffuse = p.base_colour * (dielectric * (1 - transmission));
  // Highlights of the lights: 4% for dielectrics, the base colour for metals.
  m.specular = Rgb(0.04f * dielectric) + p.base_colour * metallic;
  // Blinn-Phong's exponent for a microfacet lobe of width alpha = roughness^2.
  const float alpha = std::max(roughness * roughness, 1e-3f);
  m.shininess = std::min(2 / (alpha * alpha) - 2, 1e4f);
  // Metals reflect the scene, blurred by the same alpha (adaptrace's roughness is a width).
  m.reflective = p.base_colour * metallic;
  m.roughness = roughness * roughness;
  m.transmissive = p.base_colour * (dielectric * transmission);
  m.emission = p.emissive;
}

int GltfTextures::Find(const aiMaterial& m, int type, bool srgb) {
  const auto kind = static_cast<aiTextureType>(type);
  if (m.GetTextureCount(kind) == 0) return -1;
  aiString path;
  unsigned int uv_index = 0;
  if (m.GetTexture(kind, 0, &path, nullptr, &uv_index) != AI_SUCCESS) return -1;
  if (uv_index != 0) ++other_uv_sets;
  aiUVTransform transform;
  const bool transformed = m.Get(_AI_MATKEY_UVTRANSFORM_BASE, kind, 0, transform) == AI_SUCCESS;
  int wrap = aiTextureMapMode_Wrap, wrap_v = aiTextureMapMode_Wrap;
  m.Get(AI_MATKEY_MAPPINGMODE_U(kind, 0), wrap);
  m.Get(AI_MATKEY_MAPPINGMODE_V(kind, 0), wrap_v);
  const UvTransform uv = transformed ? GltfTransform(transform) : UvTransform{};
  const std::string name = path.C_Str();
  const auto key = std::tuple(name, srgb, wrap * 16 + wrap_v, uv.offset[0], uv.offset[1],
                              uv.rotation, uv.scale[0], uv.scale[1]);
  if (const auto known = known_.find(key); known != known_.end()) return known->second;

  const TextureEncoding encoding = srgb ? TextureEncoding::kSrgb : TextureEncoding::kLinear;
  Texture texture;
  try {
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(path.C_Str())) {
      const std::string label =
          fmt::format("{} (embedded image {})", file_.string(),
                      name.starts_with('*') ? name.substr(1) : "\"" + name + "\"");
      if (embedded->mHeight != 0) {  // raw texels, BGRA
        std::vector<Rgb> texels;
        for (size_t i = 0; i < size_t(embedded->mWidth) * embedded->mHeight; ++i) {
          const aiTexel& t = embedded->pcData[i];
          const auto decode = [&](unsigned char c) {
            return srgb ? SrgbToLinear(static_cast<float>(c) / 255.0f)
                        : static_cast<float>(c) / 255.0f;
          };
          texels.push_back({decode(t.r), decode(t.g), decode(t.b)});
        }
        texture = MakeImageTexture(static_cast<int>(embedded->mWidth),
                                   static_cast<int>(embedded->mHeight), std::move(texels), label);
      } else {
        texture = DecodeTextureImage(reinterpret_cast<const unsigned char*>(embedded->pcData),
                                     embedded->mWidth, label, encoding);
      }
    } else {
      texture = LoadTextureFile(file_.parent_path() / DecodeUri(name), encoding);
    }
  } catch (const TextureFileError& e) {
    FailMeshFile(file_, fmt::format("texture \"{}\": {}", name, e.problem()));
  }
  texture.transform = uv;
  texture.wrap = {WrapOf(wrap), WrapOf(wrap_v)};
  textures_.push_back(std::move(texture));
  const int index = static_cast<int>(textures_.size()) - 1;
  known_.emplace(key, index);
  return index;
}

Material MaterialFromGltf(const aiMaterial& material, const std::string& name,
                          GltfTextures& textures) {
  Material m;
  m.name = name;
  MetallicRoughness& p = m.metallic_roughness;
  p.used = true;
  aiColor4D base(1, 1, 1, 1);
  if (material.Get(AI_MATKEY_BASE_COLOR, base) != AI_SUCCESS)
    material.Get(AI_MATKEY_COLOR_DIFFUSE, base);
  p.base_colour = {base.r, base.g, base.b};
  material.Get(AI_MATKEY_METALLIC_FACTOR, p.metallic);
  material.Get(AI_MATKEY_ROUGHNESS_FACTOR, p.roughness);
  material.Get(AI_MATKEY_TRANSMISSION_FACTOR, p.transmission);
  aiColor3D emissive(0, 0, 0);
  material.Get(AI_MATKEY_COLOR_EMISSIVE, emissive);
  float strength = 1;
  material.Get(AI_MATKEY_EMISSIVE_INTENSITY, strength);
  p.emissive = Rgb(emissive.r, emissive.g, emissive.b) * strength;
  float ior = 1.5f;
  if (material.Get(AI_MATKEY_REFRACTI, ior) == AI_SUCCESS && ior > 0) m.ior = ior;
  ApplyMetallicRoughness(p, m);

  m.textures.diffuse = textures.Find(material, aiTextureType_BASE_COLOR, true);
  if (m.textures.diffuse < 0)
    m.textures.diffuse = textures.Find(material, aiTextureType_DIFFUSE, true);
  // assimp gives the metallic-roughness image as glTF's own key (type unknown), and as metalness.
  m.textures.metallic_roughness = textures.Find(material, aiTextureType_UNKNOWN, false);
  if (m.textures.metallic_roughness < 0)
    m.textures.metallic_roughness = textures.Find(material, aiTextureType_METALNESS, false);
  m.textures.emission = textures.Find(material, aiTextureType_EMISSIVE, true);
  // A constant emission makes the material's triangles area lights (ImportGltf); a
  // textured one stays a surface, seen by camera and reflection rays.
  return m;
}

}  // namespace adaptrace
