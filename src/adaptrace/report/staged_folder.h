#pragma once
// A report folder written as one step. Its files go into a hidden staging folder beside the
// target (".NAME.tmp-PID-N", on the same file system, so moving them is a rename), and
// Commit() moves them into place. Until then the target is untouched; a StagedFolder
// destroyed without Commit() (a write failed: a full disk, an interrupt) removes its
// staging folder, so no half-written report is ever left.

#include <filesystem>
#include <string>

namespace adaptrace {

class StagedFolder {
 public:
  // Creates the target's parent folders and the staging folder. InputError (naming the
  // target) when the target exists and is not a folder, or the staging folder cannot be made.
  explicit StagedFolder(const std::filesystem::path& target);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where the files are written until Commit().
  const std::filesystem::path& path() const { return staging_; }

  // Moves the staged files into the target. A missing or empty target folder is replaced by
  // the staging folder in one rename. Into a folder that holds files (an older report, or
  // the user's own files) each staged file is renamed over its namesake, the other files
  // left alone. Checks first and moves nothing (InputError) when a file to replace there
  // is not a regular file (a folder, a link, a device).
  void Commit();

 private:
  std::string shown_;  // the target as given, for messages
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

}  // namespace adaptrace
