// campaign cancel <study> [--preset P]: scancel this study's SLURM jobs, and only its:
// the jobs its `campaign run --executor slurm` submitted (table scheduler_jobs), each
// checked against squeue by its name before it is cancelled (a job id the cluster has
// reused for someone else's job is left alone). A bed job that another study's queued
// runs also wait for is left too. The next `campaign run` or `campaign status` records
// the cancelled runs as interrupted; they resume from their checkpoints.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <map>
#include <memory>
#include <set>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "run/slurm_client.hpp"
#include "store/campaign_store.hpp"
#include "store/scheduler_jobs.hpp"

namespace campaign {

namespace {

struct CancelOptions {
  std::string study, preset, db = kDefaultDatabase;
};

// The bed keys of runs held by SLURM: of this study (`mine`), and of other studies whose
// task squeue still shows (`others`): a bed job is cancelled only when no one else waits for it.
void held_beds(SqliteDb& db, const std::string& study, const std::map<std::string, std::string>& live,
               std::set<std::string>& mine, std::set<std::string>& others) {
  if (!has_scheduler_records(db)) return;
  Statement q = db.prepare(
      "SELECT r.bed_key, r.job_id, m.study = ? FROM runs r JOIN study_runs m ON m.run_id = r.id "
      "WHERE r.executor = 'slurm' AND r.status IN (?, ?)");
  q.bind(1, study).bind(2, status_text(RunStatus::kQueued)).bind(3, status_text(RunStatus::kRunning));
  for (Statement& row : q.rows()) {
    if (row.column_int64(2)) mine.insert(row.column_text(0));
    else if (live.count(array_of(row.column_text(1)))) others.insert(row.column_text(0));
  }
}

int cancel(CancelOptions o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign cancel: no database {} (pass --db)\n", o.db);
    return 2;
  }
  const bool all_presets = o.preset.empty();
  const std::optional<std::string> name = study_name_or_report("cancel", o.study, o.preset, io.err);
  if (!name) return 2;
  SqliteDb db = SqliteDb::open(o.db, OpenMode::ReadOnly);
  try {
    SlurmClient::require_tools();
    const SlurmClient slurm;
    std::map<std::string, std::string> live;  // job id -> its name in the queue
    for (const auto& [task, q] : slurm.queue()) live[array_of(task)] = q.name;
    std::set<std::string> my_beds, other_beds;
    held_beds(db, *name, live, my_beds, other_beds);
    // this study's jobs, and the bed jobs (whoever submitted them) that its runs wait for
    std::vector<SchedulerJob> jobs = open_jobs(db, "slurm", *name, all_presets ? "" : o.preset);
    for (const SchedulerJob& j : open_jobs(db, "slurm"))
      if (j.kind == "bed" && j.study != *name && my_beds.count(j.bed_key)) jobs.push_back(j);
    std::vector<std::string> ids;
    for (const SchedulerJob& j : jobs) {
      const auto it = live.find(j.job_id);
      if (it == live.end() || it->second != j.name) continue;  // gone, or no longer ours
      if (j.kind == "bed" && other_beds.count(j.bed_key)) {
        fmt::print(io.out, "job {} ({}) left: other studies' runs wait for its bed\n", j.job_id, j.name);
        continue;
      }
      ids.push_back(j.job_id);
      fmt::print(io.out, "cancelling job {} ({}, {} task(s))\n", j.job_id, j.name, j.tasks);
    }
    if (ids.empty()) {
      fmt::print(io.out, "study {}: no job of it is queued or running\n", *name);
      return 0;
    }
    slurm.cancel(ids);
    fmt::print(io.out, "study {}: {} job(s) cancelled; `campaign status` or `campaign run` records their runs "
                       "as interrupted; the next `campaign run` submits them again (from their checkpoints where they had begun)\n", *name, ids.size());
  } catch (const SlurmError& e) {
    fmt::print(io.err, "campaign cancel: {}\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

Subcommand add_cancel_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("cancel", "Cancel a study's SLURM jobs (scancel), and only its");
  auto o = std::make_shared<CancelOptions>();
  cmd->add_option("study", o->study, "study file or name")->required();
  cmd->add_option("--preset", o->preset, "only this preset's jobs (default: every preset's)");
  add_store_options(*cmd, o->db);
  return {cmd, [o, &streams]() { return cancel(*o, streams); }};
}

}  // namespace campaign
