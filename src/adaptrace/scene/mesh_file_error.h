#pragma once
// How the mesh loader's parts (mesh_loader.cpp, the input guards, the flattening) report a
// problem with a mesh file: an InputError located in that file.

#include <adaptrace/util/errors.h>

#include <filesystem>
#include <string>

namespace adaptrace {

[[noreturn]] inline void FailMeshFile(const std::filesystem::path& path,
                                      const std::string& message) {
  throw InputError(SourceLocation{path.string()}, message);
}

}  // namespace adaptrace
