// Files that survive a crash of the process or the machine: fsync and copy-then-rename.
#pragma once

#include <filesystem>

namespace icedem::app {

/// fsync of a path (a file or a directory). Throws std::runtime_error naming it.
void syncPath(const std::filesystem::path& p);

/// Copies `from` to `to` so that `to` is always either its old content or a complete copy:
/// the bytes go to `to`.tmp, which is fsync-ed and renamed over `to`, then the folder is
/// fsync-ed. Throws std::runtime_error naming the paths.
void copyFileDurably(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace icedem::app
