// Reading a scene file from disk or standard input, bounded; the format itself is
// scene_file_reader.cpp's, SceneToJson scene_file_writer.cpp's.

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/memory_budget.h>
#include <adaptrace/util/progress.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace adaptrace {

uint64_t MaxSceneTextBytes(uint64_t available_memory) {
  return std::clamp(available_memory / kParseBytesPerTextByte, kMinSceneFileBytes,
                    kMaxSceneFileBytes);
}

std::string ReadSceneText(const std::filesystem::path& path, uint64_t max_bytes,
                          uint64_t available_memory) {
  const bool from_stdin = path == "-";
  const SourceLocation whole_file{from_stdin ? std::string(kStdinName) : path.string(), 0, 0};
  const auto too_large = [&](const std::string& size) {
    throw InputError(
        whole_file,
        fmt::format("the scene file is too large: {}, and a scene may be at most {} here ({} "
                    "of memory available, from MemAvailable or ADAPTRACE_MEMORY_LIMIT; parsing "
                    "needs about {} bytes of memory per byte of text; at least {} and at most "
                    "{} in any case)",
                    size, FormatBytes(double(max_bytes)), FormatBytes(double(available_memory)),
                    kParseBytesPerTextByte, FormatBytes(double(kMinSceneFileBytes)),
                    FormatBytes(double(kMaxSceneFileBytes))));
  };
  int fd = STDIN_FILENO;
  if (!from_stdin) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
      throw InputError(whole_file, "this is a directory, not a scene file");
    }
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      throw InputError(whole_file, fmt::format("cannot open scene file: {}", std::strerror(errno)));
    }
  }
  struct FdCloser {
    int fd;
    bool close;
    ~FdCloser() {
      if (close) ::close(fd);
    }
  } closer{fd, !from_stdin};

  std::string text;
  struct stat status {};
  const bool sized = ::fstat(fd, &status) == 0 && S_ISREG(status.st_mode);
  if (sized) {
    // Its size is known before a byte is read.
    if (uint64_t(status.st_size) > max_bytes) too_large(FormatBytes(double(status.st_size)));
    text.reserve(size_t(status.st_size) + 1);  // + 1: room for the read that sees the end
  }
  // Devices, FIFOs and standard input have no size: read in chunks up to the limit.
  constexpr size_t kChunk = size_t{1} << 20;
  size_t length = 0;
  for (;;) {
    if (length > max_bytes) {
      too_large(fmt::format("more than {} read without reaching its end",
                            FormatBytes(double(max_bytes))));
    }
    const size_t room = sized && text.capacity() > length ? text.capacity() - length : kChunk;
    const size_t chunk = size_t(std::min<uint64_t>({kChunk, room, max_bytes + 1 - length}));
    text.resize(length + chunk);
    const ssize_t n = ::read(fd, text.data() + length, chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      throw InputError(whole_file,
                       fmt::format("error while reading the scene file after {} bytes: {}", length,
                                   std::strerror(errno)));
    }
    if (n == 0) break;
    length += size_t(n);
    ShowStatus(sized ? fmt::format("reading {} of {}", FormatBytes(double(length)),
                                   FormatBytes(double(status.st_size)))
                     : fmt::format("reading, {} so far", FormatBytes(double(length))));
  }
  text.resize(length);
  return text;
}

SceneDescription LoadSceneFile(const std::filesystem::path& path) {
  const uint64_t available = AvailableMemory();
  const std::string text = ReadSceneText(path, MaxSceneTextBytes(available), available);
  ShowStatus(fmt::format("parsing {}", FormatBytes(double(text.size()))));
  if (path == "-") return ParseSceneText(text, std::string(kStdinName), ".");
  return ParseSceneText(text, path.string(), path.parent_path());
}

}  // namespace adaptrace
