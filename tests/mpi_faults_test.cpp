// Faults under `mpirun` (docs/distributed.md): a killed rank ends the job with an error, no
// hang; so does a rank that falls silent; SIGINT to mpirun writes the root's partial image, as
// Ctrl-C does for one process; bad input is reported once, by the root, and the job exits non-zero.

#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>

#include "mpi_support.h"

namespace adaptrace {
namespace {

using namespace std::chrono_literals;

// A render far longer than the tests wait: 320x240 at 256 AA rays and 64 shadow rays.
std::vector<std::string> LongRender(int ranks, const std::filesystem::path& png) {
  std::vector<std::string> args = testing::MpirunArguments(ranks);
  for (const char* a :
       {"render", "--aa", "stratified", "--aa-rays", "256", "--shadows", "uniform", "--shadow-rays",
        "64", "--width", "320", "--height", "240", "--threads", "1", "-o"})
    args.push_back(a);
  args.push_back(png.string());
  return args;
}

// Waits until mpirun's child with rank `rank` exists (at most 20 s); its pid, or -1.
pid_t WaitForRank(pid_t mpirun, int rank) {
  for (int i = 0; i < 400; ++i) {
    const pid_t pid = testing::RankPid(mpirun, rank);
    if (pid > 0) return pid;
    std::this_thread::sleep_for(50ms);
  }
  return -1;
}

TEST(MpiFaults, AKilledRankEndsTheJobWithAnError) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const pid_t mpirun = testing::Spawn(LongRender(3, folder / "out.png"), folder / "mpirun.log");
  ASSERT_GT(mpirun, 0);
  const pid_t victim = WaitForRank(mpirun, 2);
  ASSERT_GT(victim, 0) << testing::ReadText(folder / "mpirun.log");
  std::this_thread::sleep_for(2s);  // into the render
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  double seconds = 0;
  const int code = testing::WaitForExit(mpirun, 60s, &seconds);
  const std::string log = testing::ReadText(folder / "mpirun.log");
  ASSERT_NE(code, -1) << "the job did not end within 60 s of the kill:\n" << log;
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("rank 2"), std::string::npos) << log;
  EXPECT_NE(log.find("signal 9"), std::string::npos) << log;
  RecordProperty("seconds_to_end_after_the_kill", std::to_string(seconds));
}

// A rank that hangs without dying (stopped: mpirun sees nothing wrong) is declared lost by
// the root after 10 s without a heartbeat, and the job ends with that error.
TEST(MpiFaults, ASilentRankIsDeclaredLost) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const pid_t mpirun = testing::Spawn(LongRender(3, folder / "out.png"), folder / "mpirun.log");
  ASSERT_GT(mpirun, 0);
  const pid_t victim = WaitForRank(mpirun, 2);
  ASSERT_GT(victim, 0) << testing::ReadText(folder / "mpirun.log");
  std::this_thread::sleep_for(2s);  // into the render
  ASSERT_EQ(kill(victim, SIGSTOP), 0);
  double seconds = 0;
  const int code = testing::WaitForExit(mpirun, 90s, &seconds);
  kill(victim, SIGKILL);  // in case it outlived the job
  const std::string log = testing::ReadText(folder / "mpirun.log");
  ASSERT_NE(code, -1) << "the job did not end within 90 s of the stop:\n" << log;
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("adaptrace: error: rank 0: rank 2 sent nothing for 10 s"), std::string::npos)
      << log;
}

TEST(MpiFaults, SigintToMpirunWritesThePartialImage) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const std::filesystem::path png = folder / "partial.png";
  const pid_t mpirun = testing::Spawn(LongRender(2, png), folder / "mpirun.log");
  ASSERT_GT(mpirun, 0);
  ASSERT_GT(WaitForRank(mpirun, 1), 0) << testing::ReadText(folder / "mpirun.log");
  std::this_thread::sleep_for(3s);  // into the render
  ASSERT_EQ(kill(mpirun, SIGINT), 0);
  double seconds = 0;
  const int code = testing::WaitForExit(mpirun, 60s, &seconds);
  const std::string log = testing::ReadText(folder / "mpirun.log");
  ASSERT_NE(code, -1) << "the job did not end within 60 s of SIGINT:\n" << log;
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("adaptrace: interrupted: "), std::string::npos) << log;
  ASSERT_TRUE(std::filesystem::exists(png)) << log;
  const Image image = ReadPng(png);
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 240);
}

TEST(MpiFaults, ABadSceneIsReportedOnceAndEveryRankFails) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const std::filesystem::path scene = folder / "scene-bad.json";
  testing::WriteText(
      scene, "{\n  \"image\": {\"width\": 8, \"height\": 8},\n  \"max_depth\": \"five\"\n}\n");
  const std::string located = "adaptrace: error: " + scene.string() + ":3:";
  for (int ranks : {2, 3}) {
    const testing::CliRun run = testing::RunMpi(
        ranks, fmt::format("render '{}' -o '{}'", scene.string(), (folder / "out.png").string()),
        folder);
    EXPECT_NE(run.exit_code, 0) << run.err;
    EXPECT_NE(run.exit_code, 124) << "timed out:\n" << run.err;
    EXPECT_EQ(testing::Occurrences(run.err, "adaptrace: error: "), 1u) << run.err;
    EXPECT_EQ(testing::Occurrences(run.err, located), 1u) << run.err;
    EXPECT_FALSE(std::filesystem::exists(folder / "out.png"));
  }
}

TEST(MpiFaults, ABadOptionIsReportedOnce) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const testing::CliRun run = testing::RunMpi(3, "render --aa fancy", folder);
  EXPECT_NE(run.exit_code, 0) << run.err;
  EXPECT_NE(run.exit_code, 124) << "timed out:\n" << run.err;
  EXPECT_EQ(testing::Occurrences(run.err, "adaptrace: error: "), 1u) << run.err;
}

}  // namespace
}  // namespace adaptrace
