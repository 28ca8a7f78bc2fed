#pragma once
// Output files are written atomically: the content goes to a temporary file in the same folder,
// is flushed to disk, then renamed over the target, and the folder is flushed. An interrupted run
// leaves either the old file or the complete new one, never a truncated result that looks
// complete. The implementation is the engine's (mixlab/dem/atomic_file.h), which the apps share.
#include <filesystem>
#include <string_view>

namespace mixlab::apps {

/// Writes `content` to `path` atomically, creating parent folders (dem::write_file_atomic). Throws
/// std::runtime_error (dem::DemOutputError) naming the path when the folder cannot be created or
/// the write, fsync or rename fails.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Writes all of `content` to the open file descriptor `fd`, retrying after EINTR and short
/// writes. Returns 0, or the errno of the write that failed. The one write loop of apps/.
int write_all(int fd, std::string_view content);

/// A hidden temporary path beside `path` (same folder, so rename() is atomic), unique to this
/// process and thread (dem::temporary_sibling).
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Renames `from` over `to`; throws std::runtime_error naming both on failure.
void commit_file(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace mixlab::apps
