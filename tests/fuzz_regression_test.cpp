// Every input the fuzzers (fuzz/, docs/fuzzing.md) found a bug with, replayed through the same
// entry point the fuzzer used (fuzz/fuzz_targets.h): each must now end in a clean InputError
// or success, never a crash, a sanitizer report or another exception type.
//
// tests/data/fuzz/<target>/<name> is an input of the fuzzer <target> (fuzz_scene,
// fuzz_mesh_obj, fuzz_mesh_ply, fuzz_mesh_gltf, fuzz_mesh_glb); dropping a file there adds a
// case. Inputs named *assimp-leak* make libassimp itself leak (a known external bug, see
// docs/fuzzing.md): under AddressSanitizer their load runs with leak detection off.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "../fuzz/fuzz_targets.h"
#include "test_support.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#define ADAPTRACE_HAVE_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/lsan_interface.h>
#define ADAPTRACE_HAVE_LSAN 1
#endif
#endif

namespace adaptrace::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzData = fs::path(ADAPTRACE_TEST_DATA) / "fuzz";

const auto& ReadBytes = testing::ReadText;

// Allocations made while one lives are not reported as leaks (no-op without LSan).
class LeakCheckPause {
 public:
  LeakCheckPause() {
#ifdef ADAPTRACE_HAVE_LSAN
    __lsan_disable();
#endif
  }
  ~LeakCheckPause() {
#ifdef ADAPTRACE_HAVE_LSAN
    __lsan_enable();
#endif
  }
};

// Runs `input` through its fuzzer's entry point; returns the InputError message ("" if the
// input was accepted). Any other exception fails the test.
std::string Replay(const fs::path& input) {
  const std::string target = input.parent_path().filename().string();
  const std::string bytes = ReadBytes(input);
  const bool known_assimp_leak = input.filename().string().find("assimp-leak") != std::string::npos;
  std::string rejection;
  try {
    if (target == "fuzz_scene") {
      const ScratchFolder folder("adaptrace-fuzz-regression");
      PrepareSceneFolder(folder.path());
      FuzzScene(bytes, folder.path(), &rejection);
    } else if (target.starts_with("fuzz_mesh_")) {
      const ScratchFolder folder("adaptrace-fuzz-regression");
      const fs::path file = folder.path() / ("fuzz." + target.substr(10));
      std::optional<LeakCheckPause> pause;
      if (known_assimp_leak) pause.emplace();
      FuzzMesh(bytes, file, &rejection);
    } else {
      ADD_FAILURE() << "no fuzzer named " << target << " (folder of " << input << ")";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << input << ": " << typeid(e).name() << " escaped: " << e.what();
  }
  return rejection;
}

std::vector<fs::path> SavedInputs() {
  std::vector<fs::path> inputs;
  std::error_code error;
  for (const auto& entry : fs::recursive_directory_iterator(kFuzzData, error)) {
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  }
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

class FuzzRegression : public ::testing::TestWithParam<fs::path> {};

TEST_P(FuzzRegression, EndsInInputErrorOrSuccess) {
  const std::string rejection = Replay(GetParam());
  // Rejections name the file or the position they are about, never just "error".
  if (!rejection.empty()) {
    EXPECT_NE(rejection.find("error: "), std::string::npos) << rejection;
  }
}

INSTANTIATE_TEST_SUITE_P(SavedInputs, FuzzRegression, ::testing::ValuesIn(SavedInputs()),
                         [](const ::testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.parent_path().filename().string() + "_" +
                                              info.param.stem().string();
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(FuzzFinding, InputsAreThere) { EXPECT_GE(SavedInputs().size(), 14u) << kFuzzData; }

// The findings one by one, with the message each now ends in.

std::string ReplayFile(const std::string& target, const std::string& name) {
  return Replay(kFuzzData / target / name);
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FuzzFinding, PlyFaceWithoutVerticesIsRefusedBeforeTriangulation) {
  // A binary PLY whose face list is cut short: assimp made a face with no indices, typed the
  // mesh a polygon mesh, and Triangulate's assertion aborted the program.
  const std::string message = ReplayFile("fuzz_mesh_ply", "face-without-vertices.ply");
  EXPECT_TRUE(Contains(message, "face 0 of a mesh has no vertices")) << message;
}

TEST(FuzzFinding, PlyHeaderWithoutEndIsRefusedInsteadOfHanging) {
  // assimp's PLY header parser loops forever at the end of a file without end_header.
  const std::string message = ReplayFile("fuzz_mesh_ply", "no-end-header.ply");
  EXPECT_TRUE(Contains(message, "its header has no end_header")) << message;
}

TEST(FuzzFinding, PlyElementCountBeyondTheFileIsRefused) {
  // assimp read 4294967295 faces from a file of 252 bytes, one empty read at a time.
  const std::string message = ReplayFile("fuzz_mesh_ply", "face-count-beyond-file.ply");
  EXPECT_TRUE(Contains(message, "4294967295 \"face\" elements cannot fit in its 252 bytes"))
      << message;
}

TEST(FuzzFinding, PlyElementCountPastTwoToThe64IsRefused) {
  // "element face 6888...880" (30 digits): past uint64, so the guard let it through and
  // assimp read a wrapped count of faces for ever, one empty read at a time.
  const std::string message = ReplayFile("fuzz_mesh_ply", "face-count-past-2-to-the-64.ply");
  EXPECT_TRUE(Contains(message, "\"face\" elements cannot fit in its 530 bytes")) << message;
}

TEST(FuzzFinding, PlyNegativeListCountIsRefused) {
  // A vertex line ending "999...9-0.00": assimp read the list count -0 as 4294967295 and
  // reserved 32 GiB for it (fatal under AddressSanitizer, std::bad_alloc otherwise).
  // Its first vertex line already ends before the list (the rule of the test below).
  const std::string message = ReplayFile("fuzz_mesh_ply", "list-in-vertex-element-huge-count.ply");
  EXPECT_TRUE(Contains(message,
                       ".ply:14: error: is not a valid PLY file: an element \"vertex\" "
                       "ends before its list"))
      << message;
}

TEST(FuzzFinding, PlyLineEndingBeforeItsListIsRefused) {
  // Vertex lines without the list's count: assimp read on into later lines, took a
  // 90-digit number there for a count and reserved 15 GB (found by CI's 12 s run).
  const std::string message = ReplayFile("fuzz_mesh_ply", "list-count-on-next-line.ply");
  EXPECT_TRUE(Contains(message,
                       ".ply:13: error: is not a valid PLY file: an element \"vertex\" "
                       "ends before its list"))
      << message;
}

TEST(FuzzFinding, GltfSkinWithoutInverseBindMatricesIsRefused) {
  // glTF allows a skin to leave out its inverse bind matrices; assimp then read through a
  // null pointer (found by CI's 12 s run of fuzz_mesh_gltf).
  const std::string message =
      ReplayFile("fuzz_mesh_gltf", "skin-without-inverse-bind-matrices.gltf");
  EXPECT_TRUE(Contains(message, "skin 0 has no \"inverseBindMatrices\"")) << message;
}

TEST(FuzzFinding, GltfTextureTransformOfStringsIsRefused) {
  // A KHR_texture_transform "offset" holding a string: assimp read it as a number unchecked
  // and rapidjson's assertion aborted the program (found by CI's 12 s run of fuzz_mesh_gltf).
  const std::string message =
      ReplayFile("fuzz_mesh_gltf", "texture-transform-offset-not-a-number.gltf");
  EXPECT_TRUE(
      Contains(message, "a KHR_texture_transform \"offset\" must be an array of two numbers"))
      << message;
}

TEST(FuzzFinding, PlyElementDeclaredTwiceIsRefused) {
  // assimp sized the vertex array by one "element vertex" line and filled it by the other:
  // a heap buffer overflow (found by replaying the fuzzer's corpus under valgrind).
  const std::string message = ReplayFile("fuzz_mesh_ply", "vertex-element-twice.ply");
  EXPECT_TRUE(Contains(message, "element \"vertex\" is declared twice")) << message;
}

TEST(FuzzFinding, GltfOneIsRefusedBeforeAssimpReadsIt) {
  // assimp's glTF 1.0 importer leaked everything it had read from a broken file.
  std::string message = ReplayFile("fuzz_mesh_gltf", "gltf1-missing-buffer.gltf");
  EXPECT_TRUE(Contains(message, "glTF version 1.0 is not supported (only glTF 2.0)")) << message;
  message = ReplayFile("fuzz_mesh_glb", "glb-version-1.glb");
  EXPECT_TRUE(Contains(message, "binary glTF version 1 is not supported")) << message;
}

TEST(FuzzFinding, GltfStripsAndFansTooShortAreRefused) {
  // assimp computed count - 2 faces unsigned: 2^32 faces (an allocation of 64 GB) for a strip
  // without positions, and a write past an empty face array for a fan of two vertices.
  std::string message = ReplayFile("fuzz_mesh_gltf", "strip-without-positions.gltf");
  EXPECT_TRUE(Contains(message, "has 0 vertices, too few for its mode 5")) << message;
  message = ReplayFile("fuzz_mesh_glb", "fan-of-two-vertices.glb");
  EXPECT_TRUE(Contains(message, "has 2 vertices, too few for its mode 6")) << message;
}

TEST(FuzzFinding, GltfLineLoopIndexOutOfRangeIsRefused) {
  // assimp dropped the loop's first segment (index out of range), then closed the loop
  // through it: a null pointer dereference.
  std::string message = ReplayFile("fuzz_mesh_glb", "line-loop-index-out-of-range.glb");
  EXPECT_TRUE(Contains(message, "refers to vertex 2147483648, but it has only 24 vertices"))
      << message;
  message = ReplayFile("fuzz_mesh_gltf", "line-loop-unreadable-indices.gltf");
  EXPECT_TRUE(Contains(message, "is an indexed line loop whose indices cannot be read")) << message;
}

TEST(FuzzFinding, GltfAccessorPastItsBufferViewIsRefused) {
  // assimp checked the buffer view but not the accessor's byteOffset: a heap read past the
  // end of the buffer.
  const std::string message = ReplayFile("fuzz_mesh_glb", "accessor-past-buffer-view.glb");
  EXPECT_TRUE(Contains(message, "accessor 2 needs 289 bytes of its buffer view, which has 288"))
      << message;
}

TEST(FuzzFinding, ValidStripsFansAndLoopsStillLoad) {
  // The checks above read the index data of fans and loops; valid ones pass them.
  const fs::path models = "/usr/share/assimp/models/glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode";
  if (!fs::is_directory(models)) GTEST_SKIP() << models << " is missing (assimp-testmodels)";
  for (const char* fan_or_strip : {"Mesh_PrimitiveMode_04.gltf", "Mesh_PrimitiveMode_05.gltf",
                                   "Mesh_PrimitiveMode_11.gltf", "Mesh_PrimitiveMode_12.gltf"}) {
    EXPECT_FALSE(LoadMeshFile(models / fan_or_strip, Transform{}, 0).triangles.empty())
        << fan_or_strip;
  }
  for (const char* lines : {"Mesh_PrimitiveMode_02.gltf", "Mesh_PrimitiveMode_03.gltf",
                            "Mesh_PrimitiveMode_09.gltf", "Mesh_PrimitiveMode_10.gltf"}) {
    try {
      LoadMeshFile(models / lines, Transform{}, 0);
      ADD_FAILURE() << lines << " has no triangles but loaded";
    } catch (const InputError& e) {
      EXPECT_TRUE(Contains(e.what(), "contains no triangles")) << e.what();
    }
  }
}

TEST(FuzzFinding, AssimpLeaksEndInAnInputError) {
  // Known leaks inside libassimp (docs/fuzzing.md): nothing to fix on our side, but the
  // load must still fail cleanly.
  EXPECT_TRUE(
      Contains(ReplayFile("fuzz_mesh_ply", "bad-number-assimp-leak.ply"), "as a real number"));
  EXPECT_TRUE(Contains(ReplayFile("fuzz_mesh_gltf", "skin-accessor-size-assimp-leak.gltf"),
                       "elemSize 16 > targetElemSize 12"));
}

}  // namespace
}  // namespace adaptrace::fuzz
