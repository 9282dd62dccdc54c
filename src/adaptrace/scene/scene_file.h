#pragma once
// The JSON scene file format (docs/scene-format.md): reading with errors that point at
// file:line:column, and writing a SceneDescription back as an editable file.

#include <adaptrace/scene/scene_description.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace adaptrace {

// Reads, parses and validates a scene file; "-" reads standard input (named "<stdin>" in
// messages, meshes relative to the current folder). Mesh "file" paths are relative to the
// scene file's folder. Throws InputError for a missing, unreadable or too large file (naming
// it, see MaxSceneTextBytes) and for anything wrong inside it (file:line:col, e.g.
// `"radius" must be > 0, got -1`).
SceneDescription LoadSceneFile(const std::filesystem::path& path);

inline constexpr std::string_view kStdinName = "<stdin>";
// Parsing keeps every JSON value with its position: about this many bytes of memory per
// byte of text at worst (a 2-byte number "0," becomes a 56-byte value in a vector that may
// have doubled).
inline constexpr uint64_t kParseBytesPerTextByte = 64;
// Above any memory budget: line and column numbers are ints.
inline constexpr uint64_t kMaxSceneFileBytes = uint64_t{1} << 30;
// Below any memory budget: a small scene is always read (the budget is for what follows).
inline constexpr uint64_t kMinSceneFileBytes = uint64_t{1} << 20;
// The longest scene text LoadSceneFile reads when `available_memory` bytes are free:
// available_memory / kParseBytesPerTextByte, within [kMinSceneFileBytes, kMaxSceneFileBytes].
uint64_t MaxSceneTextBytes(uint64_t available_memory);

// The text of a scene file ("-": standard input), at most `max_bytes` of it: a regular file
// over the limit is refused before it is read, anything else (a device, a FIFO, standard
// input) once the limit is passed, in either case naming the file and how far it got.
// `available_memory` is only quoted in that message.
std::string ReadSceneText(const std::filesystem::path& path, uint64_t max_bytes,
                          uint64_t available_memory);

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
