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

constexpr char kFileName[] = "test.json";

using testing::CaseName;
using testing::ReadText;
using testing::WriteText;

// A fresh folder per test, since CTest runs tests in parallel.
fs::path TestFolder() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(test->test_suite_name()) + "." + test->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path folder = fs::path(ADAPTRACE_TEST_OUTPUT) / "scene_file" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// Error cases mark where the error must be reported with '@' right before the offending
// token; MarkedText removes it and remembers its line and column (counting characters).
struct MarkedText {
  std::string text;
  int line = 1;
  int column = 1;
};

MarkedText RemoveMarker(std::string_view marked) {
  MarkedText result;
  const size_t marker = marked.find('@');
  EXPECT_NE(marker, std::string_view::npos) << "test text has no @ marker: " << marked;
  for (size_t i = 0; i < marker && i < marked.size(); ++i) {
    if (marked[i] == '\n') {
      ++result.line;
      result.column = 1;
    } else if ((static_cast<unsigned char>(marked[i]) & 0xC0) != 0x80) {
      ++result.column;
    }
  }
  result.text = std::string(marked.substr(0, marker)) +
                std::string(marker < marked.size() ? marked.substr(marker + 1) : "");
  return result;
}

std::string Describe(const Vec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

#define EXPECT_VEC3_EQ(actual, expected) \
  EXPECT_TRUE((actual) == (expected))    \
      << #actual << " is " << Describe(actual) << ", expected " << Describe(expected)

// What ParseSceneText throws for `text`, or "" (and a failure) if it accepts it.
std::string SceneError(const std::string& text, const fs::path& base_dir = ".") {
  try {
    ParseSceneText(text, kFileName, base_dir);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

std::string JsonError(const std::string& text) {
  try {
    ParseLocatedJson(text, kFileName);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

struct BadInput {
  const char* name;
  const char* marked_text;  // '@' marks where the error must point
  std::vector<std::string> keywords;
};

void PrintTo(const BadInput& input, std::ostream* out) { *out << input.name; }

void ExpectLocatedError(const std::string& message, const MarkedText& marked,
                        const std::vector<std::string>& keywords) {
  const std::string prefix =
      fmt::format("{}:{}:{}: error: ", kFileName, marked.line, marked.column);
  EXPECT_TRUE(message.starts_with(prefix)) << "expected prefix " << prefix << "\n got " << message;
  for (const std::string& keyword : keywords) {
    EXPECT_NE(message.find(keyword), std::string::npos)
        << "message lacks \"" << keyword << "\": " << message;
  }
}

// ---- Located JSON ----------------------------------------------------------------------

TEST(LocatedJson, RecordsPositionsOfValuesAndKeys) {
  const std::string text =
      "{\n"
      "  \"name\": \"ü\",\n"
      "\t\"list\": [1, true,\r\n"
      "     {\"deep\": null}],\n"
      "  \"ü\": -2.5e1\n"
      "}";
  const LocatedJson document = ParseLocatedJson(text, "doc.json");
  const LocatedValue& root = document.root();
  ASSERT_TRUE(root.is_object());
  EXPECT_EQ(root.location().file, "doc.json");
  EXPECT_EQ(root.position().line, 1);
  EXPECT_EQ(root.position().column, 1);

  const std::vector<LocatedMember>& members = root.members();
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(members[0].key, "name");
  EXPECT_EQ(members[0].key_position.line, 2);
  EXPECT_EQ(members[0].key_position.column, 3);
  EXPECT_EQ(members[0].value.position().column, 11);
  EXPECT_EQ(members[0].value.string(), "ü");

  EXPECT_EQ(members[1].key_position.line, 3);
  EXPECT_EQ(members[1].key_position.column, 2);  // a tab is one column
  const std::vector<LocatedValue>& list = members[1].value.elements();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].position().column, 11);
  EXPECT_EQ(list[1].position().column, 14);
  EXPECT_TRUE(list[1].boolean());
  EXPECT_EQ(list[2].position().line, 4);  // CR LF is one line break
  EXPECT_EQ(list[2].position().column, 6);
  const LocatedMember& deep = list[2].members()[0];
  EXPECT_EQ(deep.key_position.column, 7);
  EXPECT_EQ(deep.value.position().column, 15);
  EXPECT_TRUE(deep.value.is_null());

  // After a two-byte character the columns still count characters.
  EXPECT_EQ(members[2].key_position.line, 5);
  EXPECT_EQ(members[2].value.position().column, 8);
  EXPECT_EQ(members[2].value.number(), -25.0);
  const SourceLocation where = members[2].key_location();
  EXPECT_EQ(FormatLocation(where), "doc.json:5:3");
}

TEST(LocatedJson, SkipsByteOrderMark) {
  const LocatedJson document = ParseLocatedJson("\xEF\xBB\xBF[1, 2]", kFileName);
  EXPECT_EQ(document.root().position().column, 1);
  EXPECT_EQ(document.root().elements()[1].position().column, 5);
  EXPECT_NE(JsonError("\xEF\xBB\xBF[1,,]").find("test.json:1:4: error: "), std::string::npos);
}

TEST(LocatedJson, NumbersOfEveryKind) {
  const LocatedJson document =
      ParseLocatedJson("[0, -7, 18446744073709551615, 1.5e-3, 2E2, 1e308]", kFileName);
  const std::vector<LocatedValue>& numbers = document.root().elements();
  EXPECT_EQ(numbers[0].number(), 0);
  EXPECT_EQ(numbers[1].number(), -7);
  EXPECT_EQ(numbers[2].number(), 18446744073709551615.0);
  EXPECT_EQ(numbers[3].number(), 1.5e-3);
  EXPECT_EQ(numbers[4].number(), 200);
  EXPECT_EQ(numbers[4].position().column, 39);
  EXPECT_EQ(numbers[5].number(), 1e308);
}

TEST(LocatedJson, FindsMembersAndSuggestsKeys) {
  const LocatedJson document = ParseLocatedJson(R"({"a": 1, "b": {"c": "x"}})", kFileName);
  EXPECT_EQ(document.root().Find("a")->number(), 1);
  EXPECT_EQ(document.root().Find("b")->Find("c")->string(), "x");
  EXPECT_EQ(document.root().Find("z"), nullptr);
  EXPECT_EQ(ClosestMatch("radus", {"center", "radius"}), "radius");
  EXPECT_EQ(ClosestMatch("raduis", {"center", "radius"}), "radius");  // transposition
  EXPECT_EQ(ClosestMatch("Radius", {"center", "radius"}), "radius");  // case
  EXPECT_EQ(ClosestMatch("x", {"up", "eye"}), "");
  EXPECT_EQ(ClosestMatch("colour", {"center", "radius"}), "");
}

class LocatedJsonSyntaxError : public ::testing::TestWithParam<BadInput> {};

TEST_P(LocatedJsonSyntaxError, PointsAtTheProblem) {
  const MarkedText marked = RemoveMarker(GetParam().marked_text);
  ExpectLocatedError(JsonError(marked.text), marked, GetParam().keywords);
}

const BadInput kSyntaxErrors[] = {
    {"TrailingCommaInObject", "{\"a\": 1@,\n}", {"trailing comma before '}'"}},
    {"TrailingCommaInArray", "[1, 2@, ]", {"trailing comma before ']'"}},
    {"MissingComma", "{\"a\": 1\n  @\"b\": 2}", {"unexpected string", "expected ',' or '}'"}},
    {"MissingCommaInArray", "[1 @2]", {"unexpected number", "expected ',' or ']'"}},
    {"MissingColon", "{\"a\" @1}", {"expected ':'"}},
    {"DoubleComma", "[1,@,2]", {"unexpected ','", "expected a value"}},
    {"KeyNotString", "{@1: 2}", {"unexpected number", "key in double quotes"}},
    {"MismatchedBracket", "{\"a\": [1, 2@}", {"unexpected '}'", "expected ',' or ']'"}},
    {"UnterminatedString", "{\"a\": @\"abc", {"unterminated string"}},
    {"LineBreakInString", "[\"ab@\ncd\"]", {"invalid string", "control character"}},
    {"BadEscape", "[\"a\\@q\"]", {"invalid string", "backslash"}},
    {"Comment", "{\n  @// no comments\n}", {"comments are not allowed"}},
    {"SingleQuotes", "{@'a': 1}", {"double quotes"}},
    {"InvalidLiteral", "{\"a\": @tru}", {"invalid value 'tru'"}},
    {"NaN", "[@NaN]", {"'NaN'", "no NaN"}},
    {"BadNumber", "[@-]", {"invalid number"}},
    {"LeadingZero", "[0@1]", {"unexpected number"}},
    {"NumberOverflow", "{\"x\": @1e999}", {"number 1e999 is out of range"}},
    {"Empty", "@", {"unexpected end of file", "expected a value"}},
    {"OnlyWhitespace", "  \n @", {"unexpected end of file"}},
    {"Truncated", "{\"a\": [1, 2@", {"unexpected end of file"}},
    {"TextAfterValue", "{} @x", {"'x' after the JSON value"}},
    {"SecondValue", "{}\n@{}", {"unexpected '{'", "end of file after the JSON value"}},
    {"DuplicateKey", "{\"a\": 1,\n @\"a\": 2}", {"duplicate key \"a\"", "line 1, column 2"}},
    {"DuplicateNestedKey",
     "{\"x\": {\"a\": 1}, \"y\": {\"a\": 1, \"b\": 2, @\"a\": 3}}",
     {"duplicate key \"a\"", "column 23"}},
    {"ErrorAfterMultibyteText", "{\"ünïcödé\": @x}", {"invalid value 'x'"}},
    {"InvalidUtf8", "[\"a@\xff\"]", {"invalid string", "UTF-8"}},
};
INSTANTIATE_TEST_SUITE_P(All, LocatedJsonSyntaxError, ::testing::ValuesIn(kSyntaxErrors), CaseName);

TEST(LocatedJson, SameKeyInDifferentObjectsIsFine) {
  EXPECT_NO_THROW(ParseLocatedJson(R"([{"a": 1}, {"a": 2}, {"b": {"a": 3}, "a": 4}])", kFileName));
}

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

// The documented example refers to a mesh file next to it; give it one.
fs::path ExampleSceneInFolder() {
  const fs::path folder = TestFolder();
  fs::copy_file(fs::path(ADAPTRACE_TEST_DATA) / "scenes" / "example.json", folder / "example.json");
  WriteText(folder / "tetrahedron.obj",
            "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\n"
            "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  return folder / "example.json";
}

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
  const SceneDescription scene = ParseSceneText("{}", kFileName, ".");
  const SceneDescription defaults;
  EXPECT_EQ(scene.name, kFileName);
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
    ExpectSameRender(ParseSceneText(text, kFileName, ".").render, defaults);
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
                                                kFileName, ".");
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
      EXPECT_EQ(ParseSceneText(text, kFileName, ".").render[effect].method,
                *ParseMethod(effect, name));
    }
  }
}

TEST(SceneFile, MaterialNamedDefaultIsTheDefault) {
  const SceneDescription scene = ParseSceneText(
      R"({"materials": {"shiny": {"reflective": 1}, "default": {"diffuse": [0, 0, 1]}},
          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})",
      kFileName, ".");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.spheres[0].material, 1);
}

TEST(SceneFile, DefaultCanBeNamedWithoutDefiningIt) {
  const SceneDescription scene = ParseSceneText(
      R"({"materials": {"red": {"diffuse": [1, 0, 0]}},
          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "default"},
                      {"type": "sphere", "center": [0, 3, 0], "radius": 1}]})",
      kFileName, ".");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[1].name, "default");
  EXPECT_EQ(scene.spheres[0].material, 1);
  EXPECT_EQ(scene.spheres[1].material, 1);
}

TEST(SceneFile, AcceptsGreyColoursAndIntegralFloats) {
  const SceneDescription scene = ParseSceneText(
      R"({"background": 0.25, "image": {"width": 320.0, "height": 2e2}})", kFileName, ".");
  EXPECT_VEC3_EQ(scene.background, Vec3(0.25f));
  EXPECT_EQ(scene.image.width, 320);
  EXPECT_EQ(scene.image.height, 200);
}

TEST(SceneFile, TransformsInlineMeshes) {
  const SceneDescription scene = ParseSceneText(R"({"objects": [{
      "type": "mesh", "positions": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "triangles": [[0, 1, 2]],
      "normals": [[1, 0, 0], [0, 2, 0], [0, 0, 1]],
      "transform": {"translate": [10, 0, 0], "rotate": [0, 0, 90], "scale": [2, 1, 1]}}]})",
                                                kFileName, ".");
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

// ---- Bad scenes ------------------------------------------------------------------------

class BadScene : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadScene, IsRejectedAtTheRightPlace) {
  const MarkedText marked = RemoveMarker(GetParam().marked_text);
  ExpectLocatedError(SceneError(marked.text), marked, GetParam().keywords);
}

#define SPHERE R"("type": "sphere", "center": [0, 0, 0])"
#define MESH3 R"("type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]])"

const BadInput kBadScenes[] = {
    // Keys
    {"UnknownTopLevelKey", R"({@"objets": []})", {"unknown key \"objets\"", "\"objects\"?"}},
    {"UnknownSphereKey",
     R"({"objects": [{)" SPHERE R"(, @"radus": 1}]})",
     {"unknown key \"radus\" in sphere (did you mean \"radius\"?)"}},
    {"UnknownKeyListsTheKnownOnes",
     R"({"camera": {@"zoom": 2}})",
     {"unknown key \"zoom\" in camera", "expected one of \"eye\", \"target\""}},
    {"UnknownMaterialKey",
     R"({"materials": {"red": {@"difuse": 1}}})",
     {"in material \"red\"", "did you mean \"diffuse\"?"}},
    {"UnknownTransformKey",
     R"({"objects": [{)" MESH3
     R"(, "triangles": [[0, 1, 2]], "transform": {@"rotation": [0, 0, 0]}}]})",
     {"unknown key \"rotation\" in transform", "\"rotate\"?"}},
    {"DuplicateKey", "{\"objects\": [],\n @\"objects\": []}", {"duplicate key \"objects\""}},
    // Types
    {"RootNotObject", "@[]", {"must contain a JSON object", "got array"}},
    {"RadiusString",
     R"({"objects": [{)" SPHERE R"(, "radius": @"big"}]})",
     {"\"radius\" must be a number, got string"}},
    {"VectorTooShort",
     R"({"objects": [{"type": "sphere", "center": @[0, 0], "radius": 1}]})",
     {"\"center\" must be an array of 3 numbers, got an array of 2"}},
    {"VectorElementString",
     R"({"objects": [{"type": "sphere", "center": [0, @"1", 0], "radius": 1}]})",
     {"\"center\"[1] must be a number, got string"}},
    {"ObjectsNotArray", R"({"objects": @{}})", {"\"objects\" must be an array, got object"}},
    {"ObjectNotObject", R"({"objects": [@3]})", {"\"objects\"[0] must be an object, got number"}},
    {"CameraNotObject", R"({"camera": @[0, 1, 5]})", {"\"camera\" must be an object, got array"}},
    {"MaterialNotObject",
     R"({"materials": {"red": @[1, 0, 0]}})",
     {"material \"red\" must be an object, got array"}},
    {"TypeNotString", R"({"objects": [{"type": @1}]})", {"\"type\" must be a string, got number"}},
    {"ColourWrongType",
     R"({"ambient": @"white"})",
     {"\"ambient\" must be a colour, [r, g, b] or one number, got string"}},
    {"MaterialReferenceNotString",
     R"({"objects": [{)" SPHERE R"(, "radius": 1, "material": @0}]})",
     {"\"material\" must be a string, got number"}},
    // Required keys and types of things
    {"MissingRadius",
     R"({"objects": [@{)" SPHERE R"(}]})",
     {"sphere is missing required key \"radius\""}},
    {"MissingType",
     R"({"objects": [@{"center": [0, 0, 0]}]})",
     {"object is missing required key \"type\"", "\"sphere\", \"quad\", \"triangle\", \"mesh\""}},
    {"UnknownObjectType",
     R"({"objects": [{"type": @"sphre"}]})",
     {"unknown object type \"sphre\" (did you mean \"sphere\"?)"}},
    {"UnknownLightType",
     R"({"lights": [{"type": @"spot"}]})",
     {"unknown light type \"spot\" (expected one of \"point\", \"quad\")"}},
    {"PointLightWithoutPosition",
     R"({"lights": [@{"type": "point", "intensity": 1}]})",
     {"point light is missing required key \"position\""}},
    {"QuadWithoutEdge",
     R"({"objects": [@{"type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0]}]})",
     {"quad is missing required key \"edge_v\""}},
    // Materials
    {"UndefinedMaterial",
     R"({"materials": {"red": {}}, "objects": [{)" SPHERE R"(, "radius": 1, "material": @"rde"}]})",
     {"undefined material \"rde\" (did you mean \"red\"?)"}},
    {"UndefinedMaterialListsTheDefinedOnes",
     R"({"materials": {"red": {}, "blue": {}}, "objects": [{)" SPHERE
     R"(, "radius": 1, "material": @"chrome"}]})",
     {"undefined material \"chrome\" (defined: \"red\", \"blue\")"}},
    {"UndefinedMaterialWithoutMaterials",
     R"({"objects": [{)" SPHERE R"(, "radius": 1, "material": @"red"}]})",
     {"undefined material \"red\": the scene has no \"materials\""}},
    {"EmptyMaterialName", R"({"materials": {@"": {}}})", {"material name must not be empty"}},
    {"NegativeColourComponent",
     R"({"materials": {"m": {"diffuse": [0.5, @-0.1, 0.5]}}})",
     {"\"diffuse\"[1] must be >= 0, got -0.1"}},
    {"NegativeGrey", R"({"background": @-1})", {"\"background\" must be >= 0, got -1"}},
    {"NegativeShininess",
     R"({"materials": {"m": {"shininess": @-2}}})",
     {"\"shininess\" must be >= 0, got -2"}},
    {"RoughnessAboveOne",
     R"({"materials": {"m": {"roughness": @1.5}}})",
     {"\"roughness\" must be between 0 and 1, got 1.5"}},
    {"ZeroIor", R"({"materials": {"m": {"ior": @0}}})", {"\"ior\" must be > 0, got 0"}},
    // Numbers
    {"NegativeRadius",
     R"({"objects": [{)" SPHERE R"(, "radius": @-1}]})",
     {"\"radius\" must be > 0, got -1"}},
    {"ZeroRadius",
     R"({"objects": [{)" SPHERE R"(, "radius": @0}]})",
     {"\"radius\" must be > 0, got 0"}},
    {"InfiniteNumber",
     R"({"objects": [{)" SPHERE R"(, "radius": @1e999}]})",
     {"number 1e999 is out of range"}},
    {"NumberTooLargeForFloat",
     R"({"objects": [{)" SPHERE R"(, "radius": @1e39}]})",
     {"\"radius\" must be a finite number, got 1e+39"}},
    {"NegativeMaxDepth", R"({"max_depth": @-1})", {"\"max_depth\" must be >= 0, got -1"}},
    {"FractionalMaxDepth",
     R"({"max_depth": @2.5})",
     {"\"max_depth\" must be a whole number, got 2.5"}},
    {"SyntaxErrorInScene", R"({"camera": {"fov": 40@,}})", {"trailing comma"}},
    // Camera
    {"EyeEqualsTarget",
     R"({"camera": {"eye": [1, 2, 3], "target": @[1, 2, 3]}})",
     {"\"eye\" and \"target\" are the same point"}},
    {"ZeroUp", R"({"camera": {"up": @[0, 0, 0]}})", {"camera \"up\" must not be zero-length"}},
    {"UpParallelToView",
     R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": @[0, -2, 0]}})",
     {"\"up\" is parallel to the view direction"}},
    {"DefaultUpParallelToView",
     R"({"camera": {"eye": [0, 5, 0], "target": @[0, 0, 0]}})",
     {"\"up\" is parallel to the view direction"}},
    {"FovTooWide", R"({"camera": {"fov": @180}})", {"\"fov\" must be between 0 and 180 degrees"}},
    {"FovZero", R"({"camera": {"fov": @0}})", {"\"fov\" must be between 0 and 180 degrees"}},
    {"NegativeAperture",
     R"({"camera": {"aperture": @-0.5}})",
     {"\"aperture\" must be >= 0, got -0.5"}},
    {"NegativeFocusDistance",
     R"({"camera": {"focus_distance": @-1}})",
     {"\"focus_distance\" must be >= 0, got -1"}},
    {"ShutterBackwards",
     R"({"camera": {"shutter": @[1, 0]}})",
     {"\"shutter\" must be [open, close] with open <= close, got [1, 0]"}},
    {"ShutterOneNumber",
     R"({"camera": {"shutter": @0.5}})",
     {"\"shutter\" must be an array of 2 numbers [open, close], got number"}},
    // Image
    {"ZeroWidth", R"({"image": {"width": @0}})", {"\"width\" must be >= 1, got 0"}},
    {"NegativeHeight", R"({"image": {"height": @-480}})", {"\"height\" must be >= 1, got -480"}},
    {"HugeWidth", R"({"image": {"width": @40000}})", {"\"width\" must be <= 32768, got 40000"}},
    {"TooManyPixels",
     R"({"image": @{"width": 32768, "height": 16385}})",
     {"image of 32768 x 16385 pixels is too large (at most 268435456 pixels)"}},
    {"FractionalWidth", R"({"image": {"width": @640.5}})", {"\"width\" must be a whole number"}},
    {"WidthString", R"({"image": {"width": @"640"}})", {"\"width\" must be a number, got string"}},
    // Shapes
    {"ParallelQuadEdges",
     R"({"objects": [@{"type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [-2, 0, 0]}]})",
     {"quad is degenerate", "not parallel"}},
    {"ZeroQuadEdge",
     R"({"objects": [@{"type": "quad", "corner": [0, 0, 0], "edge_u": [0, 0, 0], "edge_v": [0, 1, 0]}]})",
     {"quad is degenerate", "non-zero"}},
    {"DegenerateQuadLight",
     R"({"lights": [@{"type": "quad", "corner": [0, 0, 0], "edge_u": [1, 1, 0], "edge_v": [2, 2, 0]}]})",
     {"quad light is degenerate"}},
    {"ZeroAreaTriangle",
     R"({"objects": [{"type": "triangle", "vertices": @[[0, 0, 0], [1, 1, 1], [3, 3, 3]]}]})",
     {"triangle is degenerate (zero area)"}},
    {"TriangleWithFourVertices",
     R"({"objects": [{"type": "triangle", "vertices": @[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]}]})",
     {"\"vertices\" must be an array of 3 points, got an array of 4"}},
    // Meshes
    {"TriangleIndexOutOfRange",
     R"({"objects": [{)" MESH3 R"(, "triangles": [[0, 1, 2], [0, 1, @3]]}]})",
     {"\"triangles\"[1][2] is 3, out of range: the mesh has 3 positions (0 to 2)"}},
    {"NegativeTriangleIndex",
     R"({"objects": [{)" MESH3 R"(, "triangles": [[@-1, 1, 2]]}]})",
     {"\"triangles\"[0][0] must be >= 0, got -1"}},
    {"FractionalTriangleIndex",
     R"({"objects": [{)" MESH3 R"(, "triangles": [[0, @1.5, 2]]}]})",
     {"\"triangles\"[0][1] must be a whole number, got 1.5"}},
    {"TriangleWithTwoIndices",
     R"({"objects": [{)" MESH3 R"(, "triangles": [@[0, 1]]}]})",
     {"\"triangles\"[0] must be an array of 3 position indices, got an array of 2"}},
    {"EmptyPositions",
     R"({"objects": [{"type": "mesh", "positions": @[], "triangles": [[0, 1, 2]]}]})",
     {"mesh \"positions\" must not be empty"}},
    {"EmptyTriangles",
     R"({"objects": [{)" MESH3 R"(, "triangles": @[]}]})",
     {"mesh \"triangles\" must not be empty"}},
    {"MeshWithoutTriangles",
     R"({"objects": [@{)" MESH3 R"(}]})",
     {"mesh is missing required key \"triangles\""}},
    {"MeshWithNothing",
     R"({"objects": [@{"type": "mesh", "material": "m"}]})",
     {"mesh needs either \"file\" or inline \"positions\" and \"triangles\""}},
    {"MeshFileAndPositions",
     R"({"objects": [{"type": "mesh", "file": "a.obj", @"positions": [[0, 0, 0]]}]})",
     {"mesh \"positions\" cannot be combined with \"file\""}},
    {"NormalsCountMismatch",
     R"({"objects": [{)" MESH3 R"(, "triangles": [[0, 1, 2]], "normals": @[[0, 0, 1]]}]})",
     {"\"normals\" must have one normal per position (3), got 1"}},
    {"ZeroNormal",
     R"({"objects": [{)" MESH3
     R"(, "triangles": [[0, 1, 2]], "normals": [[0, 0, 1], @[0, 0, 0], [0, 0, 1]]}]})",
     {"\"normals\"[1] must not be zero-length"}},
    {"ZeroScale",
     R"({"objects": [{)" MESH3 R"(, "triangles": [[0, 1, 2]], "transform": {"scale": @0}}]})",
     {"\"scale\" must not be 0"}},
    {"ZeroScaleComponent",
     R"({"objects": [{)" MESH3
     R"(, "triangles": [[0, 1, 2]], "transform": {"scale": [1, 1, @0]}}]})",
     {"\"scale\"[2] must not be 0"}},
    {"MissingMeshFile",
     R"({"objects": [{"type": "mesh", "file": @"no-such-mesh.obj"}]})",
     {"cannot load mesh \"no-such-mesh.obj\"", "no-such-mesh.obj"}},
    {"EmptyMeshFileName",
     R"({"objects": [{"type": "mesh", "file": @""}]})",
     {"\"file\" must not be empty"}},
    // Render settings
    {"RenderNotObject", R"({"render": @[]})", {"\"render\" must be an object, got array"}},
    {"UnknownRenderEffect",
     R"({"render": {@"shadow": {}}})",
     {"unknown key \"shadow\" in render (did you mean \"shadows\"?)"}},
    {"UnknownRenderEffectListsTheEffects",
     R"({"render": {@"blur": {}}})",
     {"unknown key \"blur\" in render",
      "expected one of \"aa\", \"shadows\", \"glossy\", \"motion\", \"dof\""}},
    {"EffectNotObject",
     R"({"render": {"aa": @"tum"}})",
     {"render.aa must be an object, got string"}},
    {"UnknownEffectKey",
     R"({"render": {"aa": {@"ray": 16}}})",
     {"unknown key \"ray\" in render.aa (did you mean \"rays\"?)"}},
    {"UnknownEffectKeyListsTheKeys",
     R"({"render": {"dof": {"method": "uniform", @"aperture": 0.1}}})",
     {"unknown key \"aperture\" in render.dof (expected one of \"method\", \"rays\")"}},
    {"UnknownMethod",
     R"({"render": {"aa": {"method": @"tmu"}}})",
     {"unknown aa method \"tmu\" (did you mean \"tum\"?)",
      "aa methods are \"none\", \"uniform\", \"stratified\", \"sqm\", \"fum\", \"tum\""}},
    {"UnknownMethodListsTheMethods",
     R"({"render": {"motion": {"method": @"blurry"}}})",
     {"unknown motion method \"blurry\"; motion methods are \"none\", \"uniform\", "
      "\"jittered\", \"adaptive\""}},
    {"MethodOfAnotherEffect",
     R"({"render": {"aa": {"method": @"tpm"}}})",
     {"unknown aa method \"tpm\" (\"tpm\" is a shadows method)", "\"fum\", \"tum\""}},
    {"MethodOfOtherEffects",
     R"({"render": {"shadows": {"method": @"adaptive"}}})",
     {"(\"adaptive\" is a glossy and motion method)",
      "shadows methods are \"hard\", \"uniform\", \"sqm\", \"fpm\", \"tpm\""}},
    {"OffNameOfAnotherEffect",
     R"({"render": {"glossy": {"method": @"none"}}})",
     {"unknown glossy method \"none\"", "\"mirror\", \"uniform\", \"adaptive\""}},
    {"MethodNotString",
     R"({"render": {"dof": {"method": @1}}})",
     {"dof \"method\" must be a string, got number"}},
    {"MethodIsCaseSensitive",
     R"({"render": {"aa": {"method": @"TUM"}}})",
     {"unknown aa method \"TUM\" (did you mean \"tum\"?)"}},
    {"ZeroRays", R"({"render": {"aa": {"rays": @0}}})", {"aa \"rays\" must be >= 1, got 0"}},
    {"NegativeRays",
     R"({"render": {"shadows": {"rays": @-4}}})",
     {"shadows \"rays\" must be >= 1, got -4"}},
    {"TooManyRays",
     R"({"render": {"glossy": {"rays": @1048577}}})",
     {"glossy \"rays\" must be <= 1048576, got 1048577"}},
    {"FractionalRays",
     R"({"render": {"motion": {"rays": @2.5}}})",
     {"motion \"rays\" must be a whole number, got 2.5"}},
    {"RaysString",
     R"({"render": {"dof": {"rays": @"16"}}})",
     {"dof \"rays\" must be a number, got string"}},
    {"NegativeEps",
     R"({"render": {"aa": {"eps": @-0.05}}})",
     {"aa \"eps\" must be >= 0, got -0.05"}},
    {"EpsTooLargeForFloat",
     R"({"render": {"shadows": {"eps": @1e39}}})",
     {"shadows \"eps\" must be a finite number, got 1e+39"}},
    {"EpsOutOfRange", R"({"render": {"glossy": {"eps": @1e999}}})", {"out of range"}},
    {"EpsNull",
     R"({"render": {"motion": {"eps": @null}}})",
     {"motion \"eps\" must be a number, got null"}},
    {"EpsOnDof",
     R"({"render": {"dof": {"method": "uniform", @"eps": 0.05}}})",
     {"\"eps\" does not apply to dof: it has no adaptive method"}},
    {"SqmDepthTooDeep",
     R"({"render": {"aa": {"sqm_depth": @9}}})",
     {"aa \"sqm_depth\" must be <= 8, got 9"}},
    {"NegativeSqmDepth",
     R"({"render": {"shadows": {"sqm_depth": @-1}}})",
     {"shadows \"sqm_depth\" must be >= 0, got -1"}},
    {"FractionalSqmDepth",
     R"({"render": {"aa": {"sqm_depth": @1.5}}})",
     {"aa \"sqm_depth\" must be a whole number, got 1.5"}},
    {"SqmReuseNotBoolean",
     R"({"render": {"aa": {"sqm_reuse": @"false"}}})",
     {"aa \"sqm_reuse\" must be true or false, got string"}},
    {"SqmDepthOnGlossy",
     R"({"render": {"glossy": {"method": "adaptive", @"sqm_depth": 2}}})",
     {"\"sqm_depth\" does not apply to glossy: it has no SQM method (only aa and shadows do)"}},
    {"SqmReuseOnMotion",
     R"({"render": {"motion": {@"sqm_reuse": true}}})",
     {"\"sqm_reuse\" does not apply to motion: it has no SQM method"}},
    {"SqmDepthOnDof",
     R"({"render": {"dof": {@"sqm_depth": 1}}})",
     {"\"sqm_depth\" does not apply to dof"}},
    {"AdaptiveAaWithAdaptiveMotion",
     R"({"render": {"motion": {"method": "adaptive"}, "aa": {"method": @"tum"}}})",
     {"aa tum and motion adaptive cannot be combined"}},
    {"AdaptiveMotionWithAdaptiveAa",
     R"({"render": {"aa": {"method": "sqm"}, "dof": {"method": "uniform"},
                    "motion": {"method": @"adaptive", "rays": 8}}})",
     {"aa sqm and motion adaptive cannot be combined"}},
    {"DuplicateEffect", "{\"render\": {\"aa\": {},\n @\"aa\": {}}}", {"duplicate key \"aa\""}},
};
INSTANTIATE_TEST_SUITE_P(All, BadScene, ::testing::ValuesIn(kBadScenes), CaseName);

// ---- Writing scenes --------------------------------------------------------------------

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
  const SceneDescription original = LoadSceneFile(ExampleSceneInFolder());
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
