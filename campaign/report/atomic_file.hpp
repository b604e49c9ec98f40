#pragma once
// A file replaced whole or not at all: a reader (a browser refreshing a live report)
// sees the old content or the new, never a part, and a crash leaves the old file.
#include <sys/types.h>

#include <filesystem>
#include <string_view>

namespace campaign {

// Writes `content` to a new temporary file beside `path` (same folder, so the rename
// stays on one file system), fsyncs it, renames it over `path` and fsyncs the folder.
// Throws std::runtime_error naming the file and the system's reason; the temporary is
// removed and `path` left as it was on any failure. `mode`: the new file's permissions
// (less the umask), 0755 for a program.
void write_file_atomically(const std::filesystem::path& path, std::string_view content, mode_t mode = 0644);

}  // namespace campaign
