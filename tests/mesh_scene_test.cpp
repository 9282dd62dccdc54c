// Mesh files as a scene file names them: the errors say where the scene asks for the mesh
// and name the mesh file once.

#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>
#include <stdlib.h>  // setenv

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

using testing::SceneError;  // reads the text as test.json

size_t Occurrences(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

std::string MeshScene(const std::string& file) {
  return R"({"objects": [{"type": "mesh", "file": ")" + file + R"("}]})";
}

TEST(MeshFileErrors, AMissingMeshIsNamedOnceWhereTheSceneAsksForIt) {
  const fs::path folder = testing::FreshFolder("mesh_scene_missing");
  const std::string message = SceneError(MeshScene("no-such-mesh.obj"), folder);
  EXPECT_EQ(message,
            "test.json:1:39: error: cannot load mesh \"no-such-mesh.obj\": mesh file does not "
            "exist");
  EXPECT_EQ(Occurrences(message, "no-such-mesh.obj"), 1u) << message;
}

TEST(MeshFileErrors, ALineInTheMeshFileIsKept) {
  const fs::path folder = testing::FreshFolder("mesh_scene_ply_line");
  // Line 8, the first vertex, ends before its list's count.
  std::ofstream(folder / "lists.ply") << "ply\nformat ascii 1.0\nelement vertex 1\n"
                                         "property float x\nproperty list uchar int i\n"
                                         "element face 0\nend_header\n0\n";
  const std::string message = SceneError(MeshScene("lists.ply"), folder);
  EXPECT_EQ(message,
            "test.json:1:39: error: cannot load mesh \"lists.ply\": line 8: is not a valid PLY "
            "file: an element \"vertex\" ends before its list");
  // Loaded on its own, the mesh file is the location.
  try {
    LoadMeshFile(folder / "lists.ply", Transform{}, 0);
    ADD_FAILURE() << "no error";
  } catch (const MeshFileError& e) {
    EXPECT_EQ(std::string(e.what()), (folder / "lists.ply").string() +
                                         ":8: error: is not a valid PLY file: an element "
                                         "\"vertex\" ends before its list");
    EXPECT_EQ(e.where().line, 8);
    EXPECT_EQ(e.problem(),
              "line 8: is not a valid PLY file: an element \"vertex\" ends before its list");
  }
}

TEST(MeshFileErrors, TheMemoryBudgetsRefusalNamesTheMeshOnce) {
  const fs::path folder = testing::FreshFolder("mesh_scene_memory");
  std::ofstream(folder / "two.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  setenv("ADAPTRACE_MEMORY_LIMIT", "100", 1);
  const std::string message = SceneError(MeshScene("two.obj"), folder);
  unsetenv("ADAPTRACE_MEMORY_LIMIT");
  EXPECT_EQ(message.rfind("test.json:1:39: error: cannot load mesh \"two.obj\": not enough "
                          "memory: this needs about",
                          0),
            0u)
      << message;
  EXPECT_EQ(Occurrences(message, "two.obj"), 1u) << message;
}

TEST(MeshFileErrors, TheCliSaysThePathOnce) {
  const fs::path folder = testing::FreshFolder("mesh_scene_cli");
  std::ofstream(folder / "scene.json") << MeshScene("broken.glb");
  std::ofstream(folder / "broken.glb") << "glTF but not really";
  const testing::CliRun run =
      testing::RunCli("render -q -o '' '" + (folder / "scene.json").string() + "'", folder);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(Occurrences(run.err, "broken.glb"), 1u) << run.err;
  EXPECT_NE(run.err.find("cannot load mesh \"broken.glb\": "), std::string::npos) << run.err;
}

}  // namespace
}  // namespace adaptrace
