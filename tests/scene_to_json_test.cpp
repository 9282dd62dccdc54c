// Writing scenes (SceneToJson): what a written file holds reads back as the same scene.

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::DocumentedExampleScene;
using testing::FreshTestFolder;

// SceneToJson does not write where a scene and its meshes came from (the scene's name, the
// meshes' sources): a scene read back takes them from the original, so that == compares
// what a file holds.
SceneDescription WithOriginsOf(SceneDescription reread, const SceneDescription& original) {
  reread.name = original.name;
  for (size_t i = 0; i < reread.meshes.size() && i < original.meshes.size(); ++i)
    reread.meshes[i].source = original.meshes[i].source;
  return reread;
}

// a == b, or a failure showing the lines in which their SceneToJson differ. The writer
// prints every float so that it reads back the same (only -0 comes back as 0, and == holds
// for those), so any difference in what it writes shows there.
::testing::AssertionResult SameScene(const SceneDescription& a, const SceneDescription& b) {
  if (a == b) return ::testing::AssertionSuccess();
  const auto lines = [](const SceneDescription& scene) {
    std::vector<std::string> result;
    std::stringstream in(SceneToJson(scene));
    for (std::string line; std::getline(in, line);) result.push_back(line);
    return result;
  };
  const std::vector<std::string> x = lines(a), y = lines(b);
  ::testing::AssertionResult failure = ::testing::AssertionFailure();
  failure << "the scenes differ; SceneToJson has " << x.size() << " and " << y.size() << " lines";
  int shown = 0;
  for (size_t i = 0; i < std::max(x.size(), y.size()) && shown < 10; ++i) {
    const std::string none = "(no line)";
    const std::string& u = i < x.size() ? x[i] : none;
    const std::string& v = i < y.size() ? y[i] : none;
    if (u == v) continue;
    failure << "\n  line " << i + 1 << ":\n    " << u << "\n    " << v;
    ++shown;
  }
  if (shown == 0) {
    failure << ", the same; they differ in what it does not write (the name, mesh sources, "
               "or render keys an effect does not take)";
  }
  return failure;
}

TEST(SceneToJson, ExampleRoundTrips) {
  const SceneDescription original =
      LoadSceneFile(DocumentedExampleScene(FreshTestFolder("scene_to_json")));
  const std::string json = SceneToJson(original);
  const SceneDescription reread = ParseSceneText(json, "written.json", ".");
  EXPECT_TRUE(SameScene(WithOriginsOf(reread, original), original));
  EXPECT_EQ(SceneToJson(reread), json);  // and writing is stable
}

TEST(SceneToJson, AwkwardNumbersRoundTripExactly) {
  SceneDescription scene;
  scene.materials.push_back(Material{.name = "m", .shininess = 1e-7f, .ior = 1.0f / 3.0f});
  scene.spheres.push_back(Sphere{.center = {0.1f, -0.0f, 3.4028235e38f},
                                 .radius = 1.17549435e-38f,
                                 .material = 0,
                                 .velocity = {1e-45f, 16777217.0f, -2.5f}});
  TriangleMesh mesh;
  mesh.positions = {{0.3f, 0.7f, 1.1f}, {2, 0, 0}, {0, 2, 0}};
  mesh.normals = {Normalize(Vec3(1, 2, 3)), Normalize(Vec3(-1, 0.5f, 0)), Vec3(0, 0, 1)};
  mesh.triangles = {{0, 1, 2}, {2, 1, 0}};
  scene.meshes.push_back(mesh);
  const SceneDescription reread = ParseSceneText(SceneToJson(scene), "written.json", ".");
  EXPECT_TRUE(SameScene(WithOriginsOf(reread, scene), scene));
}

// SameScene's failure names the written line that differs, and what == sees beyond it.
TEST(SceneToJson, SameSceneShowsWhatDiffers) {
  SceneDescription a;
  a.spheres.push_back(Sphere{.center = {0, 1, 0}, .radius = 0.5f});
  a.materials.push_back(Material{.name = "m"});
  SceneDescription b = a;
  EXPECT_TRUE(SameScene(a, b));
  b.spheres[0].radius = 0.25f;
  const std::string message = SameScene(a, b).message();
  EXPECT_NE(message.find("\"radius\": 0.5,"), std::string::npos) << message;
  EXPECT_NE(message.find("\"radius\": 0.25,"), std::string::npos) << message;
  b = a;
  b.name = "elsewhere";
  EXPECT_NE(std::string(SameScene(a, b).message()).find("the name"), std::string::npos);
}

// A smoothed mesh is written as "smooth" with its crease angle (the reader refuses
// "normals" with "smooth"), and reading it smooths the written positions to the same
// normals again: a tent of four triangles, its ridge split at 90 degrees for the mesh creased
// at 60 and joined for the one creased at 120; the flat side pair is joined in both.
TEST(SceneToJson, SmoothMeshesRoundTrip) {
  const std::string tent = R"("type": "mesh",
      "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 1], [0, 1, -1], [1, 1, 1], [1, 1, -1]],
      "triangles": [[0, 2, 1], [1, 2, 4], [0, 1, 3], [1, 5, 3]])";
  const SceneDescription scene = ParseSceneText(R"({"objects": [{)" + tent +
                                                    R"(, "smooth": true},
      {)" + tent + R"(, "smooth": true, "crease_angle": 120}]})",
                                                "smooth.json", ".");
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_TRUE(scene.meshes[0].smooth && scene.meshes[1].smooth);
  EXPECT_NE(scene.meshes[0].positions.size(), scene.meshes[1].positions.size());

  const std::string json = SceneToJson(scene);
  EXPECT_EQ(json.find("\"normals\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"smooth\": true,\n      \"crease_angle\": 120,"), std::string::npos)
      << json;
  const SceneDescription reread = ParseSceneText(json, "written.json", ".");
  EXPECT_TRUE(SameScene(WithOriginsOf(reread, scene), scene));
  EXPECT_EQ(SceneToJson(reread), json);
}

TEST(SceneToJson, RenderSettingsRoundTrip) {
  SceneDescription scene;
  scene.render.aa = {Method::kSqm, 100, 0.125f, 5, true};
  scene.render.shadows = {Method::kFpm, 1, 0.0f, 0, false};
  scene.render.glossy = {Method::kAdaptive, kMaxRaysPerPoint, 1.0f / 3.0f};
  scene.render.motion = {Method::kJittered, 7, 1e-7f};
  scene.render.dof = {Method::kUniform, 33};
  const std::string json = SceneToJson(scene);
  const SceneDescription reread = ParseSceneText(json, "written.json", ".");
  EXPECT_TRUE(SameScene(WithOriginsOf(reread, scene), scene));
  EXPECT_EQ(SceneToJson(reread), json);

  // Every method of every effect, by name.
  for (Effect effect : kAllEffects) {
    for (std::string_view name : MethodNames(effect)) {
      SCOPED_TRACE(fmt::format("{} {}", EffectName(effect), name));
      SceneDescription one;
      one.render[effect].method = *ParseMethod(effect, name);
      EXPECT_EQ(ParseSceneText(SceneToJson(one), "written.json", ".").render[effect].method,
                one.render[effect].method);
    }
  }
}

TEST(SceneFile, ReadsAndWritesTheSampler) {
  const SceneDescription read =
      ParseSceneText(R"({"render": {"sampler": "sobol"}})", "sampler.json", ".");
  EXPECT_EQ(read.render.sampler, SampleSequence::kSobol);
  EXPECT_EQ(ParseSceneText(SceneToJson(read), "written.json", ".").render.sampler,
            SampleSequence::kSobol);
  try {
    ParseSceneText(R"({"render": {"sampler": "halton"}})", "bad.json", ".");
    FAIL() << "accepted an unknown sampler";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "bad.json:1:24: error: unknown sampler \"halton\"; samplers are "
                 "\"independent\", \"stratified\", \"sobol\"");
  }
}

TEST(SceneToJson, WritesTheRenderSection) {
  SceneDescription scene;
  scene.render.aa.method = Method::kTum;
  const std::string json = SceneToJson(scene);
  EXPECT_NE(json.find("  \"render\": {\n    \"sampler\": \"sobol\",\n"
                      "    \"light_sampling\": \"solid-angle\",\n    \"glossy_mis\": true,\n"
                      "    \"aa\": {\n"
                      "      \"method\": \"tum\",\n"
                      "      \"rays\": 256,\n      \"eps\": 0.05,\n      \"sqm_depth\": 3,\n"
                      "      \"sqm_reuse\": false\n    },"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"shadows\": {\n      \"method\": \"hard\",\n      \"rays\": 256,\n"
                      "      \"eps\": 0.01,"),
            std::string::npos)
      << json;
  // Only the keys each effect takes: dof has no eps, glossy and motion no SQM.
  EXPECT_NE(json.find("\"dof\": {\n      \"method\": \"none\",\n      \"rays\": 256\n    }"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"glossy\": {\n      \"method\": \"mirror\",\n      \"rays\": 256,\n"
                      "      \"eps\": 0.05\n    }"),
            std::string::npos)
      << json;
}

TEST(SceneToJson, RejectsAMethodTheEffectDoesNotHave) {
  SceneDescription scene;
  scene.render.dof.method = Method::kTum;
  EXPECT_THROW(SceneToJson(scene), std::invalid_argument);
}

TEST(SceneToJson, WritesReadableJson) {
  SceneDescription scene;
  scene.camera.eye = {0, 1.6f, 7};
  scene.materials.push_back(Material{.name = "white", .diffuse = Rgb(0.8f)});
  scene.spheres.push_back(Sphere{.center = {0, 1, 0}, .radius = 0.5f});
  const std::string json = SceneToJson(scene);
  EXPECT_NE(json.find("\n    \"eye\": [0, 1.6, 7],\n"), std::string::npos) << json;
  EXPECT_NE(json.find("\"width\": 640,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"diffuse\": [0.8, 0.8, 0.8]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"radius\": 0.5,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"material\": \"white\""), std::string::npos) << json;
  EXPECT_EQ(json.find("velocity"), std::string::npos) << "zero velocity is left out";
}

TEST(SceneToJson, RenamesAmbiguousMaterials) {
  SceneDescription scene;
  scene.materials = {Material{.name = ""}, Material{.name = "a"}, Material{.name = "a"},
                     Material{.name = "material_2"}};
  for (int i = 0; i < 4; ++i) scene.spheres.push_back(Sphere{.center = {0, 0, 0}, .material = i});
  const SceneDescription reread = ParseSceneText(SceneToJson(scene), "written.json", ".");
  ASSERT_EQ(reread.materials.size(), 4u);
  EXPECT_EQ(reread.materials[0].name, "material_0");
  EXPECT_EQ(reread.materials[1].name, "a");
  EXPECT_EQ(reread.materials[2].name, "material_3");
  EXPECT_EQ(reread.materials[3].name, "material_2");
  for (int i = 0; i < 4; ++i) EXPECT_EQ(reread.spheres[size_t(i)].material, i);
}

TEST(SceneToJson, RejectsDanglingMaterialIndex) {
  SceneDescription scene;
  scene.spheres.push_back(Sphere{.center = {0, 0, 0}, .material = 0});
  EXPECT_THROW(SceneToJson(scene), std::invalid_argument);
}

}  // namespace
}  // namespace adaptrace
