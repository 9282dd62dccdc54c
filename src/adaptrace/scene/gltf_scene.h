#pragma once
// Whole glTF 2.0 scenes (.gltf / .glb) through assimp: meshes (one per material, with
// texture coordinates), metallic-roughness materials and their textures (gltf_materials.h),
// the node hierarchy's transforms, the cameras and KHR_lights_punctual lights.
// `adaptrace render model.gltf` renders LoadGltfScene; a JSON scene's {"type": "gltf"}
// object goes through ImportGltf.

#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <string>
#include <vector>

struct aiScene;

namespace adaptrace {

// Whether `path` names a glTF file (.gltf or .glb, any case).
bool IsGltfPath(const std::filesystem::path& path);

struct GltfImportOptions {
  Transform transform;      // applied after the file's own node transforms
  bool camera = false;      // take the file's camera (the first, or camera_name)
  std::string camera_name;  // empty: the first camera
  bool lights = false;      // take the file's lights
};

// What ImportGltf found beside the meshes.
struct GltfImportResult {
  bool camera_found = false;  // options.camera and the file has one (it is now scene.camera)
  std::vector<std::string> camera_names;
  int lights_added = 0;
  std::vector<std::string> notes;  // for SceneDescription::import_notes
};

// Appends the file's meshes, materials (named "FILE-STEM/NAME") and textures to `scene`, and
// its camera (setting scene.camera, and the image's aspect ratio when the camera has one) and
// lights when asked. Throws MeshFileError for a file assimp cannot read safely, InputError
// naming the file for a missing or corrupt texture, and for --camera NAME that is not there.
GltfImportResult ImportGltf(const std::filesystem::path& path, const GltfImportOptions& options,
                            SceneDescription& scene);

// A scene of the file alone: its camera (or framed automatically, `auto_framed`), its lights
// (or a default point light), each decision noted in import_notes.
SceneDescription LoadGltfScene(const std::filesystem::path& path,
                               const std::string& camera_name = "");

// The file's punctual lights in scene space: point lights as PointLight; spot and directional
// lights are counted (adaptrace has no such lights yet: the lead wires them here).
struct GltfLights {
  std::vector<PointLight> point;
  std::vector<SpotLight> spot;
  std::vector<DirectionalLight> directional;
  int other_skipped = 0;  // area or ambient lights (not glTF's)
};
GltfLights LightsFromGltf(const aiScene& scene, const Transform& transform);

}  // namespace adaptrace
