// glTF scenes whole (scene/gltf_scene.h): cameras, node transforms, punctual lights, the
// metallic-roughness mapping, textures from the three ways a file holds them, JSON import,
// and located errors for broken files.

#include <adaptrace/render/scene.h>
#include <adaptrace/render/textures.h>
#include <adaptrace/scene/gltf_materials.h>
#include <adaptrace/scene/gltf_scene.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

const fs::path kModels = "/usr/share/assimp/models";

#define SKIP_WITHOUT_TEST_MODELS()                                          \
  do {                                                                      \
    if (!fs::is_directory(kModels)) {                                       \
      GTEST_SKIP() << kModels << " is missing (install assimp-testmodels)"; \
    }                                                                       \
  } while (0)

void ExpectNear(const Vec3& actual, const Vec3& expected, float tolerance = 1e-4f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// One triangle (0,0,0) (1,0,0) (0,1,0) facing +z with texture coordinates, under node 0
// (translated by (10, 0, 0), its child mesh node scaled by 2), plus whatever `extra_nodes`,
// `extensions` and top-level `more` add (they are spliced into the JSON as they are).
fs::path WriteScene(const ScratchDir& dir, const std::string& extra_nodes, const std::string& more,
                    const std::string& scene_nodes = "[0]") {
  std::string bin;
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1,
                        0, 0, 1, 0, 0, 1, 0, 1, 1, 1, 0, 0};  // positions, normals, uvs
  bin.append(reinterpret_cast<const char*>(data), sizeof(data));
  dir.Write("scene.bin", bin);
  return dir.Write("scene.gltf", R"({
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": )" + scene_nodes +
                                     R"(}],
    "nodes": [{"translation": [10, 0, 0], "children": [1]}, {"scale": [2, 2, 2], "mesh": 0})" +
                                     extra_nodes + R"(],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                "material": 0}]}],
    "materials": [{"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.8, 0.4, 1],
                   "metallicFactor": 1, "roughnessFactor": 0.5}}],
    "buffers": [{"uri": "scene.bin", "byteLength": 96}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96}],
    "accessors": [
      {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3",
       "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3",
       "min": [0, 0, 1], "max": [0, 0, 1]},
      {"bufferView": 0, "byteOffset": 72, "componentType": 5126, "count": 3, "type": "VEC2",
       "min": [0, 0], "max": [1, 1]}])" +
                                     more + "}");
}

// A camera 5 units along +z of its node, which is turned 90 degrees about y (so it looks
// along -x), with a 60 degree vertical field of view and aspect 2.
const std::string kCameraNode =
    R"(, {"name": "cam", "camera": 0, "translation": [0, 1, 0],
          "rotation": [0, 0.7071068, 0, 0.7071068]})";
const std::string kCamera =
    R"(, "cameras": [{"name": "cam", "type": "perspective",
                      "perspective": {"yfov": 1.0471976, "aspectRatio": 2, "znear": 0.1}}])";

TEST(GltfScene, TakesTheCameraWithItsNodeTransform) {
  ScratchDir dir;
  const fs::path file = WriteScene(dir, kCameraNode, kCamera, "[0, 2]");
  const SceneDescription scene = LoadGltfScene(file);
  EXPECT_FALSE(scene.auto_framed);
  ExpectNear(scene.camera.eye, Vec3(0, 1, 0));
  // glTF cameras look along their -z; the node's turn about y takes -z to -x.
  ExpectNear(Normalize(scene.camera.target - scene.camera.eye), Vec3(-1, 0, 0));
  ExpectNear(scene.camera.up, Vec3(0, 1, 0));
  EXPECT_NEAR(scene.camera.vertical_fov_degrees, 60.0f, 1e-3f);
  EXPECT_EQ(scene.image.width, 2 * scene.image.height);  // the camera's aspect ratio
}

TEST(GltfScene, CameraByNameAndAnUnknownName) {
  ScratchDir dir;
  const fs::path file = WriteScene(dir, kCameraNode, kCamera, "[0, 2]");
  EXPECT_FALSE(LoadGltfScene(file, "cam").auto_framed);
  const std::string message = ErrorOf([&] { LoadGltfScene(file, "other"); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("no camera named \"other\" (it has \"cam\")"), std::string::npos)
      << message;
}

TEST(GltfScene, WithoutCameraOrLightsFramesAndLightsTheModel) {
  ScratchDir dir;
  const SceneDescription scene = LoadGltfScene(WriteScene(dir, "", ""));
  EXPECT_TRUE(scene.auto_framed);
  ASSERT_EQ(scene.point_lights.size(), 1u);
  const auto noted = [&](const std::string& text) {
    for (const std::string& note : scene.import_notes)
      if (note.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(noted("no camera in the file: framed automatically"));
  EXPECT_TRUE(noted("no lights in the file: a default point light"));
  EXPECT_TRUE(noted("rough metals reflect as sharp mirrors"));  // the gold, roughness 0.5
  // The triangle (at x in [10, 12]) is in front of the camera.
  const Vec3 ahead = Normalize(scene.camera.target - scene.camera.eye);
  EXPECT_GT(Dot(Vec3(10.6f, 0.6f, 0) - scene.camera.eye, ahead), 0);
}

TEST(GltfScene, NodeTransformsPlaceMeshesAndLights) {
  ScratchDir dir;
  const std::string lights = R"(, "extensions": {"KHR_lights_punctual": {"lights": [
      {"type": "point", "color": [1, 0.5, 0.25], "intensity": 8},
      {"type": "spot", "spot": {"outerConeAngle": 0.5}},
      {"type": "directional"}, {"type": "directional"}]}},
    "extensionsUsed": ["KHR_lights_punctual"])";
  const std::string light_nodes =
      R"(, {"name": "bulb", "translation": [0, 3, 0], "children": [3]},
          {"name": "bulb inner", "translation": [1, 0, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
          {"name": "spot", "extensions": {"KHR_lights_punctual": {"light": 1}}},
          {"name": "sun", "extensions": {"KHR_lights_punctual": {"light": 2}}},
          {"name": "sun2", "extensions": {"KHR_lights_punctual": {"light": 3}}})";
  const fs::path file = WriteScene(dir, light_nodes, lights, "[0, 2, 4, 5, 6]");
  const SceneDescription scene = LoadGltfScene(file);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const TriangleMesh& mesh = scene.meshes[0];
  ASSERT_EQ(mesh.positions.size(), 3u);
  ExpectNear(mesh.positions[mesh.triangles[0][1]], Vec3(12, 0, 0));
  ASSERT_EQ(scene.point_lights.size(), 1u);
  ExpectNear(scene.point_lights[0].position, Vec3(1, 3, 0));
  ExpectNear(scene.point_lights[0].intensity, Vec3(8, 4, 2));
  // The spot (at the origin, glTF's -z ahead, outer cone 0.5 rad) and the two suns.
  ASSERT_EQ(scene.spot_lights.size(), 1u);
  ExpectNear(scene.spot_lights[0].direction, Vec3(0, 0, -1));
  EXPECT_NEAR(scene.spot_lights[0].outer_cone_degrees, 0.5 * 180 / 3.14159265, 1e-3);
  ASSERT_EQ(scene.directional_lights.size(), 2u);
  ExpectNear(scene.directional_lights[0].direction, Vec3(0, 0, -1));

  // A JSON scene's "transform" moves both.
  const fs::path json = dir.Write("s.json", R"({"objects": [{"type": "gltf", "file": "scene.gltf",
      "lights": true, "transform": {"translate": [0, 0, -5]}}]})");
  const SceneDescription imported = LoadSceneFile(json);
  ASSERT_EQ(imported.point_lights.size(), 1u);
  ExpectNear(imported.point_lights[0].position, Vec3(1, 3, -5));
  ExpectNear(imported.meshes[0].positions[imported.meshes[0].triangles[0][1]], Vec3(12, 0, -5));
}

TEST(GltfScene, MaterialsMapOntoTheShadingModel) {
  ScratchDir dir;
  const SceneDescription scene = LoadGltfScene(WriteScene(dir, "", ""));
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& gold = scene.materials[0];
  EXPECT_EQ(gold.name, "scene/gold");
  EXPECT_TRUE(gold.metallic_roughness.used);
  ExpectNear(gold.diffuse, Vec3(0.0f));  // a metal has no diffuse part
  ExpectNear(gold.reflective, Vec3(1, 0.8f, 0.4f));
  ExpectNear(gold.specular, Vec3(1, 0.8f, 0.4f));
  EXPECT_NEAR(gold.roughness, 0.25f, 1e-6f);  // alpha = roughness^2

  MetallicRoughness plastic{
      .used = true, .base_colour = Rgb(0.2f, 0.4f, 0.6f), .metallic = 0, .roughness = 1};
  Material m;
  ApplyMetallicRoughness(plastic, m);
  ExpectNear(m.diffuse, Vec3(0.2f, 0.4f, 0.6f));
  ExpectNear(m.reflective, Vec3(0.0f));
  ExpectNear(m.specular, Vec3(0.04f));
  EXPECT_NEAR(m.shininess, 0.0f, 1e-6f);  // alpha 1: the widest lobe

  MetallicRoughness glass{
      .used = true, .base_colour = Rgb(1.0f), .metallic = 0, .roughness = 0, .transmission = 1};
  ApplyMetallicRoughness(glass, m);
  ExpectNear(m.diffuse, Vec3(0.0f));
  ExpectNear(m.transmissive, Vec3(1.0f));
}

// The texture of BoxTextured as a .gltf beside its image, a .glb holding it and a .gltf
// with data URIs: the same image, decoded from sRGB, on the same texture coordinates.
TEST(GltfScene, TexturesFromFilesGlbAndDataUrisAgree) {
  SKIP_WITHOUT_TEST_MODELS();
  const SceneDescription external =
      LoadGltfScene(kModels / "glTF2/BoxTextured-glTF/BoxTextured.gltf");
  const SceneDescription binary =
      LoadGltfScene(kModels / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  const SceneDescription embedded =
      LoadGltfScene(kModels / "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf");
  for (const SceneDescription* s : {&external, &binary, &embedded}) {
    ASSERT_EQ(s->textures.size(), 1u) << s->name;
    ASSERT_EQ(s->materials.size(), 1u) << s->name;
    EXPECT_EQ(s->materials[0].textures.diffuse, 0) << s->name;
    ASSERT_EQ(s->meshes.size(), 1u);
    EXPECT_EQ(s->meshes[0].uvs.size(), s->meshes[0].positions.size());
  }
  EXPECT_EQ(external.textures[0].levels, binary.textures[0].levels);
  EXPECT_EQ(external.textures[0].levels, embedded.textures[0].levels);
  EXPECT_EQ(external.meshes[0].uvs, binary.meshes[0].uvs);
  const MipLevel& image = external.textures[0].levels[0];
  EXPECT_EQ(image.width, 211);
  EXPECT_EQ(image.height, 211);
  EXPECT_EQ(external.textures[0].levels.size(), 8u);  // 211, 105, 52, 26, 13, 6, 3, 1
  // Its mirrored-repeat and clamp sampler.
  EXPECT_EQ(external.textures[0].wrap[0], Texture::Wrap::kMirror);
  EXPECT_EQ(external.textures[0].wrap[1], Texture::Wrap::kClamp);
  EXPECT_EQ(binary.textures[0].wrap[0], Texture::Wrap::kRepeat);
}

TEST(GltfScene, TextureTransformIsRead) {
  SKIP_WITHOUT_TEST_MODELS();
  const SceneDescription scene =
      LoadGltfScene(kModels / "glTF2/textureTransform/TextureTransformTest.gltf");
  bool any_transformed = false;
  for (const Texture& t : scene.textures)
    any_transformed = any_transformed || !t.transform.IsIdentity();
  EXPECT_TRUE(any_transformed);
}

TEST(GltfScene, MissingTextureIsALocatedError) {
  SKIP_WITHOUT_TEST_MODELS();
  ScratchDir dir;
  // BoxTextured beside its buffer but not its image.
  const fs::path source = kModels / "glTF2/BoxTextured-glTF";
  fs::copy_file(source / "BoxTextured.gltf", dir.path() / "BoxTextured.gltf");
  fs::copy_file(source / "BoxTextured0.bin", dir.path() / "BoxTextured0.bin");
  const std::string message = ErrorOf([&] { LoadGltfScene(dir.path() / "BoxTextured.gltf"); });
  EXPECT_EQ(message.rfind((dir.path() / "BoxTextured.gltf").string() + ": error: ", 0), 0u)
      << message;
  EXPECT_NE(message.find("CesiumLogoFlat.png"), std::string::npos) << message;
  EXPECT_NE(message.find("no such texture file"), std::string::npos) << message;

  // A corrupt image instead.
  dir.Write("CesiumLogoFlat.png", "not a PNG at all");
  const std::string corrupt = ErrorOf([&] { LoadGltfScene(dir.path() / "BoxTextured.gltf"); });
  EXPECT_NE(corrupt.find("cannot decode the image"), std::string::npos) << corrupt;
}

TEST(GltfScene, JsonImportTakesCameraAndLightsOnlyWhenAsked) {
  ScratchDir dir;
  WriteScene(dir, kCameraNode, kCamera, "[0, 2]");
  const SceneDescription plain = LoadSceneFile(dir.Write("a.json", R"({
    "camera": {"eye": [0, 0, 9], "target": [0, 0, 0]},
    "objects": [{"type": "gltf", "file": "scene.gltf"}]})"));
  ExpectNear(plain.camera.eye, Vec3(0, 0, 9));
  ASSERT_EQ(plain.meshes.size(), 1u);
  EXPECT_EQ(plain.materials.back().name, "scene/gold");
  const SceneDescription with_camera = LoadSceneFile(dir.Write("b.json", R"({
    "objects": [{"type": "gltf", "file": "scene.gltf", "camera": "cam"}]})"));
  ExpectNear(with_camera.camera.eye, Vec3(0, 1, 0));
}

TEST(GltfScene, JsonImportErrorsAreLocated) {
  ScratchDir dir;
  WriteScene(dir, "", "");
  const auto error = [&](const std::string& object) {
    const fs::path json = dir.Write("bad.json", "{\"objects\": [\n" + object + "\n]}");
    return ErrorOf([&] { LoadSceneFile(json); });
  };
  std::string m = error(R"({"type": "gltf", "file": "scene.gltf", "colour": 1})");
  EXPECT_NE(m.find("bad.json:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("\"colour\""), std::string::npos) << m;
  m = error(R"({"type": "gltf", "file": "nowhere.gltf"})");
  EXPECT_NE(m.find("bad.json:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot load glTF scene \"nowhere.gltf\""), std::string::npos) << m;
  m = error(R"({"type": "gltf", "file": "scene.gltf", "camera": true})");
  EXPECT_NE(m.find("has no usable camera"), std::string::npos) << m;
  m = error(R"({"type": "gltf", "file": "scene.gltf", "camera": 3})");
  EXPECT_NE(m.find("\"camera\" must be true, false or the name"), std::string::npos) << m;
  m = error(R"({"type": "gltf", "file": "x.obj"})");
  EXPECT_NE(m.find("is not a glTF file"), std::string::npos) << m;
}

// Malformed files of the test-model set fail as whole scenes too, naming the file.
class MalformedGltfScene : public ::testing::TestWithParam<const char*> {};

TEST_P(MalformedGltfScene, GivesAnInputErrorNamingTheFile) {
  SKIP_WITHOUT_TEST_MODELS();
  const fs::path path = kModels / GetParam();
  ASSERT_TRUE(fs::exists(path)) << path;
  const std::string message = ErrorOf([&] { LoadGltfScene(path); });
  EXPECT_EQ(message.rfind(path.string() + ": error: ", 0), 0u) << message;
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, MalformedGltfScene,
    ::testing::Values("glTF2/IndexOutOfRange/IndexOutOfRange.gltf",
                      "glTF2/IncorrectVertexArrays/Cube.gltf",
                      "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
                      "glTF2/wrongTypes/badArray.gltf", "glTF2/MissingBin/BoxTextured.gltf",
                      "glTF2/RecursiveNodes/RecursiveNodes.gltf",
                      "glTF2/TestNoRootNode/NoScene.gltf", "glTF2/issue_3269/texcoord_crash.gltf"),
    [](const ::testing::TestParamInfo<const char*>& info) {
      std::string name = info.param;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
}  // namespace adaptrace
