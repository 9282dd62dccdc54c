#include <adaptrace/scene/framing.h>
#include <adaptrace/scene/gltf_materials.h>
#include <adaptrace/scene/gltf_scene.h>
#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_flatten.h>
#include <adaptrace/scene/mesh_guards.h>
#include <adaptrace/scene/mesh_loader.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cmath>

namespace adaptrace {

namespace {

// The node's transform to the file's space: its own and its ancestors'.
aiMatrix4x4 NodeToFile(const aiNode* node) {
  aiMatrix4x4 m;
  for (; node != nullptr; node = node->mParent) m = node->mTransformation * m;
  return m;
}

const aiNode* FindNode(const aiScene& scene, const aiString& name) {
  return scene.mRootNode != nullptr ? scene.mRootNode->FindNode(name) : nullptr;
}

Vec3 ToVec3(const aiVector3D& v) { return {v.x, v.y, v.z}; }

// A point of a node's space in scene space: the node's transforms, then `transform`.
Vec3 ToScene(const aiMatrix4x4& to_file, const Transform& transform, const aiVector3D& p) {
  return transform.ApplyToPoint(ToVec3(to_file * p));
}

std::string MaterialName(const aiMaterial& material, unsigned int index) {
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0) return name.C_Str();
  return fmt::format("material {}", index);
}

// The camera's view in scene space; false for an orthographic camera (not supported).
bool CameraFromGltf(const aiScene& scene, const aiCamera& camera, const Transform& transform,
                    CameraDescription& out, float* aspect) {
  const aiNode* node = FindNode(scene, camera.mName);
  const aiMatrix4x4 to_file = NodeToFile(node);
  // assimp 5.2.5 copies the node's translation into the camera's position as well, though
  // the node's transform places the camera already: that copy is taken out again.
  aiVector3D position = camera.mPosition;
  if (node != nullptr) {
    const aiMatrix4x4& own = node->mTransformation;
    if (position == aiVector3D(own.a4, own.b4, own.c4)) position = aiVector3D(0, 0, 0);
  }
  const Vec3 eye = ToScene(to_file, transform, position);
  const Vec3 ahead = ToScene(to_file, transform, position + camera.mLookAt);
  const Vec3 up = ToScene(to_file, transform, position + camera.mUp) - eye;
  if (camera.mHorizontalFOV <= 0) return false;
  // assimp 5.2.5 gives glTF's vertical field of view times the aspect ratio (1 when the file
  // gives none) as the horizontal one.
  const float ratio = camera.mAspect > 0 ? camera.mAspect : 1.0f;
  out.eye = eye;
  out.target = ahead;
  out.up = Normalize(up);
  out.vertical_fov_degrees = camera.mHorizontalFOV / ratio * 180 / kPi;
  out.aperture_radius = 0;
  out.focus_distance = 0;
  *aspect = camera.mAspect;
  return IsFinite(eye) && IsFinite(ahead) && IsFinite(out.up) && !(eye == ahead) &&
         out.vertical_fov_degrees > 0 && out.vertical_fov_degrees < 180;
}

}  // namespace

bool IsGltfPath(const std::filesystem::path& path) {
  const std::string extension = LowerCaseMeshExtension(path);
  return extension == ".gltf" || extension == ".glb";
}

GltfLights LightsFromGltf(const aiScene& scene, const Transform& transform) {
  GltfLights lights;
  for (unsigned int i = 0; i < scene.mNumLights; ++i) {
    const aiLight& light = *scene.mLights[i];
    const aiMatrix4x4 to_file = NodeToFile(FindNode(scene, light.mName));
    // assimp multiplies glTF's intensity (candela for point and spot lights) into the colour;
    // it is taken as adaptrace's radiant intensity unchanged.
    const Rgb intensity(light.mColorDiffuse.r, light.mColorDiffuse.g, light.mColorDiffuse.b);
    switch (light.mType) {
      case aiLightSource_POINT:
        lights.point.push_back({ToScene(to_file, transform, light.mPosition), intensity});
        break;
      case aiLightSource_SPOT: {
        // assimp gives the cone half-angles in radians and the direction the light points.
        const Vec3 position = ToScene(to_file, transform, light.mPosition);
        const Vec3 ahead = ToScene(to_file, transform, light.mPosition + light.mDirection);
        lights.spot.push_back(MakeSpotLight(position, ahead - position, intensity,
                                            light.mAngleInnerCone, light.mAngleOuterCone));
        break;
      }
      case aiLightSource_DIRECTIONAL: {  // glTF's lux, taken as irradiance
        const Vec3 origin = ToScene(to_file, transform, light.mPosition);
        const Vec3 ahead = ToScene(to_file, transform, light.mPosition + light.mDirection);
        lights.directional.push_back(MakeDirectionalLight(ahead - origin, intensity));
        break;
      }
      default:
        ++lights.other_skipped;
        break;
    }
  }
  return lights;
}

GltfImportResult ImportGltf(const std::filesystem::path& path, const GltfImportOptions& options,
                            SceneDescription& scene) {
  GltfImportResult result;
  Assimp::Importer importer;
  const std::string stem = path.stem().string();
  WithMeshFileErrors(path, [&] {
    const aiScene& file = ReadMeshScene(path, importer, true);
    // Materials and their meshes: one mesh per material that has triangles.
    std::vector<Texture> textures;
    GltfTextures texture_reader(path, file, textures);
    const size_t texture_base = scene.textures.size();
    const auto offset = [&](int& index) {
      if (index >= 0) index += static_cast<int>(texture_base);
    };
    bool rough_metal = false;
    size_t meshes_added = 0;
    for (unsigned int i = 0; i < std::max(file.mNumMaterials, 1u); ++i) {
      FlattenOptions flatten;
      flatten.material = file.mNumMaterials > 0 ? static_cast<int>(i) : -1;
      flatten.with_uvs = true;
      flatten.allow_empty = true;
      TriangleMesh mesh = FlattenAssimpScene(path, file, options.transform, flatten);
      if (mesh.triangles.empty()) continue;
      Material material;
      if (file.mNumMaterials > 0) {
        material = MaterialFromGltf(
            *file.mMaterials[i], stem + "/" + MaterialName(*file.mMaterials[i], i), texture_reader);
      } else {
        material.name = stem + "/default";
      }
      rough_metal = rough_metal || (material.metallic_roughness.metallic > 0 &&
                                    material.metallic_roughness.roughness > 0.05f);
      offset(material.textures.diffuse);
      offset(material.textures.specular);
      offset(material.textures.reflective);
      offset(material.textures.emission);
      offset(material.textures.metallic_roughness);
      if (!material.textures.Any()) mesh.uvs.clear();  // nothing looks them up
      // An emissive material with a constant emission becomes area lights: every triangle a
      // triangle light of that radiance, sampled by the shadow methods, and no surface
      // beside it (the lights are the visible emitters). A textured emission stays a surface.
      if (MaxComponent(material.emission) > 0 && material.textures.emission < 0) {
        size_t added = 0;
        for (const auto& t : mesh.triangles) {
          const TriangleLight light{
              {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]},
              material.emission};
          if (!(light.Area() > 0) || !IsFinite(light.Normal())) continue;
          scene.triangle_lights.push_back(light);
          ++added;
        }
        result.notes.push_back(
            fmt::format("emissive material \"{}\": {} triangle lights", material.name, added));
        ++meshes_added;
        continue;
      }
      mesh.source = fmt::format("{} ({})", path.string(), material.name);
      mesh.material = scene.AddMaterial(std::move(material));
      scene.meshes.push_back(std::move(mesh));
      ++meshes_added;
    }
    if (meshes_added == 0) FailMeshFile(path, "contains no triangles");
    for (Texture& t : textures) scene.textures.push_back(std::move(t));
    if (texture_reader.other_uv_sets > 0)
      result.notes.push_back(fmt::format(
          "{} texture(s) ask for a second set of texture coordinates (the first is used)",
          texture_reader.other_uv_sets));
    if (rough_metal)
      result.notes.push_back(
          "rough metals reflect as sharp mirrors unless glossy reflection is on (--glossy uniform "
          "or adaptive)");

    for (unsigned int i = 0; i < file.mNumCameras; ++i)
      result.camera_names.push_back(file.mCameras[i]->mName.C_Str());
    if (options.camera) {
      const aiCamera* chosen = nullptr;
      for (unsigned int i = 0; i < file.mNumCameras; ++i) {
        if (options.camera_name.empty() || options.camera_name == file.mCameras[i]->mName.C_Str()) {
          chosen = file.mCameras[i];
          break;
        }
      }
      if (!chosen && !options.camera_name.empty()) {
        std::string list;
        for (const std::string& name : result.camera_names)
          list += (list.empty() ? "" : ", ") + fmt::format("\"{}\"", name);
        throw InputError(SourceLocation{path.string(), 0},
                         fmt::format("no camera named \"{}\" ({})", options.camera_name,
                                     list.empty() ? "the file has no cameras" : "it has " + list));
      }
      float aspect = 0;
      if (chosen && CameraFromGltf(file, *chosen, options.transform, scene.camera, &aspect)) {
        result.camera_found = true;
        if (aspect > 0) {
          scene.image.width =
              std::max(1, static_cast<int>(std::lround(scene.image.height * aspect)));
        }
      } else if (chosen) {
        result.notes.push_back(fmt::format("camera \"{}\" is orthographic or degenerate: not used",
                                           chosen->mName.C_Str()));
      }
    }
    if (options.lights) {
      const GltfLights lights = LightsFromGltf(file, options.transform);
      for (const PointLight& light : lights.point) scene.point_lights.push_back(light);
      for (const SpotLight& light : lights.spot) scene.spot_lights.push_back(light);
      for (const DirectionalLight& light : lights.directional)
        scene.directional_lights.push_back(light);
      result.lights_added =
          static_cast<int>(lights.point.size() + lights.spot.size() + lights.directional.size());
      if (lights.other_skipped > 0)
        result.notes.push_back(
            fmt::format("skipped {} lights of the file that are not glTF's punctual kinds",
                        lights.other_skipped));
    }
  });
  return result;
}

SceneDescription LoadGltfScene(const std::filesystem::path& path, const std::string& camera_name) {
  SceneDescription scene;
  scene.name = path.string();
  GltfImportOptions options;
  options.camera = options.lights = true;
  options.camera_name = camera_name;
  GltfImportResult result = ImportGltf(path, options, scene);
  scene.import_notes = std::move(result.notes);
  if (!result.camera_found) {
    // A three-quarter view from the front (glTF's +z), then moved to see the whole model.
    scene.camera = CameraDescription{};
    scene.camera.target = Vec3(0.0f);
    scene.camera.eye = Vec3(0.6f, 0.45f, 1.0f);
    FrameBounds(SceneBounds(scene), scene.image.width, scene.image.height, scene.camera);
    scene.auto_framed = true;
    scene.import_notes.push_back(result.camera_names.empty()
                                     ? "no camera in the file: framed automatically"
                                     : "the file's camera is not usable: framed automatically");
  }
  if (scene.point_lights.empty() && scene.quad_lights.empty()) {
    // A light over the camera's shoulder, as bright at the model's centre as intensity 3 at
    // distance 1.
    const CameraDescription& c = scene.camera;
    const Vec3 to_target = c.target - c.eye;
    const Bounds bounds = SceneBounds(scene);
    const float distance = Length((bounds.min + bounds.max) * 0.5f - c.eye);
    const Vec3 right = Normalize(Cross(to_target, c.up));
    const Vec3 up = Normalize(Cross(right, to_target));
    const Vec3 position = c.eye + (up * 0.4f - right * 0.3f) * distance;
    const float reach = Length((bounds.min + bounds.max) * 0.5f - position);
    scene.point_lights.push_back({position, Rgb(3.0f * reach * reach)});
    scene.import_notes.push_back("no lights in the file: a default point light near the camera");
  }
  return scene;
}

}  // namespace adaptrace
