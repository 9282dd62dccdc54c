// Atomic output writes reach the disk before they replace anything: the temporary file is
// fsync'ed before it is renamed over the target, and the folder after. Checked on the real
// CLI's system calls under strace (skipped where strace cannot run).

#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

// Runs `adaptrace ARGUMENTS` under strace; the calls that matter, one a line, or "" when
// strace is missing or not allowed to trace here.
std::string TracedCalls(const std::string& arguments, const fs::path& folder) {
  const fs::path log = folder / "strace.log";
  // LeakSanitizer cannot run under ptrace: a sanitized CLI is traced with it off.
  const std::string command = fmt::format(
      "ASAN_OPTIONS=\"${{ASAN_OPTIONS:+$ASAN_OPTIONS:}}detect_leaks=0\" "
      "strace -f -qq -o '{}' -e trace=openat,fsync,fdatasync,rename,renameat,renameat2 '{}' {} "
      ">/dev/null 2>'{}'",
      log.string(), ADAPTRACE_CLI, arguments, (folder / "cli.stderr").string());
  if (std::system("strace -qq -o /dev/null true >/dev/null 2>&1") != 0) return "";
  EXPECT_EQ(std::system(command.c_str()), 0) << testing::ReadText(folder / "cli.stderr");
  return testing::ReadText(log);
}

// Whether the trace shows `target` written as it must be: created as a temporary beside
// it, fsync'ed, renamed over it, and the folder opened and fsync'ed after the rename.
::testing::AssertionResult SyncedBeforeAndAfterTheRename(const std::string& trace,
                                                         const fs::path& target) {
  const std::string folder = target.parent_path().string();
  const std::string temporary_prefix = folder + "/." + target.filename().string() + ".tmp-";
  const std::regex open_call(R"re(openat\(AT_FDCWD, "([^"]*)", ([A-Z_|]*)[^)]*\) = (\d+))re");
  const std::regex fsync_call(R"re(fsync\((\d+)\) += 0)re");
  const std::regex rename_call(
      R"re(rename(?:at2?)?\((?:AT_FDCWD, )?"([^"]*)", (?:AT_FDCWD, )?"([^"]*)")re");
  enum { kCreate, kSyncFile, kRename, kOpenFolder, kSyncFolder, kDone } step = kCreate;
  std::string temporary, fd;
  std::istringstream lines(trace);
  for (std::string line; step != kDone && std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, open_call)) {
      // The last temporary created before a rename: CheckWritable's probes come first.
      if (step <= kRename && m[1].str().rfind(temporary_prefix, 0) == 0 &&
          m[2].str().find("O_CREAT") != std::string::npos) {
        temporary = m[1];
        fd = m[3];
        step = kSyncFile;
      } else if (step == kOpenFolder && m[1].str() == folder &&
                 m[2].str().find("O_DIRECTORY") != std::string::npos) {
        fd = m[3];
        step = kSyncFolder;
      }
    } else if (std::regex_search(line, m, fsync_call)) {
      if ((step == kSyncFile || step == kSyncFolder) && m[1] == fd)
        step = step == kSyncFile ? kRename : kDone;
    } else if (std::regex_search(line, m, rename_call) && m[1] == temporary) {
      if (step != kRename)
        return ::testing::AssertionFailure() << target << " renamed before it was synced";
      if (m[2] != target.string())
        return ::testing::AssertionFailure() << temporary << " renamed to " << m[2];
      step = kOpenFolder;
    }
  }
  if (step == kDone) return ::testing::AssertionSuccess();
  static const char* const kMissing[] = {
      "no temporary file created", "the temporary file was not synced",
      "the temporary file was not renamed", "the folder was not opened after the rename",
      "the folder was not synced"};
  return ::testing::AssertionFailure() << target << ": " << kMissing[step];
}

TEST(OutputFileSync, EveryRenderOutputIsSyncedBeforeAndAfterItsRename) {
  const fs::path folder = fs::canonical(testing::FreshFolder("output_file_sync_render"));
  const std::string trace =
      TracedCalls(fmt::format("render --width 8 --height 6 -q --aa tum -o '{0}/a.png' --exr "
                              "'{0}/a.exr' --stats '{0}/a.json' --heatmap '{0}/h.png'",
                              folder.string()),
                  folder);
  if (trace.empty()) GTEST_SKIP() << "strace cannot run here";
  for (const char* name : {"a.png", "a.exr", "a.json", "h-aa.png", "h-combined.png"})
    EXPECT_TRUE(SyncedBeforeAndAfterTheRename(trace, folder / name));
}

TEST(OutputFileSync, ASceneExportIsSyncedAndAnOverwrittenFileToo) {
  const fs::path folder = fs::canonical(testing::FreshFolder("output_file_sync_export"));
  testing::WriteText(folder / "old.json", "the file being replaced");
  const std::string trace = TracedCalls(
      fmt::format("scene export builtin:default -o '{}/old.json'", folder.string()), folder);
  if (trace.empty()) GTEST_SKIP() << "strace cannot run here";
  EXPECT_TRUE(SyncedBeforeAndAfterTheRename(trace, folder / "old.json"));
  EXPECT_NE(testing::ReadText(folder / "old.json").find("\"camera\""), std::string::npos);
}

// Streams are left as they were: a FIFO or device is written, never synced or replaced.
TEST(OutputFileSync, ADeviceIsStreamedToNotReplaced) {
  const fs::path folder = fs::canonical(testing::FreshFolder("output_file_sync_device"));
  const std::string trace =
      TracedCalls("render --width 8 --height 6 -q -o /dev/null --stats /dev/null", folder);
  if (trace.empty()) GTEST_SKIP() << "strace cannot run here";
  EXPECT_EQ(trace.find("rename"), std::string::npos) << trace;
  EXPECT_EQ(trace.find(".tmp-"), std::string::npos) << trace;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

}  // namespace
}  // namespace adaptrace
