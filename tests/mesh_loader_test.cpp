#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

// Debian's assimp-testmodels package.
const fs::path kModels = "/usr/share/assimp/models";

#define SKIP_WITHOUT_TEST_MODELS()                                          \
  do {                                                                      \
    if (!fs::is_directory(kModels)) {                                       \
      GTEST_SKIP() << kModels << " is missing (install assimp-testmodels)"; \
    }                                                                       \
  } while (0)

using testing::ScratchDir;

// The message of the InputError LoadMeshFile throws, or a failure when it throws none.
std::string LoadError(const fs::path& path, const Transform& transform = {}) {
  try {
    LoadMeshFile(path, transform, 0);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

void ExpectNear(const Vec3& actual, const Vec3& expected, float tolerance = 1e-5f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

void ExpectWellFormed(const TriangleMesh& mesh) {
  for (const auto& triangle : mesh.triangles) {
    for (uint32_t index : triangle) ASSERT_LT(index, mesh.positions.size());
  }
  for (const Vec3& p : mesh.positions) ASSERT_TRUE(IsFinite(p));
  if (!mesh.normals.empty()) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const Vec3& n : mesh.normals) ASSERT_NEAR(Length(n), 1.0f, 1e-5f);
  }
}

void ExpectBounds(const TriangleMesh& mesh, const Vec3& low, const Vec3& high) {
  Vec3 min = mesh.positions.at(0), max = mesh.positions.at(0);
  for (const Vec3& p : mesh.positions) min = Min(min, p), max = Max(max, p);
  ExpectNear(min, low);
  ExpectNear(max, high);
}

// One triangle (0,0,0) (1,0,0) (0,1,0), counter-clockwise seen from +z, with normal +z.
const char* const kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";

// Counts below were taken from the files themselves (vertex/face lines, PLY headers, glTF
// accessors), not from assimp.

TEST(MeshLoader, ObjCubeOfQuads) {
  SKIP_WITHOUT_TEST_MODELS();
  const fs::path path = kModels / "OBJ/box.obj";  // 8 "v", 6 quad "f"
  const TriangleMesh mesh = LoadMeshFile(path, Transform{}, 3);
  EXPECT_EQ(mesh.positions.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_EQ(mesh.material, 3);
  EXPECT_EQ(mesh.source, path.string());
  ExpectWellFormed(mesh);
  ExpectBounds(mesh, Vec3(-0.5f), Vec3(0.5f));
}

TEST(MeshLoader, ObjWithNormals) {
  SKIP_WITHOUT_TEST_MODELS();
  // 3732 triangular faces over 2117 distinct (position, normal) pairs.
  const TriangleMesh mesh = LoadMeshFile(kModels / "OBJ/WusonOBJ.obj", Transform{}, 0);
  EXPECT_EQ(mesh.positions.size(), 2117u);
  EXPECT_EQ(mesh.triangles.size(), 3732u);
  EXPECT_EQ(mesh.normals.size(), 2117u);
  ExpectWellFormed(mesh);
}

TEST(MeshLoader, PlyAsciiAndBinary) {
  SKIP_WITHOUT_TEST_MODELS();
  // cube.ply: 8 vertices, 6 quads; cube_binary.ply: 8 vertices, 12 triangles; both unit cubes.
  for (const char* name : {"PLY/cube.ply", "PLY/cube_binary.ply"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = LoadMeshFile(kModels / name, Transform{}, 0);
    EXPECT_EQ(mesh.positions.size(), 8u);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    ExpectWellFormed(mesh);
    ExpectBounds(mesh, Vec3(0.0f), Vec3(1.0f));
  }
}

TEST(MeshLoader, GltfAndGlb) {
  SKIP_WITHOUT_TEST_MODELS();
  // 24 positions with normals, 36 indices; the node's matrix turns the cube about x.
  for (const char* name :
       {"glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
        "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = LoadMeshFile(kModels / name, Transform{}, 0);
    EXPECT_EQ(mesh.positions.size(), 24u);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    EXPECT_EQ(mesh.normals.size(), 24u);
    ExpectWellFormed(mesh);
    ExpectBounds(mesh, Vec3(-0.5f), Vec3(0.5f));
  }
}

TEST(MeshLoader, GlbNodeInstancesAreAllFlattened) {
  SKIP_WITHOUT_TEST_MODELS();
  // 29 meshes placed by 67 nodes; their index accessors add up to 121496 triangles.
  const TriangleMesh mesh = LoadMeshFile(
      kModels / "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", Transform{}, 0);
  EXPECT_EQ(mesh.triangles.size(), 121496u);
  ExpectWellFormed(mesh);
}

TEST(MeshLoader, AppliesNodeTransformsThenTheUserTransform) {
  ScratchDir dir;
  // Triangle (0,0,0) (1,0,0) (0,1,0) with normals +z, under a node translated by (10,0,0)
  // whose child scales by 2.
  std::string bin;
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  bin.append(reinterpret_cast<const char*>(data), sizeof(data));
  dir.Write("triangle.bin", bin);
  const fs::path gltf = dir.Write("triangle.gltf", R"({
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"translation": [10, 0, 0], "children": [1]}, {"scale": [2, 2, 2], "mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
    "buffers": [{"uri": "triangle.bin", "byteLength": 72}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 72}],
    "accessors": [
      {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3",
       "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3",
       "min": [0, 0, 1], "max": [0, 0, 1]}]
  })");

  const TriangleMesh in_file_space = LoadMeshFile(gltf, Transform{}, 0);
  ASSERT_EQ(in_file_space.positions.size(), 3u);
  ASSERT_EQ(in_file_space.triangles.size(), 1u);
  const auto& [a, b, c] = in_file_space.triangles[0];
  ExpectNear(in_file_space.positions[a], Vec3(10, 0, 0));
  ExpectNear(in_file_space.positions[b], Vec3(12, 0, 0));
  ExpectNear(in_file_space.positions[c], Vec3(10, 2, 0));

  Transform transform;
  transform.rotate_degrees = Vec3(90, 0, 0);  // (x, y, z) -> (x, -z, y)
  transform.translate = Vec3(0, 0, 5);
  const TriangleMesh placed = LoadMeshFile(gltf, transform, 0);
  ASSERT_EQ(placed.positions.size(), 3u);
  for (size_t v = 0; v < 3; ++v) {
    ExpectNear(placed.positions[v], transform.ApplyToPoint(in_file_space.positions[v]), 1e-4f);
    ExpectNear(placed.normals[v], Vec3(0, -1, 0));
  }
  ExpectNear(placed.positions[c], Vec3(10, 0, 7), 1e-4f);
}

TEST(MeshLoader, NormalsUseTheInverseTranspose) {
  ScratchDir dir;
  // Triangle in the plane x + y = 1 with its normal; scaling x by 2 gives the plane
  // x / 2 + y = 1, whose normal is (1, 2, 0) / sqrt(5).
  const fs::path obj =
      dir.Write("slanted.obj", "v 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 1 0\nf 1//1 2//1 3//1\n");
  Transform stretch;
  stretch.scale = Vec3(2, 1, 1);
  const TriangleMesh mesh = LoadMeshFile(obj, stretch, 0);
  ASSERT_EQ(mesh.normals.size(), 3u);
  for (const Vec3& n : mesh.normals) ExpectNear(n, Normalize(Vec3(1, 2, 0)));
}

TEST(MeshLoader, MirroringKeepsWindingAndNormalsOnTheSameSide) {
  ScratchDir dir;
  const fs::path obj = dir.Write("triangle.obj", kTriangleObj);
  for (const Vec3 scale : {Vec3(1, 1, 1), Vec3(-1, 1, 1), Vec3(1, -2, 3), Vec3(-1, -1, -1)}) {
    SCOPED_TRACE(::testing::Message() << "scale " << scale.x << " " << scale.y << " " << scale.z);
    Transform transform;
    transform.scale = scale;
    const TriangleMesh mesh = LoadMeshFile(obj, transform, 0);
    ASSERT_EQ(mesh.triangles.size(), 1u);
    const auto& [a, b, c] = mesh.triangles[0];
    const Vec3 geometric =
        Cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    for (const Vec3& n : mesh.normals) {
      ExpectNear(n, Vec3(0, 0, scale.z > 0 ? 1.0f : -1.0f));
      EXPECT_GT(Dot(geometric, n), 0.0f);
    }
  }
}

TEST(MeshLoader, ZeroNormalsFallBackToTheFaceNormal) {
  ScratchDir dir;
  const fs::path obj =
      dir.Write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n");
  const TriangleMesh mesh = LoadMeshFile(obj, Transform{}, 0);
  ASSERT_EQ(mesh.normals.size(), 3u);
  for (const Vec3& n : mesh.normals) ExpectNear(n, Vec3(0, 0, 1));
}

TEST(MeshLoader, BadNormalsInAFileAreRepaired) {
  SKIP_WITHOUT_TEST_MODELS();
  const TriangleMesh mesh =
      LoadMeshFile(kModels / "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", Transform{}, 0);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  ExpectWellFormed(mesh);
}

TEST(MeshLoader, NonFiniteAfterTheTransformIsAnError) {
  ScratchDir dir;
  const fs::path obj = dir.Write("triangle.obj", kTriangleObj);
  Transform huge;
  huge.scale = Vec3(1e30f);
  const fs::path big = dir.Write("big.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string message = LoadError(big, huge);
  EXPECT_NE(message.find(big.string()), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
  EXPECT_NE(message.find("after the transform"), std::string::npos) << message;
  EXPECT_NO_THROW(LoadMeshFile(obj, huge, 0));
}

struct MalformedCase {
  const char* file;      // under kModels
  const char* expected;  // in the message besides the path
};

class MalformedModel : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedModel, GivesAnInputErrorNamingTheFile) {
  SKIP_WITHOUT_TEST_MODELS();
  const fs::path path = kModels / GetParam().file;
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::string message = LoadError(path);
  EXPECT_EQ(message.rfind(path.string() + ": error: ", 0), 0u) << message;
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, MalformedModel,
    ::testing::Values(
        MalformedCase{"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "out-of-range"},
        MalformedCase{"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", "has no faces"},
        MalformedCase{"glTF2/IncorrectVertexArrays/Cube.gltf", "were dropped"},
        MalformedCase{"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "non-finite"},
        MalformedCase{"glTF2/wrongTypes/badArray.gltf", "not of type"},
        MalformedCase{"glTF2/wrongTypes/badExtension.gltf", "not of type"},
        MalformedCase{"glTF2/wrongTypes/badNumber.gltf", "not of type"},
        MalformedCase{"glTF2/wrongTypes/badObject.gltf", "not of type"},
        MalformedCase{"glTF2/wrongTypes/badString.gltf", "not of type"},
        MalformedCase{"glTF2/wrongTypes/badUint.gltf", "not of type"},
        MalformedCase{"glTF2/SchemaFailures/sceneWrongType.gltf", "not of type"},
        MalformedCase{"glTF2/MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
        MalformedCase{"glTF2/RecursiveNodes/RecursiveNodes.gltf", "recursive"},
        MalformedCase{"glTF2/TestNoRootNode/NoScene.gltf", "No scene"},
        MalformedCase{"glTF2/TestNoRootNode/SceneWithoutNodes.gltf", "contains no triangles"},
        MalformedCase{"glTF2/issue_3269/texcoord_crash.gltf", "TEXCOORD_1"},
        MalformedCase{"invalid/malformed.obj", "Invalid face index"},
        MalformedCase{"invalid/empty.obj", "contains no triangles"},
        MalformedCase{"invalid/empty.ply", "contains no triangles"},
        MalformedCase{"OBJ/box_UTF16BE.obj", "contains no triangles"},
        MalformedCase{"OBJ/point_cloud.obj", "contains no triangles"},
        MalformedCase{"OBJ/testpoints.obj", "contains no triangles"},
        MalformedCase{"OBJ/testline.obj", "contains no triangles"},
        MalformedCase{"PLY/points.ply", "contains no triangles"}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) {
      std::string name = info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(MeshLoader, MissingFile) {
  ScratchDir dir;
  const fs::path path = dir.path() / "nowhere.obj";
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
}

TEST(MeshLoader, DirectoryIsNotAMesh) {
  ScratchDir dir;
  const fs::path path = dir.path() / "folder.obj";
  fs::create_directory(path);
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("directory"), std::string::npos) << message;
}

TEST(MeshLoader, UnsupportedExtension) {
  ScratchDir dir;
  const fs::path path = dir.Write("triangle.3ds", kTriangleObj);
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("unsupported mesh format \".3ds\" (expected .obj, .ply, .gltf, .glb, "
                         ".stl or .dae)"),
            std::string::npos)
      << message;
  // Extensions are matched without regard to case.
  EXPECT_EQ(LoadMeshFile(dir.Write("TRIANGLE.OBJ", kTriangleObj), Transform{}, 0).triangles.size(),
            1u);
}

TEST(MeshLoader, FilesWithoutTriangles) {
  ScratchDir dir;
  for (const auto& [name, contents] : std::vector<std::pair<std::string, std::string>>{
           {"empty.obj", ""},
           {"comments.obj", "# nothing but a comment, long enough for assimp to parse\n"},
           {"vertices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\n"},
           {"lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"}}) {
    SCOPED_TRACE(name);
    const fs::path path = dir.Write(name, contents);
    const std::string message = LoadError(path);
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("contains no triangles"), std::string::npos) << message;
  }
}

TEST(MeshLoader, MixedPrimitivesKeepOnlyTriangles) {
  ScratchDir dir;
  const fs::path path =
      dir.Write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 6 6\nf 1 2 3\nl 4 5\np 4\n");
  const TriangleMesh mesh = LoadMeshFile(path, Transform{}, 0);
  EXPECT_EQ(mesh.triangles.size(), 1u);
  ExpectWellFormed(mesh);
  ExpectBounds(mesh, Vec3(0, 0, 0), Vec3(1, 1, 0));
}

// ---- STL and Collada ---------------------------------------------------------------------

TEST(MeshLoader, StlBinaryAndAscii) {
  SKIP_WITHOUT_TEST_MODELS();
  // The same spider twice: 1368 facets in the binary header's count and as "facet" lines.
  const TriangleMesh binary = LoadMeshFile(kModels / "STL/Spider_binary.stl", Transform{}, 0);
  const TriangleMesh ascii = LoadMeshFile(kModels / "STL/Spider_ascii.stl", Transform{}, 0);
  for (const TriangleMesh* mesh : {&binary, &ascii}) {
    EXPECT_EQ(mesh->triangles.size(), 1368u);
    EXPECT_FALSE(mesh->normals.empty());  // STL's facet normals
    ExpectWellFormed(*mesh);
  }
  Vec3 low = binary.positions[0], high = low;
  for (const Vec3& p : binary.positions) low = Min(low, p), high = Max(high, p);
  ExpectBounds(ascii, low, high);
  // Upper-case extension, 2000 facets; two solids in one file.
  EXPECT_EQ(LoadMeshFile(kModels / "STL/3DSMaxExport.STL", Transform{}, 0).triangles.size(), 2000u);
  EXPECT_EQ(
      LoadMeshFile(kModels / "STL/triangle_with_two_solids.stl", Transform{}, 0).triangles.size(),
      2u);
}

TEST(MeshLoader, ColladaTrianglesAndPolygons) {
  SKIP_WITHOUT_TEST_MODELS();
  // <triangles count="12">; duck.dae: a <polylist> of 2144 polygons whose <vcount>s add
  // up to 4212 triangles.
  const TriangleMesh cube = LoadMeshFile(kModels / "Collada/cube_triangulate.dae", Transform{}, 0);
  EXPECT_EQ(cube.triangles.size(), 12u);
  ExpectWellFormed(cube);
  const TriangleMesh duck = LoadMeshFile(kModels / "Collada/duck.dae", Transform{}, 0);
  EXPECT_EQ(duck.triangles.size(), 4212u);
  ExpectWellFormed(duck);
  EXPECT_EQ(LoadMeshFile(kModels / "Collada/sphere.dae", Transform{}, 0).triangles.size(), 760u);
}

// The first `bytes` bytes of a model, as a file of the same extension.
fs::path Truncated(const ScratchDir& dir, const fs::path& model, size_t bytes) {
  std::ifstream in(model, std::ios::binary);
  std::string contents(bytes, '\0');
  in.read(contents.data(), static_cast<std::streamsize>(bytes));
  contents.resize(static_cast<size_t>(in.gcount()));
  return dir.Write("cut-" + std::to_string(bytes) + model.extension().string(), contents);
}

TEST(MeshLoader, TruncatedStlAndColladaAreErrorsNamingTheFile) {
  SKIP_WITHOUT_TEST_MODELS();
  ScratchDir dir;
  const struct {
    const char* model;
    size_t bytes;
  } cuts[] = {
      {"STL/Spider_binary.stl", 84 + 50 * 100 + 17},  // mid-facet
      {"STL/Spider_binary.stl", 60},                  // inside the header
      {"STL/Spider_ascii.stl", 5000},
      {"STL/Spider_ascii.stl", 3},
      {"Collada/duck.dae", 100000},
      {"Collada/cube_triangulate.dae", 2000},
      {"Collada/cube_triangulate.dae", 20},
  };
  for (const auto& cut : cuts) {
    const fs::path path = Truncated(dir, kModels / cut.model, cut.bytes);
    const std::string message = LoadError(path);
    EXPECT_EQ(message.rfind(path.string() + ": error: ", 0), 0u) << cut.model << " " << message;
    // Named once: assimp's own mention of the path is taken out.
    EXPECT_EQ(message.find(path.string(), 1), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace adaptrace
