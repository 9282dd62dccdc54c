// The light-sampling and glossy-MIS settings as a user gives them: scene keys (read, written,
// refused with their location), CLI flags, and the stats that report them.
#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::ErrorOf;
using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

TEST(LightSamplingSettings, DefaultsAreSolidAngleAndMis) {
  const RenderSettings settings;
  EXPECT_EQ(settings.light_sampling, LightSampling::kSolidAngle);
  EXPECT_TRUE(settings.glossy_mis);
}

TEST(LightSamplingSettings, SceneKeysAreReadAndWritten) {
  const SceneDescription read = ParseSceneText(
      R"({"render": {"light_sampling": "area", "glossy_mis": false}})", "keys.json", ".");
  EXPECT_EQ(read.render.light_sampling, LightSampling::kArea);
  EXPECT_FALSE(read.render.glossy_mis);
  const SceneDescription again = ParseSceneText(SceneToJson(read), "written.json", ".");
  EXPECT_EQ(again.render.light_sampling, LightSampling::kArea);
  EXPECT_FALSE(again.render.glossy_mis);
}

TEST(LightSamplingSettings, BadSceneValuesAreLocated) {
  EXPECT_EQ(ErrorOf([] {
              ParseSceneText(R"({"render": {"light_sampling": "cosine"}})", "bad.json", ".");
            }),
            "bad.json:1:31: error: unknown light sampling \"cosine\"; light samplings are "
            "\"area\", \"solid-angle\"");
  const std::string not_a_bool =
      ErrorOf([] { ParseSceneText(R"({"render": {"glossy_mis": "on"}})", "bad.json", "."); });
  EXPECT_NE(not_a_bool.find("bad.json:1:27: error:"), std::string::npos) << not_a_bool;
  EXPECT_NE(not_a_bool.find("glossy_mis"), std::string::npos) << not_a_bool;
}

TEST(LightSamplingSettings, FlagsOverrideTheSceneAndReachTheStats) {
  const auto folder = FreshFolder("light_sampling_flags");
  const auto stats = folder / "stats.json";
  const auto run = RunCli(
      "render builtin:glint --width 16 --height 12 -q -o '' --glossy uniform "
      "--glossy-rays 8 --light-sampling area --glossy-mis on --stats '" +
          stats.string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(ReadText(stats));
  EXPECT_EQ(json["settings"]["light_sampling"], "area");
  EXPECT_EQ(json["settings"]["glossy_mis"], true);
  const auto& glossy = json["effects"]["glossy"];
  EXPECT_GT(glossy["light_rays"].get<uint64_t>(), 0u);
  EXPECT_EQ(glossy["lobe_rays"].get<uint64_t>() + glossy["light_rays"].get<uint64_t>(),
            glossy["rays"].get<uint64_t>());
}

TEST(LightSamplingSettings, BadFlagValuesAreRefused) {
  const auto folder = FreshFolder("light_sampling_bad_flags");
  for (const char* flag : {"--light-sampling cosine", "--glossy-mis maybe"}) {
    const auto run = RunCli(std::string("render builtin:fig5 -q -o '' ") + flag, folder);
    EXPECT_NE(run.exit_code, 0) << flag;
    EXPECT_NE(run.err.find(std::string(flag).substr(0, std::string(flag).find(' '))),
              std::string::npos)
        << flag << ": " << run.err;
  }
}

}  // namespace
}  // namespace adaptrace
