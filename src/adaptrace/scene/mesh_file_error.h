#pragma once
// How the mesh loader's parts (mesh_loader.cpp, the input guards, the flattening) report a
// problem with a mesh file: an InputError located in that file, which also keeps the
// problem apart from the file name, for a caller that names the file itself (a scene file
// naming the mesh where it asks for it).

#include <adaptrace/util/errors.h>

#include <filesystem>
#include <string>

namespace adaptrace {

class MeshFileError : public InputError {
 public:
  // `line` is 1-based, 0 when the problem concerns the whole file.
  MeshFileError(const std::filesystem::path& file, int line, const std::string& problem)
      : InputError(SourceLocation{file.string(), line}, problem),
        problem_(line > 0 ? "line " + std::to_string(line) + ": " + problem : problem) {}

  // What is wrong, with the line if there is one, without the file: "line 12: ...".
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

// `error` (say, the memory budget's refusal) as a MeshFileError of `path`: its problem is
// the message without the location when that is `path`, else the whole message.
inline MeshFileError AsMeshFileError(const std::filesystem::path& path, const InputError& error) {
  const std::string message = error.what();
  const std::string prefix = FormatLocation(error.where()) + ": error: ";
  const bool located_here = error.where().file == path.string() && message.starts_with(prefix);
  return MeshFileError(path, located_here ? error.where().line : 0,
                       located_here ? message.substr(prefix.size()) : message);
}

[[noreturn]] inline void FailMeshFile(const std::filesystem::path& path, const std::string& message,
                                      int line = 0) {
  throw MeshFileError(path, line, message);
}

}  // namespace adaptrace
