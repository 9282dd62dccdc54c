#pragma once
// The MPI tests' helpers (tests/mpi_*_test.cpp): mpirun on the built CLI with a time limit,
// run as root where need be, skipped where there is no mpirun or no MPI in the build.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "test_support.h"

extern char** environ;

namespace adaptrace::testing {

// The mpirun on PATH, or "" when there is none.
inline std::string Mpirun() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (size_t start = 0; start <= dirs.size();) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / "mpirun";
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

// mpirun refuses root without these; the tests run as whoever runs the suite.
inline void AllowMpirunAsRoot() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
}

// Open MPI's runtime leaks at MPI_Finalize, partly from plugins it has unloaded by then (no
// module name left for a suppression in tools/lsan.supp): the processes under mpirun run
// without LeakSanitizer. The same code is leak-checked in the one-process tests.
inline void WithoutLeakCheckUnderMpirun() {
  const char* current = std::getenv("ASAN_OPTIONS");
  std::string options = current ? current : "";
  if (options.find("detect_leaks=0") != std::string::npos) return;
  options += options.empty() ? "detect_leaks=0" : ":detect_leaks=0";
  setenv("ASAN_OPTIONS", options.c_str(), 1);
}

#ifdef ADAPTRACE_HAS_MPI
#define MPI_TEST_PRECONDITIONS()                                             \
  do {                                                                       \
    if (::adaptrace::testing::Mpirun().empty()) GTEST_SKIP() << "no mpirun"; \
    ::adaptrace::testing::AllowMpirunAsRoot();                               \
    ::adaptrace::testing::WithoutLeakCheckUnderMpirun();                     \
  } while (0)
#else
#define MPI_TEST_PRECONDITIONS() GTEST_SKIP() << "built without MPI (-DADAPTRACE_MPI)"
#endif

// The arguments of `mpirun --oversubscribe -np RANKS adaptrace`.
inline std::vector<std::string> MpirunArguments(int ranks) {
  return {Mpirun(), "--oversubscribe", "-np", std::to_string(ranks), ADAPTRACE_CLI};
}

// Runs `mpirun -np RANKS adaptrace ARGUMENTS` (shell-quoted) with a time limit of 120 s
// (exit code 124 when it is hit), its output captured in `folder`.
inline CliRun RunMpi(int ranks, const std::string& arguments, const std::filesystem::path& folder) {
  const std::filesystem::path out = folder / "mpi.stdout", err = folder / "mpi.stderr";
  const std::string command =
      fmt::format("timeout -s KILL 120 '{}' --oversubscribe -np {} '{}' {} >'{}' 2>'{}' </dev/null",
                  Mpirun(), ranks, ADAPTRACE_CLI, arguments, out.string(), err.string());
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadText(out);
  run.err = ReadText(err);
  return run;
}

// Starts `args` (args[0] the program) with stdout and stderr going to `log_file`.
inline pid_t Spawn(std::vector<std::string> args, const std::filesystem::path& log_file) {
  const std::string log = log_file.string();
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Waits for `pid` to exit; returns its exit code (128 + signal when killed), or -1 after
// `limit` (it is then killed). `seconds` gets how long it took.
inline int WaitForExit(pid_t pid, std::chrono::seconds limit, double* seconds) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < limit) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// The pid of the process with OMPI_COMM_WORLD_RANK=`rank` among the children of `parent`
// (mpirun starts the ranks of a one-node job itself), or -1.
inline pid_t RankPid(pid_t parent, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(line.c_str() + close + 1, " %c %d", &state, &ppid) != 2 || ppid != parent)
      continue;
    std::ifstream environ_file(entry.path() / "environ", std::ios::binary);
    std::string variable;
    while (std::getline(environ_file, variable, '\0'))
      if (variable == wanted) return std::stoi(name);
  }
  return -1;
}

// How often `needle` occurs in `text`.
inline size_t Occurrences(const std::string& text, const std::string& needle) {
  size_t count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1))
    ++count;
  return count;
}

// The default scene with a lens (aperture 0.12), written into `folder`: depth of field.
inline std::filesystem::path LensScene(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / "scene-lens.json";
  const CliRun run = RunCli(fmt::format("scene export default -o '{}'", file.string()), folder);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::string text = ReadText(file);
  const size_t at = text.find("\"aperture\": 0,");
  EXPECT_NE(at, std::string::npos) << text;
  if (at != std::string::npos) text.replace(at, 14, "\"aperture\": 0.12,");
  WriteText(file, text);
  return file;
}

}  // namespace adaptrace::testing
