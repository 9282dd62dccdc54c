// Ctrl-C and SIGTERM during a real render: it stops quickly, writes the partial image (a
// whole, valid file), exits non-zero; a second signal exits at once.

#include <adaptrace/util/image_io.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "test_support.h"

extern char** environ;

namespace adaptrace {
namespace {

using Clock = std::chrono::steady_clock;

// Starts the CLI with `args`, its standard error going to `log`.
pid_t StartCli(std::vector<std::string> args, const std::filesystem::path& log_file) {
  const std::string log = log_file.string();
  args.insert(args.begin(), ADAPTRACE_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, ADAPTRACE_CLI, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// A render that takes far longer than the test waits: 256 stratified AA rays per pixel
// with 64 soft-shadow rays per point.
pid_t StartLongRender(const std::filesystem::path& folder) {
  return StartCli({"render", "-o", (folder / "partial.png").string(), "--aa", "stratified",
                   "--aa-rays", "256", "--shadows", "uniform", "--shadow-rays", "64", "--width",
                   "320", "--height", "240", "--threads", "2"},
                  folder / "render.log");
}

// Waits for the child to exit; returns its exit code, or -1 after `limit`.
int WaitFor(pid_t pid, std::chrono::seconds limit, double* seconds) {
  const auto start = Clock::now();
  while (Clock::now() - start < limit) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      *seconds = std::chrono::duration<double>(Clock::now() - start).count();
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

bool NoTemporaryFiles(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, StopsSoonAndWritesTheWholePartialImage) {
  const auto folder = testing::FreshFolder("interrupt_" + std::to_string(GetParam()));
  const pid_t pid = StartLongRender(folder);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // well into the render
  ASSERT_EQ(kill(pid, GetParam()), 0);
  double seconds = 0;
  const int code = WaitFor(pid, std::chrono::seconds(30), &seconds);
  EXPECT_EQ(code, 130) << testing::ReadText(folder / "render.log");
  // "Within a second" on an idle machine; the bound here only guards against hangs on a
  // loaded one.
  EXPECT_LT(seconds, 10.0);
  RecordProperty("seconds_to_stop", std::to_string(seconds));
  const std::string log = testing::ReadText(folder / "render.log");
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  const Image partial = ReadPng(folder / "partial.png");  // a whole, readable file
  EXPECT_EQ(partial.width, 320);
  EXPECT_EQ(partial.height, 240);
  int black = 0;
  for (const Rgb& p : partial.pixels) black += p == Rgb(0.0f);
  EXPECT_GT(black, 0) << "the render cannot have finished in 1.5 s";
  EXPECT_LT(black, 320 * 240) << "some tiles were done";
  EXPECT_TRUE(NoTemporaryFiles(folder));
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) {
                           return info.param == SIGINT ? "SIGINT" : "SIGTERM";
                         });

TEST(Interrupt, SecondSignalExitsAtOnceWithoutAFile) {
  const auto folder = testing::FreshFolder("interrupt_twice");
  const pid_t pid = StartLongRender(folder);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  ASSERT_EQ(kill(pid, SIGINT), 0);
  double seconds = 0;
  EXPECT_EQ(WaitFor(pid, std::chrono::seconds(30), &seconds), 130);
  EXPECT_TRUE(NoTemporaryFiles(folder));
  // Either nothing was written yet, or a complete file: never a half one.
  if (std::filesystem::exists(folder / "partial.png")) {
    EXPECT_NO_THROW(ReadPng(folder / "partial.png"));
  }
}

// A comparison whose reference (65536 shadow rays per point) takes minutes.
TEST(Interrupt, ComparisonStopsWithoutAReportOrACachedReference) {
  const auto folder = testing::FreshFolder("interrupt_compare");
  const pid_t pid =
      StartCli({"compare", "builtin:fig5", "--effect", "shadows", "--out",
                (folder / "report").string(), "--cache", (folder / "cache").string(),
                "--reference-rays", "65536", "--width", "160", "--height", "120", "--threads", "2"},
               folder / "compare.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  double seconds = 0;
  const int code = WaitFor(pid, std::chrono::seconds(30), &seconds);
  const std::string log = testing::ReadText(folder / "compare.log");
  EXPECT_EQ(code, 130) << log;
  EXPECT_LT(seconds, 10.0);
  EXPECT_NE(log.find("interrupted: the reference render was interrupted"), std::string::npos)
      << log;
  EXPECT_FALSE(std::filesystem::exists(folder / "report" / "index.html"));
  EXPECT_FALSE(std::filesystem::exists(folder / "report" / "results.json"));
  // A partial reference must never be cached: later comparisons would trust it.
  EXPECT_TRUE(!std::filesystem::exists(folder / "cache") ||
              std::filesystem::is_empty(folder / "cache"));
}

}  // namespace
}  // namespace adaptrace
