// WriteFileAtomically by what the path names: a regular file is replaced atomically, a
// symlink is written through, devices and FIFOs are streamed to (never replaced), "-" is
// standard output, a folder is refused. No test here writes to a real /dev node except
// /dev/full through a non-root user; as root, a copy of /dev/full made in the test folder
// stands in for it.

#include <adaptrace/util/errors.h>
#include <adaptrace/util/output_file.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

using testing::ErrorOf;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct stat LinkStatus(const fs::path& path) {
  struct stat status {};
  EXPECT_EQ(::lstat(path.c_str(), &status), 0) << path;
  return status;
}

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A character device that behaves as /dev/full (every write fails with ENOSPC) and that a
// broken writer could replace without harm: as root, a node made in `folder`; otherwise the
// real /dev/full, which a user without write access to /dev cannot replace.
std::optional<fs::path> FullDevice(const fs::path& folder) {
  if (::geteuid() != 0) {
    if (::access("/dev", W_OK) == 0) return std::nullopt;
    return fs::path("/dev/full");
  }
  const fs::path node = folder / "full";
  if (::mknod(node.c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0) return std::nullopt;
  // A mount with nodev would refuse to open it.
  const int fd = ::open(node.c_str(), O_WRONLY);
  if (fd < 0) return std::nullopt;
  ::close(fd);
  return node;
}

TEST(OutputFile, CreatesANewFile) {
  const fs::path folder = FreshFolder("output_file_new");
  WriteFileAtomically(folder / "new.json", "{}\n");
  EXPECT_EQ(ReadText(folder / "new.json"), "{}\n");
  EXPECT_EQ(Entries(folder), std::vector<std::string>{"new.json"});
}

TEST(OutputFile, ReplacesARegularFileAtomicallyKeepingItsMode) {
  const fs::path folder = FreshFolder("output_file_regular");
  const fs::path file = folder / "out.txt";
  WriteText(file, "old contents");
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  // A second name for the old file: writing in place would change it too, a rename does not.
  fs::create_hard_link(file, folder / "old.txt");
  const ino_t old_inode = LinkStatus(file).st_ino;
  WriteFileAtomically(file, "new");
  EXPECT_EQ(ReadText(file), "new");
  EXPECT_EQ(ReadText(folder / "old.txt"), "old contents");
  EXPECT_NE(LinkStatus(file).st_ino, old_inode);
  EXPECT_EQ(LinkStatus(file).st_mode & 07777, 0640u);
  EXPECT_EQ(Entries(folder), (std::vector<std::string>{"old.txt", "out.txt"}));
}

TEST(OutputFile, WritesThroughSymlinksBesideTheirFinalTarget) {
  const fs::path folder = FreshFolder("output_file_symlink");
  fs::create_directories(folder / "links");
  fs::create_directories(folder / "real");
  WriteText(folder / "real" / "image.png", "old");
  // links/second -> first -> ../real/image.png, both relative to the link's own folder.
  fs::create_symlink("../real/image.png", folder / "links" / "first");
  fs::create_symlink("first", folder / "links" / "second");
  WriteFileAtomically(folder / "links" / "second", "new");
  EXPECT_EQ(ReadText(folder / "real" / "image.png"), "new");
  EXPECT_TRUE(fs::is_symlink(folder / "links" / "first"));
  EXPECT_TRUE(fs::is_symlink(folder / "links" / "second"));
  EXPECT_EQ(fs::read_symlink(folder / "links" / "second"), "first");
  // No temporary file left in either folder.
  EXPECT_EQ(Entries(folder / "links"), (std::vector<std::string>{"first", "second"}));
  EXPECT_EQ(Entries(folder / "real"), std::vector<std::string>{"image.png"});

  // A dangling link names the file to create.
  fs::create_symlink("../real/created.json", folder / "links" / "dangling");
  WriteFileAtomically(folder / "links" / "dangling", "made");
  EXPECT_EQ(ReadText(folder / "real" / "created.json"), "made");
  EXPECT_TRUE(fs::is_symlink(folder / "links" / "dangling"));
}

TEST(OutputFile, SymlinkLoopsAreRefused) {
  const fs::path folder = FreshFolder("output_file_loop");
  fs::create_symlink("b", folder / "a");
  fs::create_symlink("a", folder / "b");
  const std::string message = ErrorOf([&] { WriteFileAtomically(folder / "a", "x"); });
  EXPECT_NE(message.find((folder / "a").string()), std::string::npos) << message;
  EXPECT_NE(message.find("symbolic links"), std::string::npos) << message;
  EXPECT_TRUE(fs::is_symlink(folder / "a"));
}

TEST(OutputFile, StreamsToAFifoReadByAnotherThread) {
  const fs::path folder = FreshFolder("output_file_fifo");
  const fs::path fifo = folder / "stream.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // More than a pipe holds, so the writer must wait for the reader.
  std::string data(1 << 20, '\0');
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<char>(i * 7 + i / 251);
  std::string received;
  std::thread reader([&] { received = ReadText(fifo); });
  WriteFileAtomically(fifo, data);
  reader.join();
  EXPECT_EQ(received.size(), data.size());
  EXPECT_TRUE(received == data);
  EXPECT_TRUE(S_ISFIFO(LinkStatus(fifo).st_mode));
  EXPECT_EQ(Entries(folder), std::vector<std::string>{"stream.png"});
  EXPECT_NO_THROW(CheckWritable(fifo));  // and does not wait for a reader
}

TEST(OutputFile, WriteErrorOnADeviceFailsNamingIt) {
  const fs::path folder = FreshFolder("output_file_device");
  const std::optional<fs::path> full = FullDevice(folder);
  if (!full) GTEST_SKIP() << "no device node that behaves as /dev/full can be used here";
  EXPECT_NO_THROW(CheckWritable(*full));
  const std::string message = ErrorOf([&] { WriteFileAtomically(*full, "{}\n"); });
  EXPECT_EQ(message, "cannot write " + full->string() + ": " + std::strerror(ENOSPC));
  EXPECT_TRUE(S_ISCHR(LinkStatus(*full).st_mode));
  // Through a symlink too: the device is written, the link stays.
  const fs::path link = folder / "stats.json";
  fs::create_symlink(*full, link);
  const std::string through_link = ErrorOf([&] { WriteFileAtomically(link, "{}\n"); });
  EXPECT_NE(through_link.find(std::strerror(ENOSPC)), std::string::npos) << through_link;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(S_ISCHR(LinkStatus(*full).st_mode));
}

TEST(OutputFile, FoldersAreRefused) {
  const fs::path folder = FreshFolder("output_file_folder");
  fs::create_directories(folder / "taken.png" / "inside");
  fs::create_symlink("taken.png", folder / "link.png");
  for (const fs::path& path : {folder / "taken.png", folder / "link.png"}) {
    const std::string message = ErrorOf([&] { WriteFileAtomically(path, "x"); });
    EXPECT_EQ(message, "cannot write " + path.string() + ": it is a folder");
    EXPECT_EQ(ErrorOf([&] { CheckWritable(path); }), message);
  }
  const std::string slash = ErrorOf([&] { WriteFileAtomically(folder.string() + "/", "x"); });
  EXPECT_NE(slash.find("names a folder"), std::string::npos) << slash;
  EXPECT_EQ(Entries(folder), (std::vector<std::string>{"link.png", "taken.png"}));
  EXPECT_EQ(Entries(folder / "taken.png"), std::vector<std::string>{"inside"});
}

TEST(OutputFile, AProcLinkWritesTheOpenFileInPlace) {
  const fs::path folder = FreshFolder("output_file_proc");
  const fs::path file = folder / "opened.txt";
  WriteText(file, "previous, longer contents");
  const int fd = ::open(file.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  struct stat before {};
  ASSERT_EQ(::fstat(fd, &before), 0);
  // As /dev/stdout -> /proc/self/fd/1: the open file itself, truncated, not a new one.
  WriteFileAtomically(fs::path("/proc/self/fd") / std::to_string(fd), "through proc");
  ::close(fd);
  EXPECT_EQ(ReadText(file), "through proc");
  EXPECT_EQ(LinkStatus(file).st_ino, before.st_ino);
  EXPECT_EQ(Entries(folder), std::vector<std::string>{"opened.txt"});
}

TEST(OutputFile, DashIsStandardOutput) {
  const fs::path folder = FreshFolder("output_file_stdout");
  const auto to_stdout = RunCli("scene export default", folder);
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  const auto dash = RunCli("scene export default -o -", folder);
  ASSERT_EQ(dash.exit_code, 0) << dash.err;
  EXPECT_EQ(dash.out, to_stdout.out);
  EXPECT_FALSE(fs::exists(folder / "-"));
  // /dev/stdout is the same, and stays the system's link.
  const auto dev_stdout = RunCli("scene export default -o /dev/stdout", folder);
  ASSERT_EQ(dev_stdout.exit_code, 0) << dev_stdout.err;
  EXPECT_EQ(dev_stdout.out, to_stdout.out);
  EXPECT_TRUE(fs::is_symlink("/dev/stdout"));
  // A render's stats: with -q nothing else is printed there.
  const auto stats =
      RunCli("render builtin:default --width 8 --height 6 -q -o '' --stats -", folder);
  ASSERT_EQ(stats.exit_code, 0) << stats.err;
  EXPECT_EQ(nlohmann::json::parse(stats.out)["image"]["width"], 8);
}

TEST(OutputFile, RenderStatsToAFullDeviceFailsAndLeavesTheDevice) {
  const fs::path folder = FreshFolder("output_file_render_full");
  const std::optional<fs::path> full = FullDevice(folder);
  if (!full) GTEST_SKIP() << "no device node that behaves as /dev/full can be used here";
  const auto render_stats_to = [&](const fs::path& device) {
    const auto run = RunCli(
        "render builtin:default --width 8 --height 6 -q -o '' --stats '" + device.string() + "'",
        folder);
    EXPECT_NE(run.exit_code, 0);
    EXPECT_NE(run.err.find("cannot write " + device.string() + ": " + std::strerror(ENOSPC)),
              std::string::npos)
        << run.err;
    return S_ISCHR(LinkStatus(device).st_mode);
  };
  // The real /dev/full only once its stand-in has survived the same run.
  ASSERT_TRUE(render_stats_to(*full));
  if (*full != "/dev/full" && S_ISCHR(LinkStatus("/dev/full").st_mode)) {
    EXPECT_TRUE(render_stats_to("/dev/full"));
  }
}

}  // namespace
}  // namespace adaptrace
