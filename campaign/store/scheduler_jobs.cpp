#include "store/scheduler_jobs.hpp"

#include <chrono>

#include "run/run_status.hpp"

namespace campaign {

namespace {

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

}  // namespace

bool has_scheduler_records(SqliteDb& db) { return schema_version(db) >= kSchedulerSchema; }

void record_job(SqliteDb& db, const SchedulerJob& j) {
  Statement s = db.prepare(
      "INSERT INTO scheduler_jobs(job_id, executor, kind, study, preset, bed_key, name, script, work_dir, tasks, "
      "submitted_at) VALUES(?,?,?,?,?,?,?,?,?,?,?)");
  s.bind(1, j.job_id).bind(2, j.executor).bind(3, j.kind).bind(4, j.study).bind(5, j.preset);
  if (j.bed_key.empty()) s.bind(6, nullptr);
  else s.bind(6, j.bed_key);
  s.bind(7, j.name).bind(8, j.script).bind(9, j.work_dir).bind(10, j.tasks)
      .bind(11, j.submitted_at > 0 ? j.submitted_at : unix_now()).run();
}

void mark_job_ended(SqliteDb& db, const std::string& job_id) {
  db.prepare("UPDATE scheduler_jobs SET ended_at = ? WHERE job_id = ? AND ended_at IS NULL")
      .bind(1, unix_now()).bind(2, job_id).run();
}

std::vector<SchedulerJob> open_jobs(SqliteDb& db, const std::string& executor, const std::string& study,
                                    const std::string& preset) {
  if (!has_scheduler_records(db)) return {};
  Statement q = db.prepare(
      "SELECT job_id, executor, kind, study, preset, COALESCE(bed_key, ''), name, script, work_dir, tasks, "
      "submitted_at FROM scheduler_jobs WHERE ended_at IS NULL AND executor = ? AND (? = '' OR study = ?) "
      "AND (? = '' OR preset = ?) ORDER BY submitted_at, job_id");
  q.bind(1, executor).bind(2, study).bind(3, study).bind(4, preset).bind(5, preset);
  std::vector<SchedulerJob> out;
  for (Statement& row : q.rows())
    out.push_back({row.column_text(0), row.column_text(1), row.column_text(2), row.column_text(3),
                   row.column_text(4), row.column_text(5), row.column_text(6), row.column_text(7),
                   row.column_text(8), static_cast<int>(row.column_int64(9)), row.column_double(10), false});
  return out;
}

std::vector<HeldRun> held_runs(SqliteDb& db, const std::string& executor) {
  if (!has_scheduler_records(db)) return {};
  Statement q = db.prepare(
      "SELECT id, COALESCE(job_id, ''), bed_key FROM runs WHERE executor = ? AND status IN (?, ?) ORDER BY id");
  q.bind(1, executor).bind(2, status_text(RunStatus::kQueued)).bind(3, status_text(RunStatus::kRunning));
  std::vector<HeldRun> out;
  for (Statement& row : q.rows()) out.push_back({row.column_text(0), row.column_text(1), row.column_text(2)});
  return out;
}

}  // namespace campaign
