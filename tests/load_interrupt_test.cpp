// Ctrl-C while a scene loads (a real signal to the CLI): it exits at once with status 130 and
// "interrupted while loading", writing no output and no temporary file; and the status line
// a long load shows on a terminal, which stays silent otherwise.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "test_support.h"

extern char** environ;

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kLoadInterrupted =
    "adaptrace: interrupted while loading the scene; nothing written";

// Starts the CLI with `args`, its standard error opened on `stderr_path` (a file or a
// terminal's slave side).
pid_t StartCli(std::vector<std::string> args, const std::string& stderr_path) {
  args.insert(args.begin(), ADAPTRACE_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                   O_RDWR | O_CREAT | O_TRUNC | O_NOCTTY, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, ADAPTRACE_CLI, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Waits for the child to exit; its exit code (128 + N for signal N), or -1 after `limit`.
int WaitFor(pid_t pid, std::chrono::seconds limit, double* seconds = nullptr) {
  const auto start = Clock::now();
  while (Clock::now() - start < limit) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      if (seconds) *seconds = std::chrono::duration<double>(Clock::now() - start).count();
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// The write end of the FIFO `path` once the child has opened it for reading (-1 if it never
// does within 30 s): the child is then blocked reading its scene.
int OpenFifoForWriting(const fs::path& path) {
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::seconds(30)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) return fd;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

void WriteAllTo(int fd, const std::string& text) {
  ASSERT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
}

// Everything in `folder` but the log and the scene the test wrote: outputs, report folders
// and temporary files alike.
std::vector<std::string> Leftovers(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name != "cli.log" && name.rfind("scene", 0) != 0 && name != "big.obj")
      names.push_back(name);
  }
  return names;
}

const char* const kSceneStart = R"({"camera": {"eye": [0, 0, 3], )";
const char* const kSceneRest =
    R"("target": [0, 0, 0]}, "image": {"width": 8, "height": 6},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})";

struct LoadCase {
  const char* name;
  std::vector<std::string> (*args)(const fs::path& scene, const fs::path& folder);
};

const LoadCase kCommands[] = {
    {"render",
     [](const fs::path& scene, const fs::path& folder) -> std::vector<std::string> {
       return {"render",  scene.string(),
               "-o",      (folder / "out.png").string(),
               "--exr",   (folder / "out.exr").string(),
               "--stats", (folder / "stats.json").string()};
     }},
    {"compare",
     [](const fs::path& scene, const fs::path& folder) -> std::vector<std::string> {
       return {"compare",   scene.string(), "--effect", "aa", "--out", (folder / "report").string(),
               "--no-cache"};
     }},
    {"scene_export",
     [](const fs::path& scene, const fs::path& folder) -> std::vector<std::string> {
       return {"scene", "export", scene.string(), "-o", (folder / "exported.json").string()};
     }},
};

class LoadInterrupt : public ::testing::TestWithParam<LoadCase> {};

// The scene comes through a FIFO whose writer stops halfway: the load cannot end by itself.
TEST_P(LoadInterrupt, WhileReadingTheSceneExitsAtOnceAndWritesNothing) {
  const auto folder = testing::FreshFolder(std::string("load_interrupt_") + GetParam().name);
  const fs::path scene = folder / "scene.json";
  ASSERT_EQ(::mkfifo(scene.c_str(), 0600), 0);
  const pid_t pid = StartCli(GetParam().args(scene, folder), (folder / "cli.log").string());
  const int fifo = OpenFifoForWriting(scene);
  ASSERT_GE(fifo, 0) << "the CLI never opened its scene";
  WriteAllTo(fifo, kSceneStart);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // blocked reading the rest
  ASSERT_EQ(kill(pid, SIGINT), 0);
  double seconds = 0;
  const int code = WaitFor(pid, std::chrono::seconds(30), &seconds);
  ::close(fifo);
  const std::string log = testing::ReadText(folder / "cli.log");
  EXPECT_EQ(code, 130) << log;
  EXPECT_NE(log.find(kLoadInterrupted), std::string::npos) << log;
  EXPECT_LT(seconds, 10.0);  // only a guard against a hang
  EXPECT_EQ(Leftovers(folder), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(Commands, LoadInterrupt, ::testing::ValuesIn(kCommands),
                         [](const auto& info) { return std::string(info.param.name); });

// An OBJ of 2 * side^2 triangles (a bumpy grid), about 36 bytes per triangle.
void WriteGridObj(const fs::path& path, int side) {
  std::ofstream out(path);
  std::string text;
  for (int i = 0; i <= side; ++i)
    for (int j = 0; j <= side; ++j)
      text += fmt::format("v {} {} {}\n", double(i) / side, double(j) / side,
                          ((i * 7 + j * 3) % 11) / 1000.0);
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const int a = i * (side + 1) + j + 1, b = a + 1, c = a + side + 1, d = c + 1;
      text += fmt::format("f {} {} {}\nf {} {} {}\n", a, b, d, a, d, c);
    }
    if (text.size() > (1 << 20)) {
      out << text;
      text.clear();
    }
  }
  out << text;
}

// Whether process `pid` has `file` open: it is then inside the mesh loader.
bool HasOpen(pid_t pid, const fs::path& file) {
  std::error_code error;
  for (fs::directory_iterator it(fmt::format("/proc/{}/fd", pid), error), end; !error && it != end;
       it.increment(error)) {
    std::error_code ignored;
    if (fs::read_symlink(it->path(), ignored) == file) return true;
  }
  return false;
}

// Ctrl-C while assimp reads a big mesh, which cannot be stopped midway: the CLI exits at once.
TEST(LoadInterrupt, WhileAssimpReadsABigMeshExitsAtOnceAndWritesNothing) {
  const auto folder = testing::FreshFolder("load_interrupt_mesh");
  const fs::path mesh = fs::canonical(folder) / "big.obj";
  WriteGridObj(mesh, 700);  // about a million triangles, 35 MB: seconds to load
  testing::WriteText(folder / "scene.json",
                     R"({"camera": {"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0]},
  "image": {"width": 8, "height": 6}, "objects": [{"type": "mesh", "file": "big.obj"}]})");
  const pid_t pid =
      StartCli({"render", (folder / "scene.json").string(), "-o", (folder / "out.png").string()},
               (folder / "cli.log").string());
  const auto start = Clock::now();
  bool loading = false;
  while (!loading && Clock::now() - start < std::chrono::seconds(30)) {
    loading = HasOpen(pid, mesh);
    if (!loading) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(loading) << "the CLI never opened the mesh";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  double seconds = 0;
  const int code = WaitFor(pid, std::chrono::seconds(30), &seconds);
  const std::string log = testing::ReadText(folder / "cli.log");
  EXPECT_EQ(code, 130) << log;
  EXPECT_NE(log.find(kLoadInterrupted), std::string::npos) << log;
  EXPECT_LT(seconds, 10.0);
  RecordProperty("seconds_to_stop", std::to_string(seconds));
  EXPECT_EQ(Leftovers(folder), std::vector<std::string>{});
}

// The master side of a new terminal, non-blocking, and its slave's path.
struct Terminal {
  int master = -1;
  std::string slave;
  ~Terminal() {
    if (master >= 0) ::close(master);
  }
  // All the child has written so far.
  std::string Drain() const {
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = ::read(master, buffer, sizeof buffer)) > 0;) text.append(buffer, n);
    return text;
  }
};

bool OpenTerminal(Terminal& terminal) {
  terminal.master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (terminal.master < 0 || ::grantpt(terminal.master) != 0 || ::unlockpt(terminal.master) != 0)
    return false;
  const char* name = ::ptsname(terminal.master);
  if (name == nullptr) return false;
  terminal.slave = name;
  return ::fcntl(terminal.master, F_SETFL, O_NONBLOCK) == 0;
}

// Loads a scene through a FIFO that stalls for 2 s (the status line waits 1 s), then renders it;
// returns what the CLI wrote on stderr (`on_terminal`: a terminal, else a file) while stalled, and
// after.
std::pair<std::string, std::string> StalledLoadOutput(bool on_terminal, const fs::path& folder,
                                                      const std::string& rest = kSceneRest,
                                                      int expected_code = 0) {
  const fs::path scene = folder / "scene.json";
  EXPECT_EQ(::mkfifo(scene.c_str(), 0600), 0);
  Terminal terminal;
  if (on_terminal && !OpenTerminal(terminal)) {
    ADD_FAILURE() << "no pseudo-terminal";
    return {};
  }
  const pid_t pid = StartCli({"render", scene.string(), "-o", (folder / "out.png").string()},
                             on_terminal ? terminal.slave : (folder / "cli.log").string());
  const int fifo = OpenFifoForWriting(scene);
  EXPECT_GE(fifo, 0);
  if (fifo < 0) return {};
  WriteAllTo(fifo, kSceneStart);
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  const std::string stalled =
      on_terminal ? terminal.Drain() : testing::ReadText(folder / "cli.log");
  WriteAllTo(fifo, rest);
  ::close(fifo);
  std::string after;
  const auto start = Clock::now();
  int code = -1;
  while (Clock::now() - start < std::chrono::seconds(60)) {
    int status = 0;
    if (on_terminal) after += terminal.Drain();  // a full terminal would block the child
    if (waitpid(pid, &status, WNOHANG) == pid) {
      code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (code == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  after += on_terminal ? terminal.Drain() : testing::ReadText(folder / "cli.log");
  EXPECT_EQ(code, expected_code) << after;
  return {stalled, after};
}

TEST(LoadStatus, ASlowLoadShowsWhatItIsDoingOnATerminal) {
  const auto [stalled, after] = StalledLoadOutput(true, testing::FreshFolder("load_status_tty"));
  EXPECT_NE(stalled.find("adaptrace: loading "), std::string::npos) << stalled;
  EXPECT_NE(stalled.find("scene.json: reading"), std::string::npos) << stalled;
  EXPECT_NE(after.find("scene.json: done in "), std::string::npos) << after;
  EXPECT_NE(after.find("adaptrace: 8x6 in "), std::string::npos) << after;  // the summary
}

// A load that ends in an error does not say "done".
TEST(LoadStatus, ALoadThatFailsEndsAsStopped) {
  const auto [stalled, after] =
      StalledLoadOutput(true, testing::FreshFolder("load_status_tty_error"), "\"target\": }", 1);
  EXPECT_NE(stalled.find("adaptrace: loading "), std::string::npos) << stalled;
  EXPECT_NE(after.find("scene.json: stopped after "), std::string::npos) << after;
  EXPECT_EQ(after.find("done in"), std::string::npos) << after;
  EXPECT_NE(after.find("adaptrace: error: "), std::string::npos) << after;
}

TEST(LoadStatus, IsSilentWhenStderrIsNotATerminal) {
  const auto folder = testing::FreshFolder("load_status_file");
  const auto [stalled, after] = StalledLoadOutput(false, folder);
  EXPECT_EQ(stalled, "");
  EXPECT_EQ(after.find("loading"), std::string::npos) << after;
  EXPECT_NE(after.find("adaptrace: 8x6 in "), std::string::npos) << after;
}

}  // namespace
}  // namespace adaptrace
