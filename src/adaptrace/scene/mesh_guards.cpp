#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_guards.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <system_error>

namespace adaptrace {

std::string LowerCaseMeshExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// Clear messages for the common mistakes before assimp turns them into vaguer ones.
void CheckMeshFile(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) FailMeshFile(path, "mesh file does not exist");
  if (std::filesystem::is_directory(status)) FailMeshFile(path, "is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) FailMeshFile(path, "is not a regular file");

  const std::string extension = LowerCaseMeshExtension(path);
  constexpr std::array<std::string_view, 6> kSupported = {".obj", ".ply", ".gltf",
                                                          ".glb", ".stl", ".dae"};
  if (std::find(kSupported.begin(), kSupported.end(), extension) == kSupported.end()) {
    FailMeshFile(path, fmt::format("unsupported mesh format \"{}\" (expected .obj, .ply, .gltf, "
                                   ".glb, .stl or .dae)",
                                   path.extension().string()));
  }

  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    FailMeshFile(path, fmt::format("cannot read mesh file: {}", std::strerror(errno)));
  }
  std::fclose(file);
  if (std::filesystem::file_size(path, error) == 0) {
    FailMeshFile(path, "mesh file is empty (contains no triangles)");
  }
}

void CheckMeshFormat(const std::filesystem::path& path) {
  const std::string extension = LowerCaseMeshExtension(path);
  if (extension == ".gltf" || extension == ".glb") CheckGltfFile(path);
  if (extension == ".ply") CheckPlyFile(path);
}

}  // namespace adaptrace
