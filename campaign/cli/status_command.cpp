// campaign status <study>: done, failed (with reasons), pending, per preset; runs held
// by SLURM jobs as queued or running, after recording those of them that have finished
// (one squeue call; the one write this command makes, and only when the study has such runs).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <map>
#include <memory>
#include <set>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "run/coordinator.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"
#include "store/scheduler_jobs.hpp"

namespace campaign {

namespace {

struct StatusOptions {
  std::string study, db = kDefaultDatabase, work_dir = ".campaign";
};

// Runs of the study's preset that SLURM may still hold.
int cluster_runs(const std::string& db_path, const Study& s) {
  SqliteDb db = open_database_for_reading(db_path);
  int n = 0;
  const std::vector<HeldRun> held = held_runs(db, "slurm");
  std::set<std::string> ids;
  for (const StudyRun& r : s.runs) ids.insert(r.id);
  for (const HeldRun& h : held) n += ids.count(h.run_id) > 0;
  return n;
}

// Counts by status of one preset's runs: from the study file when given one (so runs
// not yet registered count as pending), else from what the database holds.
int status(const StatusOptions& o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign status: no database {} (pass --db)\n", o.db);
    return 2;
  }
  std::string name = o.study;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> runs;  // preset -> (id, label)
  if (std::filesystem::is_regular_file(o.study)) {
    const std::optional<Study> first = load_study_or_report("status", o.study, "", io.err);
    if (!first) return 2;
    name = first->name;
    for (const std::string& preset : first->presets.empty() ? std::vector<std::string>{first->preset}
                                                            : first->presets) {
      // a study without presets is its one ("base") preset: the file as loaded
      const std::optional<Study> s =
          first->presets.empty() ? first : load_study_or_report("status", o.study, preset, io.err);
      if (!s) return 2;
      if (cluster_runs(o.db, *s) > 0) {
        CampaignOptions c;
        c.db = o.db;
        c.work_dir = o.work_dir;
        try {
          settle_cluster_runs(*s, c, io.out);
        } catch (const std::exception& e) {
          fmt::print(io.err, "campaign status: could not ask SLURM about preset {}'s runs: {}\n", preset, e.what());
        }
      }
      for (const StudyRun& r : s->runs) runs[preset].emplace_back(r.id, r.label);
    }
  } else {
    SqliteDb names = open_database_for_reading(o.db);
    Statement q = names.prepare("SELECT preset, run_id, label FROM study_runs WHERE study = ? ORDER BY preset, position");
    q.bind(1, name);
    for (Statement& row : q.rows()) runs[row.column_text(0)].emplace_back(row.column_text(1), row.column_text(2));
  }
  SqliteDb db = open_database_for_reading(o.db);
  if (runs.empty()) {
    fmt::print(io.out, "study {}: nothing recorded in {}\n", name, o.db);
    return 0;
  }
  // read-only, so a database from before schema 5 stays as it is: no job ids in it
  const std::string job_id = has_scheduler_records(db) ? "COALESCE(job_id, '')" : "''";
  Statement q = db.prepare("SELECT status, COALESCE(error, ''), COALESCE(wall_seconds, 0), " + job_id +
                           " FROM runs WHERE id = ?");
  for (const auto& [preset, list] : runs) {
    std::map<RunStatus, int> count;
    double wall = 0;
    std::vector<std::string> problems, on_cluster;
    for (const auto& [id, label] : list) {
      q.reset();
      q.bind(1, id);
      const bool known = q.step();
      const RunStatus st = known ? parse_run_status(q.column_text(0)) : RunStatus::kPending;
      ++count[st];
      if (st == RunStatus::kDone) wall += q.column_double(2);
      if (st == RunStatus::kFailed || st == RunStatus::kInterrupted)
        problems.push_back(fmt::format("  {} {} [{}]: {}", id, label, status_text(st), q.column_text(1)));
      if (in_flight(st) && known && !q.column_text(3).empty())
        on_cluster.push_back(fmt::format("  {} {} [{}]: job {}", id, label, status_text(st), q.column_text(3)));
    }
    const std::string queued =
        count[RunStatus::kQueued] ? fmt::format("{} queued, ", count[RunStatus::kQueued]) : std::string();
    fmt::print(io.out, "study {} preset {}: {} runs: {} done ({:.1f} min of runs), {} failed, {} interrupted, "
                       "{} running, {}{} pending\n",
               name, preset, list.size(), count[RunStatus::kDone], wall / 60, count[RunStatus::kFailed],
               count[RunStatus::kInterrupted], count[RunStatus::kRunning], queued, count[RunStatus::kPending]);
    for (const std::string& p : problems) fmt::print(io.out, "{}\n", p);
    for (const std::string& c : on_cluster) fmt::print(io.out, "{}\n", c);
  }
  return 0;
}

}  // namespace

Subcommand add_status_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("status", "Show a study's done, failed and pending runs, per preset");
  auto o = std::make_shared<StatusOptions>();
  cmd->add_option("study", o->study, "study file or name")->required();
  add_store_options(*cmd, o->db);
  cmd->add_option("--work-dir", o->work_dir, "the work folder of the study's SLURM runs")->capture_default_str();
  return {cmd, [o, &streams]() { return status(*o, streams); }};
}

}  // namespace campaign
