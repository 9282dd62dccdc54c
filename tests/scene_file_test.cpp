#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/located_json.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

using testing::Describe;
using testing::DocumentedExampleScene;
using testing::FreshTestFolder;
using testing::kTestFileName;
using testing::ReadText;
using testing::SceneError;
using testing::WriteText;

#define EXPECT_VEC3_EQ(actual, expected) \
  EXPECT_TRUE((actual) == (expected))    \
      << #actual << " is " << Describe(actual) << ", expected " << Describe(expected)

// ---- Render settings ----

// The keys of an effect in the "render" section, as docs/scene-format.md lists them.
bool TakesEps(Effect effect) { return effect != Effect::kDof; }
bool TakesSqmKeys(Effect effect) { return effect == Effect::kAa || effect == Effect::kShadows; }

// Equal in everything a scene file can say about them.
void ExpectSameRender(const RenderSettings& a, const RenderSettings& b) {
  for (Effect effect : kAllEffects) {
    SCOPED_TRACE(std::string("render effect ") + std::string(EffectName(effect)));
    const EffectSettings &x = a[effect], &y = b[effect];
    EXPECT_EQ(MethodName(effect, x.method), MethodName(effect, y.method));
    EXPECT_EQ(x.rays, y.rays);
    if (TakesEps(effect)) {
      EXPECT_EQ(x.eps, y.eps);
    }
    if (TakesSqmKeys(effect)) {
      EXPECT_EQ(x.sqm_depth, y.sqm_depth);
      EXPECT_EQ(x.sqm_reuse, y.sqm_reuse);
    }
  }
}

// ---- Reading scenes --------------------------------------------------------------------

// A fresh folder for the running test.
fs::path TestFolder() { return FreshTestFolder("scene_file"); }

fs::path ExampleSceneInFolder() { return DocumentedExampleScene(TestFolder()); }

int MaterialIndex(const SceneDescription& scene, const std::string& name) {
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (scene.materials[i].name == name) return int(i);
  }
  ADD_FAILURE() << "no material " << name;
  return -1;
}

TEST(SceneFile, ReadsTheDocumentedExample) {
  const fs::path path = ExampleSceneInFolder();
  const SceneDescription scene = LoadSceneFile(path);
  EXPECT_EQ(scene.name, path.string());

  EXPECT_VEC3_EQ(scene.camera.eye, Vec3(0, 1.6f, 7));
  EXPECT_VEC3_EQ(scene.camera.target, Vec3(0, 1, 0));
  EXPECT_VEC3_EQ(scene.camera.up, Vec3(0, 1, 0));
  EXPECT_EQ(scene.camera.vertical_fov_degrees, 40);
  EXPECT_EQ(scene.camera.aperture_radius, 0.02f);
  EXPECT_EQ(scene.camera.focus_distance, 7);
  EXPECT_EQ(scene.camera.shutter_open, 0);
  EXPECT_EQ(scene.camera.shutter_close, 1);
  EXPECT_EQ(scene.image.width, 640);
  EXPECT_EQ(scene.image.height, 480);
  EXPECT_VEC3_EQ(scene.background, Vec3(0.05f, 0.05f, 0.08f));
  EXPECT_VEC3_EQ(scene.ambient, Vec3(0.02f));
  EXPECT_EQ(scene.max_depth, 6);

  EXPECT_EQ(scene.render.aa.method, Method::kTum);
  EXPECT_EQ(scene.render.aa.rays, 64);
  EXPECT_EQ(scene.render.aa.eps, 0.05f);
  EXPECT_EQ(scene.render.shadows.method, Method::kSqm);
  EXPECT_EQ(scene.render.shadows.rays, 64);
  EXPECT_EQ(scene.render.shadows.eps, 0.01f);  // the default for shadows
  EXPECT_EQ(scene.render.shadows.sqm_depth, 2);
  EXPECT_FALSE(scene.render.shadows.sqm_reuse);
  EXPECT_EQ(scene.render.glossy.method, Method::kUniform);
  EXPECT_EQ(scene.render.glossy.rays, 16);
  EXPECT_EQ(scene.render.motion.method, Method::kJittered);
  EXPECT_EQ(scene.render.motion.rays, 8);
  EXPECT_EQ(scene.render.dof.method, Method::kUniform);
  EXPECT_EQ(scene.render.dof.rays, 8);

  // Six named materials in file order, then the default one the last sphere needs.
  ASSERT_EQ(scene.materials.size(), 7u);
  EXPECT_EQ(scene.materials[0].name, "white");
  const Material& red = scene.materials[1];
  EXPECT_EQ(red.name, "red");
  EXPECT_VEC3_EQ(red.diffuse, Vec3(0.7f, 0.1f, 0.1f));
  EXPECT_VEC3_EQ(red.specular, Vec3(0.3f));
  EXPECT_EQ(red.shininess, 50);
  EXPECT_VEC3_EQ(red.reflective, Vec3(0.0f));
  EXPECT_EQ(red.ior, 1.5f);  // the default
  EXPECT_EQ(scene.materials[3].roughness, 0.2f);
  EXPECT_VEC3_EQ(scene.materials[4].transmissive, Vec3(1.0f));
  EXPECT_VEC3_EQ(scene.materials[5].emission, Vec3(4, 4, 3.5f));
  EXPECT_EQ(scene.materials[6].name, "default");
  EXPECT_VEC3_EQ(scene.materials[6].diffuse, Vec3(0.5f));

  ASSERT_EQ(scene.point_lights.size(), 1u);
  EXPECT_VEC3_EQ(scene.point_lights[0].position, Vec3(3, 5, 4));
  EXPECT_VEC3_EQ(scene.point_lights[0].intensity, Vec3(40.0f));
  ASSERT_EQ(scene.quad_lights.size(), 1u);
  EXPECT_VEC3_EQ(scene.quad_lights[0].corner, Vec3(-0.5f, 3.5f, -0.5f));
  EXPECT_VEC3_EQ(scene.quad_lights[0].Normal(), Vec3(0, -1, 0));
  EXPECT_VEC3_EQ(scene.quad_lights[0].radiance, Vec3(12, 12, 10));

  ASSERT_EQ(scene.quads.size(), 1u);
  EXPECT_EQ(scene.quads[0].material, MaterialIndex(scene, "white"));
  EXPECT_VEC3_EQ(scene.quads[0].edge_u, Vec3(0, 0, 8));

  ASSERT_EQ(scene.spheres.size(), 4u);
  EXPECT_VEC3_EQ(scene.spheres[0].center, Vec3(-1.5f, 1, 0));
  EXPECT_EQ(scene.spheres[0].radius, 1);
  EXPECT_EQ(scene.spheres[0].material, MaterialIndex(scene, "red"));
  EXPECT_VEC3_EQ(scene.spheres[0].velocity, Vec3(0.0f));
  EXPECT_VEC3_EQ(scene.spheres[2].velocity, Vec3(0.3f, 0, 0));
  EXPECT_EQ(scene.spheres[3].material, MaterialIndex(scene, "default"));

  ASSERT_EQ(scene.meshes.size(), 3u);
  const TriangleMesh& triangle = scene.meshes[0];
  ASSERT_EQ(triangle.positions.size(), 3u);
  EXPECT_VEC3_EQ(triangle.positions[2], Vec3(-2, 2.5f, -2.5f));
  ASSERT_EQ(triangle.triangles.size(), 1u);
  EXPECT_EQ(triangle.material, MaterialIndex(scene, "brushed"));

  const TriangleMesh& tetrahedron = scene.meshes[1];
  EXPECT_EQ(tetrahedron.triangles.size(), 4u);
  EXPECT_EQ(tetrahedron.material, MaterialIndex(scene, "brushed"));
  for (const Vec3& p : tetrahedron.positions) {  // scaled by 0.8, moved to (2.5, 0, -1.5)
    EXPECT_NEAR(p.y, 0.4f, 0.41f);
    EXPECT_NEAR(p.x, 2.5f, 0.81f);
  }

  const TriangleMesh& panel = scene.meshes[2];
  ASSERT_EQ(panel.positions.size(), 4u);
  EXPECT_VEC3_EQ(panel.positions[1], Vec3(0.3f, 3.2f, -0.3f));
  ASSERT_EQ(panel.triangles.size(), 2u);
  EXPECT_EQ(panel.triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
  ASSERT_EQ(panel.normals.size(), 4u);
  EXPECT_VEC3_EQ(panel.normals[3], Vec3(0, -1, 0));
  EXPECT_EQ(panel.material, MaterialIndex(scene, "lamp"));
}

TEST(SceneFile, DocumentationShowsTheExampleFile) {
  const std::string example = ReadText(fs::path(ADAPTRACE_TEST_DATA) / "scenes" / "example.json");
  const std::string docs =
      ReadText(fs::path(ADAPTRACE_TEST_DATA) / ".." / ".." / "docs" / "scene-format.md");
  ASSERT_FALSE(example.empty());
  EXPECT_NE(docs.find(example), std::string::npos)
      << "docs/scene-format.md must quote tests/data/scenes/example.json verbatim";
}

TEST(SceneFile, EmptyObjectGivesDefaults) {
  const SceneDescription scene = ParseSceneText("{}", kTestFileName, ".");
  const SceneDescription defaults;
  EXPECT_EQ(scene.name, kTestFileName);
  EXPECT_VEC3_EQ(scene.camera.eye, defaults.camera.eye);
  EXPECT_EQ(scene.camera.vertical_fov_degrees, defaults.camera.vertical_fov_degrees);
  EXPECT_EQ(scene.image.width, defaults.image.width);
  EXPECT_EQ(scene.max_depth, defaults.max_depth);
  EXPECT_TRUE(scene.materials.empty());  // nothing needed the default material
  EXPECT_TRUE(scene.spheres.empty());
  ExpectSameRender(scene.render, defaults.render);
}

TEST(SceneFile, RenderDefaultsAreThoseOfRenderSettings) {
  const RenderSettings defaults;
  for (const char* text : {R"({"render": {}})", R"({"render": {"aa": {}, "dof": {}}})"}) {
    SCOPED_TRACE(text);
    ExpectSameRender(ParseSceneText(text, kTestFileName, ".").render, defaults);
  }
  // Documented in docs/scene-format.md.
  EXPECT_EQ(defaults.aa.method, Method::kBaseline);
  EXPECT_EQ(defaults.shadows.rays, 256);
  EXPECT_EQ(defaults.aa.eps, 0.05f);
  EXPECT_EQ(defaults.shadows.eps, 0.01f);
  EXPECT_EQ(defaults.glossy.eps, 0.05f);
  EXPECT_EQ(defaults.motion.eps, 0.01f);
  EXPECT_EQ(defaults.dof.eps, 0.05f);
  EXPECT_EQ(defaults.aa.sqm_depth, 3);
  EXPECT_FALSE(defaults.shadows.sqm_reuse);
}

TEST(SceneFile, ReadsEveryRenderKey) {
  const SceneDescription scene = ParseSceneText(R"({"render": {
      "aa": {"method": "sqm", "rays": 128, "eps": 0.1, "sqm_depth": 0, "sqm_reuse": true},
      "shadows": {"method": "tpm", "rays": 1, "eps": 0, "sqm_depth": 8, "sqm_reuse": false},
      "glossy": {"method": "adaptive", "rays": 1048576, "eps": 0.25},
      "motion": {"method": "uniform", "eps": 2e-3},
      "dof": {"rays": 32.0}}})",
                                                kTestFileName, ".");
  const RenderSettings& render = scene.render;
  EXPECT_EQ(render.aa.method, Method::kSqm);
  EXPECT_EQ(render.aa.rays, 128);
  EXPECT_EQ(render.aa.eps, 0.1f);
  EXPECT_EQ(render.aa.sqm_depth, 0);
  EXPECT_TRUE(render.aa.sqm_reuse);
  EXPECT_EQ(render.shadows.method, Method::kTpm);
  EXPECT_EQ(render.shadows.rays, 1);
  EXPECT_EQ(render.shadows.eps, 0);
  EXPECT_EQ(render.shadows.sqm_depth, 8);
  EXPECT_FALSE(render.shadows.sqm_reuse);
  EXPECT_EQ(render.glossy.method, Method::kAdaptive);
  EXPECT_EQ(render.glossy.rays, kMaxRaysPerPoint);
  EXPECT_EQ(render.glossy.eps, 0.25f);
  EXPECT_EQ(render.motion.method, Method::kUniform);
  EXPECT_EQ(render.motion.rays, 256);  // not given: the default
  EXPECT_EQ(render.motion.eps, 2e-3f);
  EXPECT_EQ(render.dof.method, Method::kBaseline);
  EXPECT_EQ(render.dof.rays, 32);
}

TEST(SceneFile, ReadsEveryMethodName) {
  for (Effect effect : kAllEffects) {
    for (std::string_view name : MethodNames(effect)) {
      const std::string text =
          fmt::format(R"({{"render": {{"{}": {{"method": "{}"}}}}}})", EffectName(effect), name);
      SCOPED_TRACE(text);
      EXPECT_EQ(ParseSceneText(text, kTestFileName, ".").render[effect].method,
                *ParseMethod(effect, name));
    }
  }
}

TEST(SceneFile, MaterialNamedDefaultIsTheDefault) {
  const SceneDescription scene = ParseSceneText(
      R"({"materials": {"shiny": {"reflective": 1}, "default": {"diffuse": [0, 0, 1]}},
          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})",
      kTestFileName, ".");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.spheres[0].material, 1);
}

TEST(SceneFile, DefaultCanBeNamedWithoutDefiningIt) {
  const SceneDescription scene = ParseSceneText(
      R"({"materials": {"red": {"diffuse": [1, 0, 0]}},
          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "default"},
                      {"type": "sphere", "center": [0, 3, 0], "radius": 1}]})",
      kTestFileName, ".");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[1].name, "default");
  EXPECT_EQ(scene.spheres[0].material, 1);
  EXPECT_EQ(scene.spheres[1].material, 1);
}

TEST(SceneFile, AcceptsGreyColoursAndIntegralFloats) {
  const SceneDescription scene = ParseSceneText(
      R"({"background": 0.25, "image": {"width": 320.0, "height": 2e2}})", kTestFileName, ".");
  EXPECT_VEC3_EQ(scene.background, Vec3(0.25f));
  EXPECT_EQ(scene.image.width, 320);
  EXPECT_EQ(scene.image.height, 200);
}

TEST(SceneFile, TransformsInlineMeshes) {
  const SceneDescription scene = ParseSceneText(R"({"objects": [{
      "type": "mesh", "positions": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "triangles": [[0, 1, 2]],
      "normals": [[1, 0, 0], [0, 2, 0], [0, 0, 1]],
      "transform": {"translate": [10, 0, 0], "rotate": [0, 0, 90], "scale": [2, 1, 1]}}]})",
                                                kTestFileName, ".");
  ASSERT_EQ(scene.meshes.size(), 1u);
  const TriangleMesh& mesh = scene.meshes[0];
  // (1,0,0) scaled to (2,0,0), turned 90 degrees about z to (0,2,0), moved by (10,0,0).
  EXPECT_NEAR(mesh.positions[0].x, 10, 1e-5f);
  EXPECT_NEAR(mesh.positions[0].y, 2, 1e-5f);
  EXPECT_NEAR(mesh.positions[1].x, 9, 1e-5f);
  // Normals are normalised and turned but not moved; (1,0,0) stays unit under the scale.
  EXPECT_NEAR(mesh.normals[0].y, 1, 1e-5f);
  EXPECT_NEAR(mesh.normals[1].x, -1, 1e-5f);
  EXPECT_NEAR(Length(mesh.normals[1]), 1, 1e-6f);
  EXPECT_NEAR(mesh.normals[2].z, 1, 1e-6f);
  EXPECT_EQ(mesh.source.rfind("mesh at test.json:1:", 0), 0u) << mesh.source;
}

TEST(SceneFile, NestedErrorLocationIsExact) {
  const std::string text =
      "{\n"
      "  \"objects\": [\n"
      "    {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1},\n"
      "    {\"type\": \"quad\", \"corner\": [0, 0, 0], \"edge_u\": [1, 0, 0],\n"
      "     \"edge_v\": [0, \"one\", 0]}\n"
      "  ]\n"
      "}\n";
  EXPECT_EQ(SceneError(text), "test.json:5:20: error: \"edge_v\"[1] must be a number, got string");
}

TEST(SceneFile, MissingFileIsNamed) {
  const fs::path missing = TestFolder() / "no-such-scene.json";
  try {
    LoadSceneFile(missing);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              missing.string() + ": error: cannot open scene file: No such file or directory");
    EXPECT_EQ(error.where().file, missing.string());
  }
}

TEST(SceneFile, DirectoryIsNotAScene) {
  const fs::path folder = TestFolder();
  EXPECT_THROW(LoadSceneFile(folder), InputError);
}

TEST(SceneFile, ErrorsInFilesNameTheFile) {
  const fs::path path = TestFolder() / "bad.json";
  WriteText(path, "{\n  \"max_depth\": -1\n}\n");
  try {
    LoadSceneFile(path);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              path.string() + ":2:16: error: \"max_depth\" must be >= 0, got -1");
  }
}

TEST(SceneFile, MeshPathsAreRelativeToTheSceneFile) {
  const fs::path folder = TestFolder();
  fs::create_directories(folder / "scenes" / "models");
  WriteText(folder / "scenes" / "models" / "one.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteText(folder / "scenes" / "scene.json",
            R"({"objects": [{"type": "mesh", "file": "models/one.obj", "velocity": [0, 1, 0],
                             "transform": {"translate": [0, 0, 5]}}]})");
  const SceneDescription scene = LoadSceneFile(folder / "scenes" / "scene.json");
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].triangles.size(), 1u);
  for (const Vec3& p : scene.meshes[0].positions) EXPECT_EQ(p.z, 5);
  EXPECT_VEC3_EQ(scene.meshes[0].velocity, Vec3(0, 1, 0));
  EXPECT_EQ(scene.meshes[0].material, MaterialIndex(scene, "default"));
}

}  // namespace
}  // namespace adaptrace
