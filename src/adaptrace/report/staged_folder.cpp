#include <adaptrace/report/staged_folder.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <vector>

namespace adaptrace {

namespace {

namespace fs = std::filesystem;

// The folder itself, absolute, without a trailing separator ("out/" -> "/cwd/out"), a link
// to a folder resolved to the folder (replacing the link would not write where it points).
fs::path ResolveTarget(const fs::path& target) {
  fs::path path = fs::absolute(target).lexically_normal();
  if (!path.has_filename() && path.has_parent_path() && path != path.root_path())
    path = path.parent_path();
  std::error_code error;
  if (fs::is_symlink(path, error)) {
    path = fs::canonical(path, error);
    if (error)
      throw InputError(fmt::format("cannot write the report folder {}: a link to nothing ({})",
                                   target.string(), error.message()));
  }
  return path;
}

fs::path StagingPathFor(const fs::path& target) {
  static std::atomic<unsigned long> counter{0};
  return target.parent_path() / fmt::format(".{}.tmp-{}-{}", target.filename().string(),
                                            static_cast<long>(::getpid()), counter.fetch_add(1));
}

}  // namespace

StagedFolder::StagedFolder(const fs::path& target) : shown_(target.string()) {
  target_ = ResolveTarget(target);
  std::error_code error;
  if (fs::exists(target_, error) && !fs::is_directory(target_, error))
    throw InputError(
        fmt::format("cannot write the report folder {}: it exists and is not a folder", shown_));
  fs::create_directories(target_.parent_path(), error);
  if (error)
    throw InputError(fmt::format("cannot write the report folder {}: cannot create {}: {}", shown_,
                                 target_.parent_path().string(), error.message()));
  staging_ = StagingPathFor(target_);
  if (!fs::create_directory(staging_, error) || error)
    throw InputError(
        fmt::format("cannot write the report folder {}: cannot create a folder in {}{}", shown_,
                    target_.parent_path().string(), error ? ": " + error.message() : ""));
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void StagedFolder::Commit() {
  if (committed_) return;
  std::error_code error;
  const bool exists = fs::exists(target_, error);
  if (!exists || fs::is_empty(target_, error)) {
    // rename(2) replaces an empty folder: the whole report appears at once.
    fs::rename(staging_, target_, error);
    if (!error) {
      committed_ = true;
      return;
    }
    if (!exists)
      throw InputError(
          fmt::format("cannot write the report folder {}: cannot move it into place: {}", shown_,
                      error.message()));
  }
  std::vector<fs::path> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(staging_))
    names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  for (const fs::path& name : names) {
    const fs::file_type type = fs::symlink_status(target_ / name, error).type();
    if (type != fs::file_type::not_found && type != fs::file_type::regular)
      throw InputError(fmt::format(
          "cannot write the report folder {}: {} exists and is not a regular file; it is not "
          "replaced, and nothing of the report was written",
          shown_, (target_ / name).string()));
  }
  for (const fs::path& name : names) {
    fs::rename(staging_ / name, target_ / name, error);
    if (error)
      throw InputError(
          fmt::format("cannot write the report folder {}: cannot move {} into place: {}", shown_,
                      name.string(), error.message()));
  }
  committed_ = true;
  fs::remove(staging_, error);
}

}  // namespace adaptrace
