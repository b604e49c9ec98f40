#pragma once
// One coordinator per database and per work folder, so that no run is ever started
// twice: an exclusive flock on <db>.lock (beside the database, which must be on a local
// disk) and on <work>/coordinator.lock. flock on a cluster's shared filesystem may hold
// only within one node (NFS without lockd, Lustre with localflock), so the work folder's
// lock file also names its holder (host, pid) and a heartbeat the holder renews: a
// coordinator on another host refuses while that heartbeat is fresh.
#include <filesystem>
#include <string>

namespace campaign {

class CoordinatorLock {
 public:
  // Throws std::runtime_error naming the holder when another coordinator has either.
  CoordinatorLock(const std::filesystem::path& db, const std::filesystem::path& work_dir);
  // Tries both; false (and who holds them, in `holder`) instead of throwing.
  static bool available(const std::filesystem::path& db, const std::filesystem::path& work_dir, std::string& holder);
  // Whether another coordinator holds the database's lock (and who, in `holder`), making no
  // file: a database it is creating is an empty or half-made file for a moment.
  static bool database_held(const std::filesystem::path& db, std::string& holder);
  static constexpr const char* kAdvice =
      "; wait for it to end (or stop it), or give this one its own --db and --work-dir";
  ~CoordinatorLock();
  CoordinatorLock(const CoordinatorLock&) = delete;
  CoordinatorLock& operator=(const CoordinatorLock&) = delete;

  // Renews the heartbeat (at most every few seconds; call it often).
  void heartbeat();

  static constexpr double kStaleSeconds = 120.0;  // a heartbeat older than this is a dead holder's

 private:
  CoordinatorLock() = default;
  bool try_acquire(const std::filesystem::path& db, const std::filesystem::path& work_dir, std::string& holder);
  int db_fd_ = -1, work_fd_ = -1;
  std::filesystem::path work_lock_;
  double last_beat_ = 0.0;
};

}  // namespace campaign
