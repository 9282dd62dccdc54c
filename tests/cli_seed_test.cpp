// --seed on every command that takes one (render, compare, figures): one parser, the same
// message for a negative seed, 2^64 and text that is not a number, and nothing written.

#include <gtest/gtest.h>

#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::OutputFileCount;
using testing::RunCli;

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

// The command line of each command, up to --seed; each would write into `folder`.
std::string CommandBefore(const std::string& command, const std::filesystem::path& folder) {
  if (command == "render")
    return fmt::format("render --width 4 --height 4 -o '{}'", (folder / "out.png").string());
  if (command == "compare")
    return fmt::format(
        "compare builtin:fig5 --effect shadows --width 8 --height 6 --no-cache --out '{}'",
        (folder / "out").string());
  return fmt::format("figures --only fig5 --width 8 --height 6 --no-cache --out '{}'",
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

}  // namespace
}  // namespace adaptrace
