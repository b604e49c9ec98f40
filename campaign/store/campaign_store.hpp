#pragma once
// The campaign's ledger in SQLite: studies, runs, their parameters and metrics,
// and the soil beds, with views that put the paper's comparisons one SELECT away.
// The schema (versioned by PRAGMA user_version) is documented in
// campaign/store/README.md. Only the coordinator writes.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "run/outcome.hpp"
#include "run/run_status.hpp"
#include "store/sqlite_db.hpp"
#include "study/study.hpp"
#include "terra/soil_bed.hpp"

namespace campaign {

inline constexpr const char* kDefaultDatabase = "campaign.db";

// A run of a study as the database has it.
struct StoredRun {
  std::string id, label;
  RunStatus status = RunStatus::kPending;
  std::string error;
  double wall_seconds = 0.0;
  int attempts = 0;
  std::string executor, job_id;  // who has (or last had) it; the scheduler's id of its last attempt
};

class CampaignStore {
 public:
  // Creates the file and brings its schema up to date.
  static CampaignStore open(const std::filesystem::path& path);

  // Records the study, its preset's runs (new ones as 'pending'; existing runs keep
  // their status) and their parameters. Returns the status of every run of the preset.
  std::vector<StoredRun> register_study(const Study& study);
  std::vector<StoredRun> statuses(const std::string& study, const std::string& preset);

  void record_bed(const std::string& key, const std::string& key_text, const std::string& file,
                  const terra::BedFigures& figures);
  bool has_bed(const std::string& key);

  // An attempt starts: a local worker on it (job_id empty), or a scheduler job that
  // holds it (status queued until the scheduler runs it).
  void mark_started(const std::string& id, RunStatus status, int threads, const std::string& executor,
                    const std::string& job_id = "");
  // A queued run's job was seen running.
  void mark_running(const std::string& id);
  // "Done" is the run's metrics and its status committed together, or nothing.
  // attempt_wall: this attempt's wall seconds, added to the run's total (so is the
  // outcome's CPU time).
  void record_outcome(const std::string& id, const RunOutcome& outcome, double attempt_wall);
  // attempt_cpu: the worker's CPU seconds when it reported them (0 when it died first)
  void record_failure(const std::string& id, RunStatus status, const std::string& error,
                      double attempt_wall, double attempt_cpu = 0.0);

  SqliteDb& db() { return db_; }

 private:
  explicit CampaignStore(SqliteDb db) : db_(std::move(db)) {}
  SqliteDb db_;
};

// Runs of the study's preset that are not done, as "id (label, status)": what a table
// or figure of the study lacks.
std::vector<std::string> runs_not_done(SqliteDb& db, const std::string& study, const std::string& preset);

// The host name, for the runs table.
std::string host_name();

}  // namespace campaign
