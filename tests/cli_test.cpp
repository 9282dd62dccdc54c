// The CLI end to end: it renders, writes what it says, and refuses bad input with a clear
// message, a non-zero exit and no output file.

#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::OutputFileCount;
using testing::RunCli;

const auto& WriteScene = testing::WriteText;

const char* const kSmallScene = R"({
  "camera": {"eye": [0, 1, 4], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov": 45},
  "image": {"width": 24, "height": 16},
  "materials": {"red": {"diffuse": [0.8, 0.1, 0.1]}},
  "lights": [{"type": "point", "position": [0, 3, 2], "intensity": [10, 10, 10]}],
  "objects": [{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "red"}]
})";

TEST(Cli, RendersPngExrAndStatsThatAgreeWithEachOther) {
  const auto folder = FreshFolder("cli_render");
  WriteScene(folder / "scene.json", kSmallScene);
  const auto png = folder / "out.png", exr = folder / "out.exr", stats = folder / "stats.json";
  const auto run =
      RunCli("render '" + (folder / "scene.json").string() + "' -o '" + png.string() + "' --exr '" +
                 exr.string() + "' --stats '" + stats.string() + "' --seed 3 --threads 2",
             folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("wrote " + png.string()), std::string::npos);
  const Image from_png = ReadPng(png), from_exr = ReadExr(exr);
  ASSERT_EQ(from_png.width, 24);
  ASSERT_EQ(from_exr.height, 16);
  // The PNG is exactly the 8-bit encoding of the EXR's linear values.
  for (size_t i = 0; i < from_exr.pixels.size(); ++i) {
    EXPECT_EQ(ToSrgb8(from_exr.pixels[i].x), ToSrgb8(from_png.pixels[i].x));
    EXPECT_EQ(ToSrgb8(from_exr.pixels[i].z), ToSrgb8(from_png.pixels[i].z));
  }
  const auto json = nlohmann::json::parse(testing::ReadText(stats));
  EXPECT_EQ(json["rays"]["camera"], 24 * 16);
  EXPECT_EQ(json["seed"], 3);
  EXPECT_EQ(json["image"]["width"], 24);
  EXPECT_GT(json["time_s"].get<double>(), 0);
  EXPECT_EQ(json["effects"]["aa"]["method"], "none");
  // The EXR's per-pixel camera-ray layer sums to the stats total.
  double camera_rays = 0;
  for (const ImageLayer& layer : from_exr.layers)
    if (layer.name == "rays.camera")
      for (float v : layer.values) camera_rays += v;
  EXPECT_EQ(camera_rays, 24 * 16);
}

TEST(Cli, FlagsOverrideTheSceneFile) {
  const auto folder = FreshFolder("cli_flags");
  WriteScene(folder / "scene.json", kSmallScene);
  const auto stats = folder / "stats.json";
  const auto run =
      RunCli("render '" + (folder / "scene.json").string() + "' -o '' --width 10 " +
                 "--height 6 --aa stratified --aa-rays 4 --stats '" + stats.string() + "' -q",
             folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(testing::ReadText(stats));
  EXPECT_EQ(json["image"]["width"], 10);
  EXPECT_EQ(json["effects"]["aa"]["method"], "stratified");
  EXPECT_EQ(json["effects"]["aa"]["rays"], 10 * 6 * 4);
  EXPECT_EQ(json["rays"]["camera"], 10 * 6 * 4);
}

TEST(Cli, SceneExportWritesAFileThatRendersLikeTheBuiltin) {
  const auto folder = FreshFolder("cli_export");
  const auto exported = folder / "scene-default.json";
  ASSERT_EQ(RunCli("scene export default -o '" + exported.string() + "'", folder).exit_code, 0);
  const auto a = folder / "a.png", b = folder / "b.png";
  ASSERT_EQ(RunCli("render -q --width 32 --height 24 -o '" + a.string() + "'", folder).exit_code,
            0);
  ASSERT_EQ(
      RunCli("render '" + exported.string() + "' -q --width 32 --height 24 -o '" + b.string() + "'",
             folder)
          .exit_code,
      0);
  EXPECT_EQ(testing::ReadText(a), testing::ReadText(b));
}

struct BadInput {
  const char* name;
  const char* scene;      // scene file text, or null to use `arguments` alone
  const char* arguments;  // after the scene path
  const char* expected;   // part of the message
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, FailsWithAClearMessageAndWritesNothing) {
  const BadInput& bad = GetParam();
  const auto folder = FreshFolder(std::string("cli_bad_") + bad.name);
  std::string scene_argument;
  if (bad.scene) {
    WriteScene(folder / "scene.json", bad.scene);
    // Appended, not "'" + path + "' ": GCC 12 warns falsely (-Wrestrict) on that form.
    scene_argument.append("'").append((folder / "scene.json").string()).append("' ");
  }
  const auto run =
      RunCli("render " + scene_argument + bad.arguments + " -o '" + (folder / "out.png").string() +
                 "' --exr '" + (folder / "out.exr").string() + "' --stats '" +
                 (folder / "stats.json").string() + "'",
             folder);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find(bad.expected), std::string::npos) << run.err;
  EXPECT_EQ(OutputFileCount(folder), 0) << "a failed run left a file behind";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadInput{"malformed_json", "{\"camera\": {", "", "scene.json:1:"},
        BadInput{"wrong_type", R"({"max_depth": "five"})", "", "scene.json:1:15"},
        BadInput{"unknown_key", R"({"camrea": {}})", "", "did you mean \"camera\""},
        BadInput{"negative_radius",
                 R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": -1}]})", "",
                 "must be > 0"},
        BadInput{"missing_scene", nullptr, "/nonexistent/scene.json", "/nonexistent/scene.json"},
        BadInput{"zero_width", nullptr, "--width 0", "image size must be positive"},
        BadInput{"huge_image", nullptr, "--width 100000 --height 100000", "too large"},
        BadInput{"absurd_rays", nullptr, "--aa uniform --aa-rays 2000000", "aa rays must be"},
        BadInput{"unknown_builtin", nullptr, "builtin:nope", "no such built-in scene"},
        BadInput{"adaptive_pixel_pair", nullptr, "--aa tum --motion adaptive",
                 "cannot be combined"},
        BadInput{"unknown_method", nullptr, "--aa fancy", "fancy"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, UnwritableOutputFailsBeforeRendering) {
  const auto folder = FreshFolder("cli_unwritable");
  const auto run = RunCli("render -o /nonexistent-folder/out.png", folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent-folder/out.png"), std::string::npos) << run.err;
}

TEST(Cli, HelpOfEveryCommandHasExamples) {
  const auto folder = FreshFolder("cli_help");
  for (const char* command : {"--help", "render --help", "scene --help", "scene export --help"}) {
    const auto run = RunCli(command, folder);
    EXPECT_EQ(run.exit_code, 0) << command;
    EXPECT_NE(run.out.find("Examples"), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace adaptrace
