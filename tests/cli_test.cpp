// The CLI end to end: it renders, writes what it says, and refuses bad input with a clear
// message, a non-zero exit and no output file.

#include <adaptrace/render/renderer.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>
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

// Any scene file exports, its meshes written inline; the export renders the same image.
TEST(Cli, SceneExportTakesASceneFileAndWritesItsMeshesInline) {
  const auto folder = FreshFolder("cli_export_file");
  std::ofstream(folder / "scene-tri.obj") << "v -1 0 0\nv 1 0 0\nv 0 1.5 0\nf 1 2 3\n";
  WriteScene(folder / "scene.json", R"({
    "camera": {"eye": [0, 0.7, 4], "target": [0, 0.7, 0]},
    "image": {"width": 16, "height": 12},
    "lights": [{"type": "point", "position": [0, 3, 3], "intensity": [9, 9, 9]}],
    "objects": [{"type": "mesh", "file": "scene-tri.obj"}]})");
  const auto exported = folder / "scene-exported.json";
  const auto run = RunCli(
      "scene export '" + (folder / "scene.json").string() + "' -o '" + exported.string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("adaptrace: wrote " + exported.string()), std::string::npos)
      << "on stdout, as render's";
  EXPECT_NE(run.err.find("written inline (1 triangles, 3 vertices)"), std::string::npos) << run.err;
  const auto json = nlohmann::json::parse(testing::ReadText(exported));
  ASSERT_EQ(json["objects"].size(), 1u);
  EXPECT_FALSE(json["objects"][0].contains("file"));
  EXPECT_EQ(json["objects"][0]["triangles"].size(), 1u);
  const auto a = folder / "a.png", b = folder / "b.png";
  ASSERT_EQ(
      RunCli("render -q '" + (folder / "scene.json").string() + "' -o '" + a.string() + "'", folder)
          .exit_code,
      0);
  ASSERT_EQ(
      RunCli("render -q '" + exported.string() + "' -o '" + b.string() + "'", folder).exit_code, 0);
  EXPECT_EQ(testing::ReadText(a), testing::ReadText(b));
  // builtin:NAME works as well as the bare name.
  EXPECT_EQ(RunCli("scene export builtin:fig3", folder).exit_code, 0);
}

// --frame: a sphere the camera looks past comes into view; the summary gives the bounds.
TEST(Cli, FrameBringsTheSceneIntoView) {
  const auto folder = FreshFolder("cli_frame");
  WriteScene(folder / "scene.json", R"({
    "camera": {"eye": [0, 0, 0], "target": [0, 0, -1]},
    "image": {"width": 20, "height": 16},
    "materials": {"red": {"diffuse": [0.8, 0.1, 0.1]}},
    "lights": [{"type": "point", "position": [40, 10, 10], "intensity": [900, 900, 900]}],
    "objects": [{"type": "sphere", "center": [40, 1, 2], "radius": 2, "material": "red"}]})");
  const auto lit_pixels = [&](const std::string& flags) {
    const auto png = folder / "out.png";
    const auto run = RunCli(
        "render '" + (folder / "scene.json").string() + "' " + flags + " -o '" + png.string() + "'",
        folder);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    int lit = 0;
    for (const Rgb& p : ReadPng(png).pixels) lit += p.x > 0.05f;
    return std::pair{lit, run.err};
  };
  const auto [before, plain_err] = lit_pixels("");
  EXPECT_EQ(before, 0) << "the sphere is out of view";
  EXPECT_NE(plain_err.find("bounds  [38, -1, 0] to [42, 3, 4]"), std::string::npos) << plain_err;
  const auto [after, framed_err] = lit_pixels("--frame");
  EXPECT_GT(after, 30) << framed_err;
  EXPECT_NE(framed_err.find("framed  eye ["), std::string::npos) << framed_err;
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
        BadInput{"negative_width", nullptr, "--width -5",
                 "adaptrace: error: --width -5: the image size must be positive"},
        BadInput{"negative_height", nullptr, "--height -5", "--height -5"},
        BadInput{"negative_seed", nullptr, "--seed -1",
                 "adaptrace: error: --seed -1: expected a whole number from 0 to "
                 "18446744073709551615"},
        BadInput{"seed_2_to_the_64", nullptr, "--seed 18446744073709551616",
                 "--seed 18446744073709551616: expected a whole number"},
        BadInput{"seed_not_a_number", nullptr, "--seed 12abc", "--seed 12abc"},
        BadInput{"bad_memory_limit", nullptr, "--memory-limit lots", "--memory-limit lots"},
        BadInput{"huge_image", nullptr, "--width 100000 --height 100000", "too large"},
        BadInput{"absurd_rays", nullptr, "--aa uniform --aa-rays 2000000", "aa rays must be"},
        BadInput{"unknown_builtin", nullptr, "builtin:nope", "no such built-in scene"},
        BadInput{"adaptive_pixel_pair", nullptr, "--aa tum --motion adaptive",
                 "cannot be combined"},
        BadInput{"unknown_method", nullptr, "--aa fancy", "fancy"}),
    [](const auto& info) { return std::string(info.param.name); });

// Two outputs naming one file would overwrite each other: refused before rendering.
TEST(Cli, TwoOutputsNamingTheSameFileAreRefused) {
  const auto folder = FreshFolder("cli_same_output");
  const std::string x = (folder / "x.png").string();
  const std::string cases[] = {
      "-o '" + x + "' --exr '" + x + "'",
      "-o '" + x + "' --stats '" + (folder / "." / "x.png").string() + "'",
      // --heatmap h.png writes h-aa.png, h-aa-overlay.png, h-combined.png
      "-o '" + (folder / "h-aa.png").string() + "' --aa tum --heatmap '" +
          (folder / "h.png").string() + "'",
      "-o '' --exr '" + (folder / "h-combined.png").string() + "' --heatmap '" +
          (folder / "h.png").string() + "'",
  };
  for (const std::string& outputs : cases) {
    const auto run = RunCli("render --width 8 --height 6 " + outputs, folder);
    EXPECT_EQ(run.exit_code, 1) << outputs;
    EXPECT_EQ(run.err.rfind("adaptrace: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find("are the same file"), std::string::npos) << run.err;
    EXPECT_EQ(OutputFileCount(folder), 0) << outputs;
  }
  // A symlink to another output is the same file too.
  std::filesystem::create_symlink(folder / "target.png", folder / "link.png");
  const auto run = RunCli("render --width 8 --height 6 -o '" + (folder / "target.png").string() +
                              "' --exr '" + (folder / "link.png").string() + "'",
                          folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("are the same file"), std::string::npos) << run.err;
}

// Every error the CLI prints starts with "adaptrace: error: ": render's, diff's, write
// errors, located scene errors and CLI11's usage errors alike.
TEST(Cli, EveryErrorStartsWithThePrefix) {
  const auto folder = FreshFolder("cli_error_prefix");
  WriteScene(folder / "scene-bad.json", R"({"max_depth": "five"})");
  const std::string cases[] = {
      "diff '" + (folder / "missing.png").string() + "' '" + (folder / "missing2.png").string() +
          "'",
      "render --width 8 --height 6 -o /nonexistent-folder/out.png",
      "render '" + (folder / "scene-bad.json").string() + "'",
      "render --aa fancy",
      "render --no-such-option",
      "scene export nope",
  };
  for (const std::string& command : cases) {
    const auto run = RunCli(command, folder);
    EXPECT_NE(run.exit_code, 0) << command;
    EXPECT_EQ(run.err.rfind("adaptrace: error: ", 0), 0u) << command << ":\n" << run.err;
  }
  // A located error keeps its location after the prefix.
  const auto run = RunCli("render '" + (folder / "scene-bad.json").string() + "'", folder);
  EXPECT_NE(run.err.find("adaptrace: error: " + (folder / "scene-bad.json").string() + ":1:15: "),
            std::string::npos)
      << run.err;
}

// More threads than TBB grants: the stats and summary give the threads that ran, one
// warning in our words, and none of TBB's.
TEST(Cli, ThreadsBeyondTheCoresReportWhatWasGranted) {
  const auto folder = FreshFolder("cli_threads");
  const auto stats = folder / "stats.json";
  const int asked = 4096;
  const auto run = RunCli(fmt::format("render --width 16 --height 12 --threads {} -o '' "
                                      "--stats '{}'",
                                      asked, stats.string()),
                          folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const int granted = AvailableThreads();
  ASSERT_LT(granted, asked);
  const auto json = nlohmann::json::parse(testing::ReadText(stats));
  EXPECT_EQ(json["threads"], granted);
  EXPECT_NE(run.err.find(fmt::format("on {} threads", granted)), std::string::npos) << run.err;
  const std::string warning = fmt::format(
      "adaptrace: warning: --threads {} asked, {} granted ({} cores)", asked, granted, granted);
  ASSERT_NE(run.err.find(warning), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(warning, run.err.find(warning) + 1), std::string::npos) << "twice";
  EXPECT_EQ(run.err.find("TBB"), std::string::npos) << run.err;
  // Within what TBB grants: no warning.
  const auto one = RunCli("render --width 16 --height 12 --threads 1 -o '' -q", folder);
  EXPECT_EQ(one.err.find("warning"), std::string::npos) << one.err;
}

// --dof with a pinhole camera spends its rays on identical samples: said, and rendered.
TEST(Cli, DofWithApertureZeroWarns) {
  const auto folder = FreshFolder("cli_dof_warning");
  WriteScene(folder / "scene.json", kSmallScene);
  const auto run = RunCli(
      "render '" + (folder / "scene.json").string() + "' --dof uniform --dof-rays 4 -o '' -q",
      folder);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("adaptrace: warning: --dof uniform with the camera's aperture 0"),
            std::string::npos)
      << run.err;
  const auto none = RunCli("render '" + (folder / "scene.json").string() + "' -o '' -q", folder);
  EXPECT_EQ(none.err.find("warning"), std::string::npos) << none.err;
}

// "(SQM: see the depth)" only on the effects that have SQM.
TEST(Cli, RenderHelpMentionsSqmOnlyWhereItApplies) {
  const auto run = RunCli("render --help", FreshFolder("cli_help_sqm"));
  ASSERT_EQ(run.exit_code, 0);
  for (const char* option :
       {"--aa-rays", "--shadow-rays", "--glossy-rays", "--motion-rays", "--dof-rays"}) {
    const size_t at = run.out.find(option);
    ASSERT_NE(at, std::string::npos) << option;
    const std::string line = run.out.substr(at, run.out.find('\n', at) - at);
    const bool sqm = std::string(option) == "--aa-rays" || std::string(option) == "--shadow-rays";
    EXPECT_EQ(line.find("SQM") != std::string::npos, sqm) << line;
  }
}

// --memory-limit replaces the default budget (half of MemAvailable) and the environment's.
TEST(Cli, MemoryLimitOptionRefusesAndAllows) {
  const auto folder = FreshFolder("cli_memory_limit");
  const auto refused = RunCli("render --width 1000 --height 1000 --memory-limit 1M -o '" +
                                  (folder / "out.png").string() + "'",
                              folder);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("the memory budget is 1.0 MiB (--memory-limit)"), std::string::npos)
      << refused.err;
  EXPECT_EQ(OutputFileCount(folder), 0);
  const auto allowed = RunCli(
      "render --width 8 --height 6 --memory-limit 1G -q -o '" + (folder / "out.png").string() + "'",
      folder);
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
}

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
