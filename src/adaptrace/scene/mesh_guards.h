#pragma once
// The input guards: checks a mesh file passes before assimp reads it. Some give clearer
// messages for common mistakes; the format checks refuse what assimp's readers do not
// survive (crashes, hangs, huge allocations, found by fuzzing: docs/fuzzing.md). Each throws
// an InputError naming the file (mesh_file_error.h).

#include <filesystem>
#include <string>

namespace adaptrace {

// The file's extension in lower case, with its dot (".obj").
std::string LowerCaseMeshExtension(const std::filesystem::path& path);

// The file exists, is a regular readable non-empty file, and has a supported extension.
void CheckMeshFile(const std::filesystem::path& path);

// The checks of the file's own format (gltf_guards.cpp, ply_guards.cpp); none for the
// formats that need none.
void CheckMeshFormat(const std::filesystem::path& path);

// For a .gltf or .glb file: glTF 2.0 that assimp's glTF 2 importer can read safely.
void CheckGltfFile(const std::filesystem::path& path);

// For a .ply file: a header and (ASCII) list counts that assimp's PLY reader survives.
void CheckPlyFile(const std::filesystem::path& path);

}  // namespace adaptrace
