#pragma once
// The jobs a scheduler holds for a study (table scheduler_jobs, schema 5): bed jobs and
// run arrays, so that a later `campaign run`, `campaign status` or `campaign cancel`
// finds them (and only them) again. A run's own task id is runs.job_id.
#include <optional>
#include <string>
#include <vector>

#include "store/sqlite_db.hpp"

namespace campaign {

// Schema 5 added what a scheduler holds (table scheduler_jobs, runs.executor and
// runs.job_id). A database below it (a shipped one, opened read-only by status, cancel
// or report, so not migrated) has none of it: no scheduler can hold its runs.
constexpr int kSchedulerSchema = 5;
[[nodiscard]] bool has_scheduler_records(SqliteDb& db);

struct SchedulerJob {
  std::string job_id, executor, kind;  // kind: "bed" or "runs"
  std::string study, preset, bed_key, name, script, work_dir;
  int tasks = 1;
  double submitted_at = 0.0;
  bool ended = false;
};

void record_job(SqliteDb& db, const SchedulerJob& job);
void mark_job_ended(SqliteDb& db, const std::string& job_id);
// The jobs not seen ended yet (none below schema 5); of one study (all its presets when preset is empty), or of all.
std::vector<SchedulerJob> open_jobs(SqliteDb& db, const std::string& executor, const std::string& study = "",
                                    const std::string& preset = "");

// A run the scheduler may still hold: status queued or running under `executor` (none below schema 5).
struct HeldRun {
  std::string run_id, job_id, bed_key;
};
std::vector<HeldRun> held_runs(SqliteDb& db, const std::string& executor);

}  // namespace campaign
