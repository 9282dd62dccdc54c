#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/scene_source.h>

namespace adaptrace {

SceneDescription LoadSceneSource(const std::string& source) {
  if (source.rfind(kBuiltinPrefix, 0) == 0)
    return MakeBuiltinScene(source.substr(std::string(kBuiltinPrefix).size()));
  return LoadSceneFile(source);
}

}  // namespace adaptrace
