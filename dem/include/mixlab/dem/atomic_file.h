#pragma once
// Files written atomically and durably: the content goes to a hidden temporary sibling
// (.NAME.tmp-<pid>-<thread>, in the same folder so that the rename is atomic), is fsync'ed,
// renamed over the target, and the folder is fsync'ed so that the rename itself is on disk. A
// crash at any point leaves either the old file or the complete new one under the name, never a
// truncated file that looks complete; a SIGKILL during the write can leave the temporary file.
// The one implementation for the engine's outputs and checkpoints and for the apps
// (apps/appkit/atomic_file.h).
#include <filesystem>
#include <string_view>

namespace mixlab::dem {

/// Writes `content` (any bytes) to `path` as above, creating the parent folders. Throws
/// DemOutputError naming the path when the folder cannot be created or a write, fsync or the
/// rename fails; the temporary file is then removed.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// The hidden temporary sibling of `path` that write_file_atomic writes first: unique to this
/// process and thread, so concurrent writers of one target do not share it.
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

}  // namespace mixlab::dem
