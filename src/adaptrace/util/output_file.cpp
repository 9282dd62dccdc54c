#include <adaptrace/util/errors.h>
#include <adaptrace/util/output_file.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace adaptrace {

namespace fs = std::filesystem;

namespace {

// As the kernel's own limit on the symlinks one lookup follows.
constexpr int kMaxSymlinks = 40;

// How a write to a path is done.
enum class Way {
  kStdout,   // "-": file descriptor 1
  kStream,   // open the path and write to it: a device or a FIFO, never replaced
  kInPlace,  // a regular file reached through /proc (/dev/stdout) or a link not naming it:
             // truncated and written through the path
  kReplace,  // a temporary file beside `file`, renamed over it
};

struct Target {
  Way way = Way::kReplace;
  fs::path file;        // what is written (for kReplace: the final target of any symlinks)
  bool exists = false;  // kReplace: `file` is a regular file now
  mode_t mode = 0;      // kReplace: its permission bits, kept by the new file
  std::string shown;    // the path as error messages name it
};

std::string Shown(const fs::path& path) {
  return path == "-" ? std::string("standard output") : path.string();
}

[[noreturn]] void Fail(const std::string& shown, const std::string& reason) {
  throw InputError(fmt::format("cannot write {}: {}", shown, reason));
}

fs::path FolderOf(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

// The device of /proc, whose links (/proc/self/fd/1, reached from /dev/stdout) stand for
// open files rather than name them.
dev_t ProcDevice() {
  struct stat proc {};
  return ::lstat("/proc", &proc) == 0 ? proc.st_dev : dev_t(-1);
}

struct FollowedLinks {
  fs::path file;              // where the chain ends
  bool through_proc = false;  // a link of the chain is one of /proc's
};

// Follows the symlinks of the last component of `path` (a missing file ends the chain, so a
// dangling link names the file to create).
FollowedLinks FollowLinks(const fs::path& path) {
  static const dev_t proc_device = ProcDevice();
  FollowedLinks followed{path};
  for (int links = 0;; ++links) {
    struct stat own {};
    if (::lstat(followed.file.c_str(), &own) != 0 || !S_ISLNK(own.st_mode)) return followed;
    if (own.st_dev == proc_device) followed.through_proc = true;
    if (links == kMaxSymlinks) Fail(Shown(path), "too many levels of symbolic links");
    std::error_code error;
    const fs::path link = fs::read_symlink(followed.file, error);
    if (error) Fail(Shown(path), error.message());
    followed.file = link.is_absolute() ? link : FolderOf(followed.file) / link;
  }
}

Target Resolve(const fs::path& path) {
  Target target;
  target.shown = Shown(path);
  if (path == "-") {
    target.way = Way::kStdout;
    return target;
  }
  if (!path.has_filename()) Fail(target.shown, "the path names a folder, not a file");
  struct stat followed {};
  const bool exists = ::stat(path.c_str(), &followed) == 0;
  if (!exists && errno == ELOOP) Fail(target.shown, "too many levels of symbolic links");
  if (!exists && errno != ENOENT) Fail(target.shown, std::strerror(errno));
  if (exists) {
    if (S_ISDIR(followed.st_mode)) Fail(target.shown, "it is a folder");
    if (S_ISCHR(followed.st_mode) || S_ISBLK(followed.st_mode) || S_ISFIFO(followed.st_mode)) {
      target.way = Way::kStream;
      target.file = path;
      return target;
    }
    if (!S_ISREG(followed.st_mode))
      Fail(target.shown, "it is neither a regular file nor a device nor a FIFO");
  }
  const FollowedLinks links = FollowLinks(path);
  struct stat own {};
  const bool file_exists = ::lstat(links.file.c_str(), &own) == 0;
  // /dev/stdout and /proc/self/fd/N stand for an open file, which their text may not even
  // name (a deleted file): truncate it and write through the link, as cp does.
  if (exists && (links.through_proc || !file_exists || own.st_dev != followed.st_dev ||
                 own.st_ino != followed.st_ino)) {
    target.way = Way::kInPlace;
    target.file = path;
    return target;
  }
  target.way = Way::kReplace;
  target.file = links.file;
  if (target.file != path)
    target.shown = fmt::format("{} (a link to {})", path.string(), target.file.string());
  if (!target.file.has_filename()) Fail(target.shown, "the link names a folder, not a file");
  target.exists = exists;
  target.mode = own.st_mode & 07777;
  return target;
}

// Beside the target, hidden, and unique per process and call, so that concurrent writers
// (threads or processes) never share one.
fs::path TemporaryPathFor(const fs::path& file) {
  static std::atomic<unsigned long> counter{0};
  const std::string name = fmt::format(".{}.tmp-{}-{}", file.filename().string(),
                                       static_cast<long>(::getpid()), counter.fetch_add(1));
  return FolderOf(file) / name;
}

// Why a file cannot be created at `file`, phrased for the user; errno_value from open().
std::string DescribeCreateFailure(const fs::path& file, int errno_value) {
  std::error_code error;
  const fs::path folder = FolderOf(file);
  if (!fs::exists(folder, error)) return fmt::format("folder {} does not exist", folder.string());
  if (!fs::is_directory(folder, error)) return fmt::format("{} is not a folder", folder.string());
  return std::strerror(errno_value);
}

int CreateExclusive(const fs::path& temporary, const Target& target) {
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Fail(target.shown, DescribeCreateFailure(target.file, errno));
  return fd;
}

// Writes all of it; the error ("" on success).
std::string WriteAll(int fd, const char* data, size_t size) {
  size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::strerror(errno);
    if (n == 0) return "the write made no progress";
    written += static_cast<size_t>(n);
  }
  return {};
}

void WriteToStdout(const Target& target, const char* data, size_t size) {
  // What was printed through stdio before comes first.
  if (std::fflush(stdout) != 0) Fail(target.shown, std::strerror(errno));
  const std::string failure = WriteAll(STDOUT_FILENO, data, size);
  if (!failure.empty()) Fail(target.shown, failure);
}

void WriteToOpenedPath(const Target& target, const char* data, size_t size) {
  const int flags = O_WRONLY | O_NOCTTY | O_CLOEXEC | (target.way == Way::kInPlace ? O_TRUNC : 0);
  int fd = -1;
  do {
    fd = ::open(target.file.c_str(), flags);  // a FIFO waits here for its reader
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) Fail(target.shown, std::strerror(errno));
  std::string failure = WriteAll(fd, data, size);
  // close() can report a delayed write error.
  if (::close(fd) != 0 && failure.empty()) failure = std::strerror(errno);
  if (!failure.empty()) Fail(target.shown, failure);
}

// fsync(fd), retried when interrupted; the error ("" on success). EINVAL means the file
// cannot be synced at all (a file system without it), which is no failure of the write.
std::string Sync(int fd) {
  int result = 0;
  do {
    result = ::fsync(fd);
  } while (result != 0 && errno == EINTR);
  if (result != 0 && errno != EINVAL) return std::strerror(errno);
  return {};
}

// Makes the rename of a file in `folder` durable: fsync on the folder itself. A folder that
// cannot be opened for reading is left as it is (the file's own data is synced already).
std::string SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return {};
  const std::string failure = Sync(fd);
  ::close(fd);
  return failure;
}

// The whole file beside the target, synced to disk, renamed into place, and the folder
// synced: after a crash or power loss the target is the old file or the whole new one.
// Nothing is left behind on failure.
void ReplaceAtomically(const Target& target, const char* data, size_t size) {
  const fs::path temporary = TemporaryPathFor(target.file);
  const int fd = CreateExclusive(temporary, target);
  std::string failure;
  if (target.exists && ::fchmod(fd, target.mode) != 0) failure = std::strerror(errno);
  if (failure.empty()) failure = WriteAll(fd, data, size);
  // Without it a crash soon after the rename can leave an empty or partial file in place.
  if (failure.empty()) failure = Sync(fd);
  // close() can report a delayed write error (e.g. a full disk on NFS).
  if (::close(fd) != 0 && failure.empty()) failure = std::strerror(errno);
  if (failure.empty()) {
    std::error_code error;
    fs::rename(temporary, target.file, error);
    if (!error) {
      const std::string folder_failure = SyncFolder(FolderOf(target.file));
      if (!folder_failure.empty())
        Fail(target.shown, fmt::format("it was renamed into place, but syncing its folder {} "
                                       "failed: {}",
                                       FolderOf(target.file).string(), folder_failure));
      return;
    }
    failure = error.message();
  }
  std::error_code ignored;
  fs::remove(temporary, ignored);
  Fail(target.shown, failure);
}

}  // namespace

void WriteFileAtomically(const fs::path& path, const char* data, size_t size) {
  const Target target = Resolve(path);
  switch (target.way) {
    case Way::kStdout:
      return WriteToStdout(target, data, size);
    case Way::kStream:
    case Way::kInPlace:
      return WriteToOpenedPath(target, data, size);
    case Way::kReplace:
      return ReplaceAtomically(target, data, size);
  }
}

void WriteFileAtomically(const fs::path& path, const std::string& text) {
  WriteFileAtomically(path, text.data(), text.size());
}

void CheckWritable(const fs::path& path) {
  const Target target = Resolve(path);
  switch (target.way) {
    case Way::kStdout:
      return;
    case Way::kStream:
    case Way::kInPlace:
      if (::access(target.file.c_str(), W_OK) != 0) Fail(target.shown, std::strerror(errno));
      return;
    case Way::kReplace: {
      const fs::path temporary = TemporaryPathFor(target.file);
      ::close(CreateExclusive(temporary, target));
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return;
    }
  }
}

}  // namespace adaptrace
