#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "common/error.hpp"

namespace wheelsoil {

namespace {

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, int err) {
  throw Error(ErrorCategory::kIo, what + " " + path.string() + ": " + std::strerror(err));
}

void sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path, errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // a folder on a file system that cannot sync folders says EINVAL: nothing to make durable
  if (rc != 0 && !(flags & O_DIRECTORY && (err == EINVAL || err == EROFS))) fail("cannot sync", path, err);
}

}  // namespace

namespace {

// Temporaries of writers that were killed before they committed: "<name>.partial.<pid>"
// whose process is gone. Removed so they do not pile up beside a file rewritten often.
void remove_stale_temporaries(const std::filesystem::path& path) {
  const std::string prefix = path.filename().string() + ".partial.";
  std::error_code ec;
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const auto pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove(it->path(), ec);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), temp_(path_.string() + ".partial." + std::to_string(::getpid())) {
  remove_stale_temporaries(path_);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove(temp_, ec);  // nothing to report from a destructor; the name is unique
}

void AtomicFile::commit() {
  sync_path(temp_, O_RDONLY);
  if (::rename(temp_.c_str(), path_.c_str()) != 0) fail("cannot rename " + temp_.string() + " to", path_, errno);
  committed_ = true;
  const std::filesystem::path folder = path_.has_parent_path() ? path_.parent_path() : ".";
  sync_path(folder, O_RDONLY | O_DIRECTORY);
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text, mode_t mode) {
  AtomicFile out(path);
  const int fd = ::open(out.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) fail("cannot create", out.temp_path(), errno);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail("cannot write", out.temp_path(), err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("cannot write", out.temp_path(), errno);
  out.commit();
}

std::filesystem::path set_aside(const std::filesystem::path& path) {
  for (int n = 1;; ++n) {
    std::filesystem::path aside = path.string() + ".damaged." + std::to_string(n);
    std::error_code ec;
    if (std::filesystem::exists(aside, ec)) continue;
    if (::rename(path.c_str(), aside.c_str()) != 0) fail("cannot move aside", path, errno);
    return aside;
  }
}

void sync_file(const std::filesystem::path& path) { sync_path(path, O_RDONLY); }

}  // namespace wheelsoil
