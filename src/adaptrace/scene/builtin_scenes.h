#pragma once
// Scenes that ship inside the program, named on the command line as builtin:NAME.

#include <adaptrace/scene/scene_description.h>

#include <string>
#include <vector>

namespace adaptrace {

struct BuiltinSceneInfo {
  std::string name;
  std::string summary;
};

std::vector<BuiltinSceneInfo> ListBuiltinScenes();
// Throws InputError listing the known names when `name` is not one of them.
SceneDescription MakeBuiltinScene(const std::string& name);

// The scene the CLI renders when given none.
inline constexpr const char* kDefaultBuiltinScene = "default";

}  // namespace adaptrace
