#pragma once
// Where the CLI gets a scene: "builtin:NAME" or a path to a scene file.

#include <adaptrace/scene/scene_description.h>

#include <string>

namespace adaptrace {

inline constexpr const char* kBuiltinPrefix = "builtin:";

// Loads a built-in scene or a scene file; throws InputError with the location of any problem.
SceneDescription LoadSceneSource(const std::string& source);

}  // namespace adaptrace
