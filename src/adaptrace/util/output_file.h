#pragma once
// The one way adaptrace writes an output file (images, stats, reports, scene exports).
// What happens depends on what the path names:
//   "-"                         standard output, streamed
//   nothing, or a regular file  a temporary file beside it, synced (fsync), renamed into
//                               place at the end and the folder synced, so a failed or
//                               interrupted write, or a crash, never leaves a half-written file
//   a symlink                   followed; the file it finally names is written as above (the
//                               link stays)
//   a character or block device, a FIFO (also through a symlink, e.g. /dev/stdout)
//                               opened and streamed to: never replaced
//   a folder, a socket          refused
// Every failure throws InputError "cannot write PATH: reason".

#include <cstddef>
#include <filesystem>
#include <string>

namespace adaptrace {

void WriteFileAtomically(const std::filesystem::path& path, const char* data, size_t size);
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

// Fails early (before a long render) when WriteFileAtomically(path) would certainly fail:
// a folder, a missing or unwritable folder, an unwritable device. Opens no device or FIFO.
void CheckWritable(const std::filesystem::path& path);

}  // namespace adaptrace
