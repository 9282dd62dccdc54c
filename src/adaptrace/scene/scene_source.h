#pragma once
// Where the CLI gets a scene: "builtin:NAME", a path to a scene file, or "-" for a scene
// file read from standard input.

#include <adaptrace/scene/scene_description.h>

#include <string>

namespace adaptrace {

inline constexpr const char* kBuiltinPrefix = "builtin:";

// Loads a built-in scene or a scene file; throws InputError with the location of any problem.
SceneDescription LoadSceneSource(const std::string& source);

}  // namespace adaptrace
