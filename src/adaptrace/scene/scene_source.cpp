#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/gltf_scene.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/errors.h>

namespace adaptrace {

SceneDescription LoadSceneSource(const std::string& source, const std::string& camera_name) {
  if (source.rfind(kBuiltinPrefix, 0) == 0) {
    if (!camera_name.empty())
      throw InputError("--camera " + camera_name + ": only a glTF scene (.gltf, .glb) has cameras");
    return MakeBuiltinScene(source.substr(std::string(kBuiltinPrefix).size()));
  }
  if (IsGltfPath(source)) return LoadGltfScene(source, camera_name);
  if (!camera_name.empty())
    throw InputError("--camera " + camera_name + ": only a glTF scene (.gltf, .glb) has cameras");
  return LoadSceneFile(source);
}

}  // namespace adaptrace
