#include "run/coordinator_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "store/campaign_store.hpp"

namespace campaign {

namespace {

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// "host <h> pid <p> heartbeat <unix s>"
std::string holder_line() { return fmt::format("host {} pid {} heartbeat {:.0f}\n", host_name(), getpid(), unix_now()); }

std::string describe_holder(const std::string& text) {
  std::istringstream in(text);
  std::string w1, host, w2, w3;
  long pid = 0;
  double beat = 0;
  if (!(in >> w1 >> host >> w2 >> pid >> w3 >> beat)) return "another `campaign run`";
  return fmt::format("another `campaign run` (host {}, pid {}, alive {:.0f} s ago)", host, pid, unix_now() - beat);
}

std::string read_all(int fd) {
  std::string text;
  char buf[256];
  for (ssize_t n; (n = pread(fd, buf, sizeof buf, static_cast<off_t>(text.size()))) > 0;)
    text.append(buf, static_cast<size_t>(n));
  return text;
}

void write_all(int fd, const std::string& text) {
  if (ftruncate(fd, 0) != 0 || pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot write the coordinator lock file");
}

int open_lock(const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open lock file " + path.string());
  return fd;
}

std::string database_holder(int fd, const std::filesystem::path& db, const std::filesystem::path& db_lock) {
  return fmt::format("{} is using the database {} (lock {})", describe_holder(read_all(fd)), db.string(),
                     db_lock.string());
}

}  // namespace

bool CoordinatorLock::try_acquire(const std::filesystem::path& db, const std::filesystem::path& work_dir,
                                  std::string& holder) {
  const std::filesystem::path db_lock = db.string() + ".lock";
  work_lock_ = work_dir / "coordinator.lock";
  db_fd_ = open_lock(db_lock);
  if (::flock(db_fd_, LOCK_EX | LOCK_NB) != 0) {
    holder = database_holder(db_fd_, db, db_lock);
    return false;
  }
  work_fd_ = open_lock(work_lock_);
  if (::flock(work_fd_, LOCK_EX | LOCK_NB) != 0) {
    holder = fmt::format("{} is using the work folder {} (lock {})", describe_holder(read_all(work_fd_)),
                         work_dir.string(), work_lock_.string());
    return false;
  }
  // flock granted, but the file may name a live holder on another node
  std::istringstream in(read_all(work_fd_));
  std::string w1, host, w2, w3;
  long pid = 0;
  double beat = 0;
  if (in >> w1 >> host >> w2 >> pid >> w3 >> beat && host != host_name() && unix_now() - beat < kStaleSeconds) {
    holder = fmt::format("{} is using the work folder {} (its lock {} is not shared between nodes by this "
                         "filesystem; the holder's heartbeat goes stale {:.0f} s after it stops)",
                         describe_holder(read_all(work_fd_)), work_dir.string(), work_lock_.string(), kStaleSeconds);
    return false;
  }
  write_all(db_fd_, holder_line());
  write_all(work_fd_, holder_line());
  last_beat_ = unix_now();
  return true;
}

CoordinatorLock::CoordinatorLock(const std::filesystem::path& db, const std::filesystem::path& work_dir) {
  std::string holder;
  if (!try_acquire(db, work_dir, holder)) throw std::runtime_error(holder + kAdvice);
}

bool CoordinatorLock::database_held(const std::filesystem::path& db, std::string& holder) {
  const std::filesystem::path db_lock = db.string() + ".lock";
  const int fd = ::open(db_lock.c_str(), O_RDONLY | O_CLOEXEC);  // never made here: no lock file, no holder
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  if (held) holder = database_holder(fd, db, db_lock);
  ::close(fd);
  return held;
}

bool CoordinatorLock::available(const std::filesystem::path& db, const std::filesystem::path& work_dir,
                                std::string& holder) {
  CoordinatorLock probe;
  return probe.try_acquire(db, work_dir, holder);
}

CoordinatorLock::~CoordinatorLock() {
  // an orderly end leaves no heartbeat behind
  if (work_fd_ >= 0 && last_beat_ > 0) (void)!ftruncate(work_fd_, 0);
  if (db_fd_ >= 0 && last_beat_ > 0) (void)!ftruncate(db_fd_, 0);
  if (work_fd_ >= 0) ::close(work_fd_);
  if (db_fd_ >= 0) ::close(db_fd_);
}

void CoordinatorLock::heartbeat() {
  if (unix_now() - last_beat_ < 10.0) return;
  write_all(work_fd_, holder_line());
  last_beat_ = unix_now();
}

}  // namespace campaign
