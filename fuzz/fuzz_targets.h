#pragma once
// What each libFuzzer target does with one input, shared by the fuzzers (fuzz/*_fuzzer.cpp)
// and the regression test (tests/fuzz_regression_test.cpp), so that a saved crash input is
// replayed through exactly the code that found it.
//
// The contract under test: on any input the entry points either succeed with a result that
// keeps their documented guarantees or throw adaptrace::InputError. Everything else, a crash,
// a sanitizer report, a leak, a hang or another exception type escaping, is a bug. The
// functions below let InputError stop at their boundary and report a broken guarantee by
// throwing FuzzFinding, so the caller need only treat "any other exception" as a finding.

#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <stdlib.h>  // mkdtemp
#include <unistd.h>  // access

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace adaptrace::fuzz {

// A guarantee of an entry point that did not hold (not a crash, but as much a bug).
class FuzzFinding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

enum class Outcome { kAccepted, kRejected };

// The mesh the scene fuzzer's base folder holds: the documented example refers to it.
inline constexpr std::string_view kTetrahedronName = "tetrahedron.obj";
inline constexpr std::string_view kTetrahedronObj =
    "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// Where scratch folders go: /dev/shm (memory) when there is one, else the system temp
// folder. Every input is written to a file; on ext4 (/tmp here) rewriting that file flushed
// it to the disk at each close, 30% of a small input's time (docs/fuzzing.md).
inline std::filesystem::path ScratchBase() {
  std::error_code error;
  if (std::filesystem::is_directory("/dev/shm", error) && ::access("/dev/shm", W_OK) == 0) {
    return "/dev/shm";
  }
  return std::filesystem::temp_directory_path();
}

// A private folder under ScratchBase(), removed with everything in it on destruction. The
// fuzzers keep one per process for their whole run.
class ScratchFolder {
 public:
  explicit ScratchFolder(std::string_view prefix) {
    std::string pattern = (ScratchBase() / (std::string(prefix) + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
    }
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void WriteFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
}

// The folder ParseSceneText gets as base_dir: only tetrahedron.obj, so that mesh "file"
// references either load that small mesh or fail cleanly.
inline void PrepareSceneFolder(const std::filesystem::path& folder) {
  WriteFile(folder / kTetrahedronName, kTetrahedronObj);
}

// ParseSceneText on `text`; whatever it accepts must also survive SceneToJson and read back
// as the same scene (scene_file.h promises "ParseSceneText reads back equal"), compared
// through a second write since SceneDescription has no operator==.
// `rejection`, if given, receives the InputError's message.
inline Outcome FuzzScene(std::string_view text, const std::filesystem::path& base_dir,
                         std::string* rejection = nullptr) {
  SceneDescription scene;
  try {
    scene = ParseSceneText(text, "fuzz.json", base_dir);
  } catch (const InputError& e) {
    if (rejection) *rejection = e.what();
    return Outcome::kRejected;
  }
  std::string written;
  try {
    written = SceneToJson(scene);
  } catch (const std::exception& e) {
    throw FuzzFinding(
        fmt::format("SceneToJson fails on a scene ParseSceneText accepted: {}", e.what()));
  }
  SceneDescription again;
  try {
    again = ParseSceneText(written, "fuzz-written.json", base_dir);
  } catch (const InputError& e) {
    throw FuzzFinding(
        fmt::format("the written scene does not read back: {}\n{}", e.what(), written));
  }
  if (SceneToJson(again) != written) {
    throw FuzzFinding("the written scene reads back different:\n" + written);
  }
  return Outcome::kAccepted;
}

// LoadMeshFile on `bytes` written to `file` (its extension picks the format); a mesh it
// returns must be one the renderer can use: finite positions, indices in range, no normals
// or one unit normal per position.
inline Outcome FuzzMesh(std::string_view bytes, const std::filesystem::path& file,
                        std::string* rejection = nullptr) {
  WriteFile(file, bytes);
  TriangleMesh mesh;
  try {
    mesh = LoadMeshFile(file, Transform{}, 0);
  } catch (const InputError& e) {
    if (rejection) *rejection = e.what();
    return Outcome::kRejected;
  }
  if (mesh.triangles.empty()) throw FuzzFinding("LoadMeshFile returned no triangles");
  for (const Vec3& p : mesh.positions) {
    if (!IsFinite(p)) throw FuzzFinding("LoadMeshFile returned a non-finite position");
  }
  for (const auto& triangle : mesh.triangles) {
    for (uint32_t index : triangle) {
      if (index >= mesh.positions.size()) {
        throw FuzzFinding(fmt::format("triangle index {} out of range ({} positions)", index,
                                      mesh.positions.size()));
      }
    }
  }
  if (!mesh.normals.empty()) {
    if (mesh.normals.size() != mesh.positions.size()) {
      throw FuzzFinding(
          fmt::format("{} normals for {} positions", mesh.normals.size(), mesh.positions.size()));
    }
    for (const Vec3& n : mesh.normals) {
      if (!IsFinite(n) || std::abs(Length(n) - 1.0f) > 1e-3f) {
        throw FuzzFinding(fmt::format("normal ({}, {}, {}) is not a unit vector", n.x, n.y, n.z));
      }
    }
  }
  return Outcome::kAccepted;
}

}  // namespace adaptrace::fuzz
