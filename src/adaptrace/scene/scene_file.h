#pragma once
// The JSON scene file format (docs/scene-format.md): reading with errors that point at
// file:line:column, and writing a SceneDescription back as an editable file.

#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace adaptrace {

// Reads, parses and validates a scene file. Mesh "file" paths are relative to the scene
// file's folder. Throws InputError for a missing or unreadable file (naming it) and for
// anything wrong inside it (file:line:col, e.g. `"radius" must be > 0, got -1`).
SceneDescription LoadSceneFile(const std::filesystem::path& path);

// The same for text already in memory: `file_name` is used in messages and as the scene's
// name, `base_dir` is where relative mesh paths start.
SceneDescription ParseSceneText(std::string_view text, const std::string& file_name,
                                const std::filesystem::path& base_dir);

// The scene as a pretty JSON scene file that ParseSceneText reads back equal. Meshes are
// written inline (positions, triangles, normals), transformed, since a SceneDescription
// holds them loaded. Materials with empty or repeated names are renamed so that references
// stay unambiguous. Throws std::invalid_argument if an object refers to a material index
// that does not exist.
std::string SceneToJson(const SceneDescription& scene);

}  // namespace adaptrace
