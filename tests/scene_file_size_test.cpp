// Scene files too large for memory, or endless (/dev/zero, a FIFO), are refused once the
// limit is reached, naming the file and how far it got; Ctrl-C ends a load that waits for
// input; "-" reads the scene from standard input.

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "test_support.h"

extern char** environ;

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using testing::FreshFolder;

using testing::ErrorOf;

struct ShellRun {
  int status = -1;     // the exit status, -1 if the command did not exit
  std::string output;  // stdout and stderr
};

// Runs a shell command with its stderr merged into the captured stdout.
ShellRun RunShell(const std::string& command) {
  ShellRun run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  while (const size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

TEST(SceneFileSize, TheLimitFollowsTheMemoryBudget) {
  EXPECT_EQ(MaxSceneTextBytes(64 * 3000000), 3000000u);
  EXPECT_EQ(MaxSceneTextBytes(~uint64_t{0}), kMaxSceneFileBytes);
  EXPECT_EQ(MaxSceneTextBytes(100), kMinSceneFileBytes);
}

TEST(SceneFileSize, AFileOverTheLimitIsRefusedBeforeReading) {
  const fs::path folder = FreshFolder("scene_size_file");
  const fs::path scene = folder / "big.json";
  std::ofstream(scene) << "{\"objects\": []" << std::string(5000, ' ') << "}";
  const std::string message = ErrorOf([&] { ReadSceneText(scene, 4096, 64 * 4096); });
  EXPECT_TRUE(message.starts_with(scene.string() + ": error: the scene file is too large: "))
      << message;
  EXPECT_NE(message.find("at most 4.0 KiB here"), std::string::npos) << message;
  EXPECT_EQ(ReadSceneText(scene, 6000, 0).size(), 5015u);
}

TEST(SceneFileSize, AnEndlessDeviceStopsAtTheLimit) {
  const std::string message = ErrorOf([&] { ReadSceneText("/dev/zero", 3 << 20, 0); });
  EXPECT_EQ(message.rfind("/dev/zero: error: the scene file is too large: more than 3.0 MiB "
                          "read without reaching its end",
                          0),
            0u)
      << message;
}

TEST(SceneFileSize, AFifoIsReadUpToTheLimit) {
  const fs::path folder = FreshFolder("scene_size_fifo");
  const fs::path fifo = folder / "scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    // The reader closes its end early: this thread's writes then fail with EPIPE instead of
    // a SIGPIPE that would end the test program.
    sigset_t pipe_signal;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    const std::string block(4096, ' ');
    for (int i = 0; i < 1000 && ::write(fd, block.data(), block.size()) > 0; ++i) {
    }
    ::close(fd);
  });
  const std::string message = ErrorOf([&] { ReadSceneText(fifo, 100000, 0); });
  writer.join();
  EXPECT_NE(message.find("more than 97.7 KiB read without reaching its end"), std::string::npos)
      << message;
}

TEST(SceneFileSize, TheCliRefusesABigSceneOverASmallBudget) {
  const fs::path folder = FreshFolder("scene_size_cli");
  const fs::path scene = folder / "scene-big.json";
  std::ofstream(scene) << "{" << std::string(3 << 20, ' ') << "}";
  const std::string render =
      fmt::format("'{}' render '{}' --width 8 --height 6 -q -o ''", ADAPTRACE_CLI, scene.string());
  EXPECT_EQ(RunShell(render).status, 0);
  // 128 MiB of memory allows 2 MiB of text.
  const ShellRun run = RunShell("ADAPTRACE_MEMORY_LIMIT=128M " + render);
  EXPECT_EQ(run.status, 1);
  EXPECT_TRUE(run.output.starts_with("adaptrace: error: " + scene.string() +
                                     ": the scene file is too large: 3.0 MiB, and a "
                                     "scene may be at most 2.0 MiB here"))
      << run.output;
}

TEST(SceneFileSize, CtrlCStopsALoadWaitingOnAFifo) {
  const fs::path folder = FreshFolder("scene_size_interrupt");
  const fs::path fifo = folder / "scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::string cli = ADAPTRACE_CLI, render = "render", scene = fifo.string(), o = "-o", none;
  char* argv[] = {cli.data(), render.data(), scene.data(), o.data(), none.data(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, cli.c_str(), &actions, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Opening the writing end waits until adaptrace has opened the FIFO to read the scene.
  const int fd = ::open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "{", 1), 1);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ::close(fd);
  EXPECT_TRUE((WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) ||
              (WIFEXITED(status) && WEXITSTATUS(status) == 130))
      << status;
}

TEST(SceneFileSize, DashReadsTheSceneFromStandardInput) {
  const fs::path folder = FreshFolder("scene_stdin");
  const fs::path good = folder / "good.json", bad = folder / "bad.json";
  std::ofstream(good) << R"({"image": {"width": 8, "height": 6}})";
  std::ofstream(bad) << "{\"objects\": [{\"type\": \"sphere\", \"radius\": 1}]}";
  const std::string render = fmt::format("'{}' render - -q -o ''", ADAPTRACE_CLI);
  const ShellRun accepted = RunShell(fmt::format("{} --stats - < '{}'", render, good.string()));
  EXPECT_EQ(accepted.status, 0) << accepted.output;
  EXPECT_NE(accepted.output.find("\"scene\": \"<stdin>\""), std::string::npos) << accepted.output;
  const ShellRun refused = RunShell(fmt::format("{} < '{}'", render, bad.string()));
  EXPECT_EQ(refused.status, 1);
  EXPECT_EQ(refused.output,
            "adaptrace: error: <stdin>:1:14: sphere is missing required key \"center\"\n");
}

}  // namespace
}  // namespace adaptrace
