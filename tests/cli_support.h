#pragma once
// Running the real adaptrace binary from tests: exit status, stdout and stderr.

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace adaptrace::testing {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh, empty folder under the test output folder.
inline std::filesystem::path FreshFolder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(ADAPTRACE_TEST_OUTPUT) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

// Runs `adaptrace ARGUMENTS` (a shell-quoted string) with its output captured in `folder`.
inline CliRun RunCli(const std::string& arguments, const std::filesystem::path& folder) {
  const std::filesystem::path out = folder / "cli.stdout", err = folder / "cli.stderr";
  const std::string command = fmt::format("'{}' {} >'{}' 2>'{}' </dev/null", ADAPTRACE_CLI,
                                          arguments, out.string(), err.string());
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadText(out);
  run.err = ReadText(err);
  return run;
}

// Files in `folder` other than the captured output.
inline int OutputFileCount(const std::filesystem::path& folder) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name != "cli.stdout" && name != "cli.stderr" && name.rfind("scene", 0) != 0) ++count;
  }
  return count;
}

}  // namespace adaptrace::testing
