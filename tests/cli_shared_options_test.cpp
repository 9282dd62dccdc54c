// The options render, compare and figures share, the same in each: --seed (one parser, the
// same message for a negative seed, 2^64 and text that is not a number, and nothing written)
// and --threads beyond the cores (the threads granted reported, one warning).

#include <adaptrace/render/renderer.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::OutputFileCount;
using testing::RunCli;
namespace fs = std::filesystem;

struct SeedCase {
  const char* name;
  const char* seed;   // shell-quoted
  const char* shown;  // the seed as the message shows it
};

const SeedCase kBadSeeds[] = {
    {"negative", "-1", "-1"},
    {"two_to_the_64", "18446744073709551616", "18446744073709551616"},
    {"far_too_big", "99999999999999999999999", "99999999999999999999999"},
    {"not_a_number", "12abc", "12abc"},
    {"plus_sign", "+5", "+5"},
    {"fraction", "1.5", "1.5"},
    {"empty", "''", ""},
};

// The command line of each command, up to --seed, with the image size `size`; each would
// write into `folder`.
std::string CommandBefore(const std::string& command, const std::filesystem::path& folder,
                          const std::string& size = "--width 8 --height 6") {
  if (command == "render")
    return fmt::format("render {} -o '{}'", size, (folder / "out.png").string());
  if (command == "compare")
    return fmt::format("compare builtin:fig5 --effect shadows {} --no-cache --out '{}'", size,
                       (folder / "out").string());
  return fmt::format("figures --only fig5 {} --no-cache --out '{}'", size,
                     (folder / "out").string());
}

class CliSeed : public ::testing::TestWithParam<std::tuple<std::string, SeedCase>> {};

TEST_P(CliSeed, IsRefusedWithTheSameMessageAndNothingWritten) {
  const auto& [command, bad] = GetParam();
  const auto folder = FreshFolder("cli_seed_" + command + "_" + bad.name);
  const auto run = RunCli(CommandBefore(command, folder) + " --seed " + bad.seed, folder);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const std::string expected = std::string("adaptrace: error: --seed ") + bad.shown +
                               ": expected a whole number from 0 to 18446744073709551615 "
                               "(2^64 - 1)\n";
  EXPECT_EQ(run.err, expected);
  EXPECT_EQ(OutputFileCount(folder), 0) << "a refused seed left a file or folder behind";
}

INSTANTIATE_TEST_SUITE_P(Commands, CliSeed,
                         ::testing::Combine(::testing::Values("render", "compare", "figures"),
                                            ::testing::ValuesIn(kBadSeeds)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param).name;
                         });

// The largest seed is a seed like any other, and the stats record it exactly.
TEST(CliSeed, TheLargestSeedIsAccepted) {
  const auto folder = FreshFolder("cli_seed_largest");
  const auto run = RunCli("render --width 4 --height 4 -q -o '' --stats '" +
                              (folder / "stats.json").string() + "' --seed 18446744073709551615",
                          folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(testing::ReadText(folder / "stats.json").find("\"seed\": 18446744073709551615"),
            std::string::npos);
}

// The help of each command says what a seed may be.
TEST(CliSeed, HelpGivesTheRange) {
  const auto folder = FreshFolder("cli_seed_help");
  for (const char* command : {"render", "compare", "figures"}) {
    const auto run = RunCli(std::string(command) + " --help", folder);
    EXPECT_EQ(run.exit_code, 0) << command;
    EXPECT_NE(run.out.find("0 to 2^64 - 1"), std::string::npos) << command << ":\n" << run.out;
  }
}

// --width and --height are blamed on themselves, not on the scene whose size they override.
class CliSizeFlag : public ::testing::TestWithParam<std::string> {};

TEST_P(CliSizeFlag, ABadSizeNamesTheFlag) {
  const std::string& command = GetParam();
  const struct {
    const char* flags;
    const char* expected;
  } cases[] = {
      {"--width -5", "adaptrace: error: --width -5: the image size must be positive"},
      {"--height 0", "adaptrace: error: --height 0: the image size must be positive"},
      {"--width 40000", "adaptrace: error: --width 40000: the image size is too large"},
      {"--width 30000 --height 30000", "adaptrace: error: --width/--height: image size"},
  };
  for (const auto& bad : cases) {
    const auto folder = FreshFolder("cli_size_" + command);
    const auto run = RunCli(CommandBefore(command, folder, bad.flags), folder);
    EXPECT_EQ(run.exit_code, 1) << bad.flags;
    EXPECT_EQ(run.err.rfind(bad.expected, 0), 0u) << bad.flags << ":\n" << run.err;
    EXPECT_EQ(OutputFileCount(folder), 0) << bad.flags;
  }
}

INSTANTIATE_TEST_SUITE_P(Commands, CliSizeFlag, ::testing::Values("render", "compare", "figures"));

// A comparison and the figures asked for more threads than there are: the report states the
// threads that ran, and adaptrace (not TBB) warns once.
TEST(CliThreads, ComparisonsReportTheThreadsGranted) {
  const int asked = 4096, granted = AvailableThreads();
  ASSERT_LT(granted, asked);
  const std::string warning = fmt::format(
      "adaptrace: warning: --threads {} asked, {} granted ({} cores)", asked, granted, granted);
  for (const std::string command : {"compare", "figures"}) {
    const auto folder = FreshFolder("cli_threads_" + command);
    const auto run = RunCli(
        fmt::format("{} --reference-rays 4 -q --threads {}", CommandBefore(command, folder), asked),
        folder);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ASSERT_NE(run.err.find(warning), std::string::npos) << command << ":\n" << run.err;
    EXPECT_EQ(run.err.find(warning, run.err.find(warning) + 1), std::string::npos) << "twice";
    EXPECT_EQ(run.err.find("TBB"), std::string::npos) << run.err;
    const fs::path results = command == "compare" ? folder / "out" / "results.json"
                                                  : folder / "out" / "fig5" / "results.json";
    const auto json = nlohmann::json::parse(testing::ReadText(results));
    EXPECT_EQ(json["threads"], granted) << command;
  }
}

}  // namespace
}  // namespace adaptrace
