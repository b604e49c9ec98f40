#pragma once
// The one way the project writes a file that others read whole (beds, checkpoints,
// series, snapshots, outcomes, resolved scenes, coordinator files): write a temporary
// sibling, then commit(), which fsyncs it, renames it over the final name and fsyncs
// the folder. A crash or kill at any moment leaves the old file or the new one, never
// a part; power loss after commit() returns keeps the new one. A file never committed
// (an exception on the way) is removed by the destructor.
//
//   wheelsoil::AtomicFile out(path);
//   write_everything_to(out.temp_path());
//   out.commit();
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace wheelsoil {

class AtomicFile {
 public:
  // The folder of `path` must exist (a missing one is an error at commit, named).
  // Temporaries left beside `path` by writers that were killed are removed.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  // "<path>.partial.<pid>": unique per process, so two writers never share one.
  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // fsync(temp), rename(temp, path), fsync(folder). Throws wheelsoil::Error (I/O).
  void commit();

 private:
  std::filesystem::path path_, temp_;
  bool committed_ = false;
};

// A whole file, atomically (AtomicFile), with permissions `mode` less the umask (0755 for
// a program). Throws wheelsoil::Error (I/O).
void write_file_atomically(const std::filesystem::path& path, std::string_view text, mode_t mode = 0644);

// Makes `path`'s data durable (fsync); throws wheelsoil::Error (I/O) naming it.
void sync_file(const std::filesystem::path& path);

// Moves a damaged file out of the way, to "<path>.damaged.<n>" (the first n free), so it
// is kept for a look but never read again; returns the new name. Throws wheelsoil::Error (I/O).
std::filesystem::path set_aside(const std::filesystem::path& path);

}  // namespace wheelsoil
