// campaign status <study>: done, failed (with reasons), pending, per preset.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <map>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"

namespace campaign {

namespace {

struct StatusOptions {
  std::string study, db = kDefaultDatabase;
};

// Counts by status of one preset's runs: from the study file when given one (so runs
// not yet registered count as pending), else from what the database holds.
int status(const StatusOptions& o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign status: no database {} (pass --db)\n", o.db);
    return 2;
  }
  SqliteDb db = open_database_for_reading(o.db);
  std::string name = o.study;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> runs;  // preset -> (id, label)
  if (std::filesystem::is_regular_file(o.study)) {
    const std::optional<Study> first = load_study_or_report("status", o.study, "", io.err);
    if (!first) return 2;
    name = first->name;
    for (const std::string& preset : first->presets.empty() ? std::vector<std::string>{first->preset}
                                                            : first->presets) {
      const std::optional<Study> s = load_study_or_report("status", o.study, preset, io.err);
      if (!s) return 2;
      for (const StudyRun& r : s->runs) runs[preset].emplace_back(r.id, r.label);
    }
  } else {
    Statement q = db.prepare("SELECT preset, run_id, label FROM study_runs WHERE study = ? ORDER BY preset, position");
    q.bind(1, name);
    for (Statement& row : q.rows()) runs[row.column_text(0)].emplace_back(row.column_text(1), row.column_text(2));
  }
  if (runs.empty()) {
    fmt::print(io.out, "study {}: nothing recorded in {}\n", name, o.db);
    return 0;
  }
  Statement q = db.prepare("SELECT status, COALESCE(error, ''), COALESCE(wall_seconds, 0) FROM runs WHERE id = ?");
  for (const auto& [preset, list] : runs) {
    std::map<std::string, int> count;
    double wall = 0;
    std::vector<std::string> problems;
    for (const auto& [id, label] : list) {
      q.reset();
      q.bind(1, id);
      const std::string st = q.step() ? q.column_text(0) : "pending";
      ++count[st];
      if (st == "done") wall += q.column_double(2);
      if (st == "failed" || st == "interrupted")
        problems.push_back(fmt::format("  {} {} [{}]: {}", id, label, st, q.column_text(1)));
    }
    fmt::print(io.out, "study {} preset {}: {} runs: {} done ({:.1f} min of runs), {} failed, {} interrupted, "
                       "{} running, {} pending\n",
               name, preset, list.size(), count["done"], wall / 60, count["failed"], count["interrupted"],
               count["running"], count["pending"]);
    for (const std::string& p : problems) fmt::print(io.out, "{}\n", p);
  }
  return 0;
}

}  // namespace

Subcommand add_status_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("status", "Show a study's done, failed and pending runs, per preset");
  auto o = std::make_shared<StatusOptions>();
  cmd->add_option("study", o->study, "study file or name")->required();
  add_store_options(*cmd, o->db);
  return {cmd, [o, &streams]() { return status(*o, streams); }};
}

}  // namespace campaign
