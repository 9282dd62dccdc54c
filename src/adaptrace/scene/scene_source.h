#pragma once
// Where the CLI gets a scene: "builtin:NAME", a path to a scene file, "-" for a scene
// file read from standard input, or a glTF file (.gltf, .glb: gltf_scene.h).

#include <adaptrace/scene/scene_description.h>

#include <string>

namespace adaptrace {

inline constexpr const char* kBuiltinPrefix = "builtin:";

// Loads a built-in scene, a scene file or a glTF scene (with its camera `camera_name`, or
// the first); throws InputError with the location of any problem.
SceneDescription LoadSceneSource(const std::string& source, const std::string& camera_name = "");

}  // namespace adaptrace
