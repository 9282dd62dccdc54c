// `mpirun -np K adaptrace render ...` (docs/distributed.md): the same PNG and EXR bytes and
// the same counts as one process, for a uniform and an adaptive method of every effect, with
// 2 and 3 ranks. Skipped when mpirun is not installed or the build has no MPI.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mpi_support.h"

namespace adaptrace {
namespace {

using testing::ReadText;

// The stats that must agree with one process: all but the times, the threads and who
// rendered which tiles.
nlohmann::json Counts(const std::filesystem::path& stats_file) {
  nlohmann::json stats = nlohmann::json::parse(ReadText(stats_file));
  for (const char* key :
       {"time_s", "mrays_per_s", "threads", "processes", "tiles_per_process", "gather"})
    stats.erase(key);
  for (auto& [name, effect] : stats["effects"].items()) {
    effect.erase("time_s");
    effect.erase("self_time_s");
  }
  return stats;
}

std::string Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Case {
  const char* name;
  const char* scene;  // "lens" for the default scene with an aperture
  const char* flags;
  // 64x48 makes the nested auto effects' pilot the whole image; 128x96 a grid of one pixel
  // in 3x3 (render/nested_passes.h), whose threshold the root shares.
  const char* size = "--width 64 --height 48";
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class MpiBitIdentical : public ::testing::TestWithParam<Case> {};

TEST_P(MpiBitIdentical, SameBytesAndCountsAsOneProcess) {
  MPI_TEST_PRECONDITIONS();
  const Case c = GetParam();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  std::string scene = c.scene;
  if (scene == "lens") scene = testing::LensScene(folder).string();
  const auto outputs = [&](const std::string& tag) {
    const std::filesystem::path base = folder / tag;
    return fmt::format("-o '{0}.png' --exr '{0}.exr' --stats '{0}.json'", base.string());
  };
  const std::string common =
      fmt::format("render '{}' {} {} --tile-size 8 --seed 3", scene, c.flags, c.size);
  const testing::CliRun one = testing::RunCli(common + " --threads 2 " + outputs("one"), folder);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const nlohmann::json one_stats = nlohmann::json::parse(ReadText(folder / "one.json"));
  EXPECT_EQ(one_stats["processes"], 1);
  EXPECT_EQ(one_stats["tiles_per_process"].size(), 1u);
  for (int ranks : {2, 3}) {
    const std::string tag = fmt::format("np{}", ranks);
    const testing::CliRun run =
        testing::RunMpi(ranks, common + " --threads 1 " + outputs(tag), folder);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(Bytes(folder / (tag + ".png")), Bytes(folder / "one.png")) << tag;
    EXPECT_EQ(Bytes(folder / (tag + ".exr")), Bytes(folder / "one.exr")) << tag;
    EXPECT_EQ(Counts(folder / (tag + ".json")), Counts(folder / "one.json")) << tag;
    // Who rendered what: every rank is named, and every tile was rendered at least once.
    const nlohmann::json stats = nlohmann::json::parse(ReadText(folder / (tag + ".json")));
    EXPECT_EQ(stats["processes"], ranks);
    ASSERT_EQ(stats["tiles_per_process"].size(), static_cast<size_t>(ranks));
    uint64_t tiles = 0;
    for (const auto& n : stats["tiles_per_process"]) tiles += n.get<uint64_t>();
    EXPECT_GE(tiles, 48u) << stats["tiles_per_process"];  // 64x48 in tiles of 8
    // One summary line, from the root.
    EXPECT_EQ(testing::Occurrences(run.err, fmt::format("in {} processes", ranks)), 1u) << run.err;
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryEffect, MpiBitIdentical,
    ::testing::Values(Case{"aa_uniform", "builtin:fig3", "--aa uniform --aa-rays 16"},
                      Case{"aa_tum", "builtin:fig3", "--aa tum --aa-rays 16"},
                      Case{"aa_auto", "builtin:fig3", "--aa auto"},
                      Case{"shadows_uniform", "builtin:fig5", "--shadows uniform --shadow-rays 16"},
                      Case{"shadows_tpm", "builtin:fig5", "--shadows tpm --shadow-rays 32"},
                      Case{"shadows_auto", "builtin:fig5", "--shadows auto"},
                      Case{"shadows_auto_pilot", "builtin:fig5",
                           "--shadows auto --target-error 1e-5", "--width 128 --height 96"},
                      Case{"glossy_uniform", "builtin:fig7", "--glossy uniform --glossy-rays 16"},
                      Case{"glossy_auto", "builtin:fig7", "--glossy auto --target-error 1e-5"},
                      Case{"glossy_adaptive", "builtin:fig7", "--glossy adaptive --glossy-rays 32"},
                      Case{"motion_uniform", "builtin:fig8", "--motion uniform --motion-rays 8"},
                      Case{"motion_adaptive", "builtin:fig8", "--motion adaptive --motion-rays 16"},
                      Case{"motion_auto", "builtin:fig8", "--motion auto"},
                      Case{"dof_uniform", "lens", "--dof uniform --dof-rays 8"},
                      Case{"dof_auto", "lens", "--aa uniform --dof auto"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace adaptrace
