// campaign status <study>: done, failed (with reasons), pending, per preset.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <map>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct StatusOptions {
  std::string study, db = kDefaultDatabase;
};

int status(const StatusOptions& o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign status: no database {} (pass --db)\n", o.db);
    return 2;
  }
  // a study file or a study's name
  std::string name = o.study;
  if (std::filesystem::is_regular_file(o.study)) {
    const std::optional<Study> s = load_study_or_report("status", o.study, "", io.err);
    if (!s) return 2;
    name = s->name;
  }
  SqliteDb db = SqliteDb::open(o.db, OpenMode::ReadOnly);
  Statement q = db.prepare(
      "SELECT m.preset, r.status, COUNT(*), SUM(COALESCE(r.wall_seconds, 0)) FROM study_runs m "
      "JOIN runs r ON r.id = m.run_id WHERE m.study = ? GROUP BY m.preset, r.status ORDER BY m.preset, r.status");
  q.bind(1, name);
  std::map<std::string, std::map<std::string, std::pair<long, double>>> counts;
  for (Statement& row : q.rows())
    counts[row.column_text(0)][row.column_text(1)] = {row.column_int64(2), row.column_double(3)};
  if (counts.empty()) {
    fmt::print(io.out, "study {}: nothing recorded in {}\n", name, o.db);
    return 0;
  }
  for (const auto& [preset, by] : counts) {
    const auto n = [&by](const char* s) { return by.count(s) ? by.at(s).first : 0L; };
    const double wall = by.count("done") ? by.at("done").second : 0.0;
    fmt::print(io.out, "study {} preset {}: {} done ({:.1f} min of runs), {} failed, {} interrupted, {} running, "
                       "{} pending\n",
               name, preset, n("done"), wall / 60, n("failed"), n("interrupted"), n("running"), n("pending"));
    Statement f = db.prepare(
        "SELECT r.id, m.label, r.error FROM study_runs m JOIN runs r ON r.id = m.run_id "
        "WHERE m.study = ? AND m.preset = ? AND r.status IN ('failed', 'interrupted') ORDER BY m.position");
    f.bind(1, name).bind(2, preset);
    for (Statement& row : f.rows())
      fmt::print(io.out, "  {} {}: {}\n", row.column_text(0), row.column_text(1), row.column_text(2));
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
