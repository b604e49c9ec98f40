// campaign export <study> --table percent-change|spread|slip-curve|series|accuracy-cost|replicates:
// the paper's tables from the database (PAPER.md §7; Figs. 5, 7, 12, 13), the fidelity
// ladder's (report/accuracy_cost.hpp) and the spread between replicates
// (report/replicates.hpp), as Markdown or CSV.
#include <CLI/CLI.hpp>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/output_path.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "report/accuracy_cost.hpp"
#include "report/paper_tables.hpp"
#include "report/replicates.hpp"
#include "report/table.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"
#include "terra/time_series.hpp"

namespace campaign {

namespace {

struct ExportOptions {
  std::string study, preset, table, format = "md", db = kDefaultDatabase, out, work_dir = ".campaign";
  double series_interval = 0.1;
};

// Figs. 12b, 13b: for each slip, amplitude x wavenumber of the change against the flat control.
void percent_change(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  const TableFormat f = table_format(o.format);
  for (const PercentChangeTable& t : percent_change_tables(percent_change_grid(db, study, o.preset), f)) {
    if (f == TableFormat::kMarkdown) fmt::print(out, "\n### {}\n\n", t.title);
    t.table.print(out, f);
  }
  if (f == TableFormat::kMarkdown) fmt::print(out, "\n{}\n", kPercentChangeNote);
}

// Fig. 7: time, torque and sinkage of each run, as means over intervals of the series.
void series(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  Statement q = db.prepare(
      "SELECT r.id, r.series_file FROM study_runs m JOIN runs r ON r.id = m.run_id "
      "WHERE m.study = ? AND m.preset = ? AND r.status = 'done' ORDER BY m.position");
  q.bind(1, study).bind(2, o.preset);
  Table t{{"run", "time (s)", "torque (N m)", "sinkage (mm)"}, {}};
  for (Statement& row : q.rows()) {
    // stored relative to the work dir (older rows: as the worker saw it)
    const std::filesystem::path file = std::filesystem::path(o.work_dir) / row.column_text(1);
    if (row.column_is_null(1) || !std::filesystem::exists(file))
      throw wheelsoil::BadInputError("run " + row.column_text(0) + " has no time series file (" + file.string() +
                                     "; --work-dir)");
    const terra::TimeSeries s = terra::read_time_series(file, "/series", row.column_text(0));
    const auto& time = s.column("time");
    const auto& torque = s.column("torque");
    const auto& sinkage = s.column("sinkage");
    double t0 = 0, sum_t = 0, sum_s = 0;
    int n = 0;
    for (size_t k = 0; k < time.size(); ++k) {
      sum_t += torque[k];
      sum_s += sinkage[k];
      ++n;
      if (time[k] >= t0 + o.series_interval - 1e-12 || k + 1 == time.size()) {
        t.rows.push_back({row.column_text(0), number_cell(time[k], 3), number_cell(sum_t / n, 4),
                          number_cell(1e3 * sum_s / n, 3)});
        t0 = time[k];
        sum_t = sum_s = 0;
        n = 0;
      }
    }
  }
  t.print(out, table_format(o.format));
}

// The fidelity ladder: cost and means per run, against the finest run of each scene.
void accuracy_cost(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  const TableFormat f = table_format(o.format);
  accuracy_cost_table(accuracy_cost_rows(db, study, o.preset), f).print(out, f);
  if (f == TableFormat::kMarkdown)
    fmt::print(out, "\nGrains and members: sizes as multiples of the paper's (4-8 mm grains, Table 3 wheel); "
                    "core-h: the worker's CPU time (all threads). Δ: the run minus the finest run of its scene "
                    "± the standard error of the difference; ~ marks a difference within two standard errors "
                    "of zero.\n");
}

// Per point: its beds' means combined, the spread between beds and one run's error.
void replicates(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  const TableFormat f = table_format(o.format);
  replicates_table(point_results(db, study, o.preset), f).print(out, f);
  if (f == TableFormat::kMarkdown) fmt::print(out, "\n{}\n", kReplicatesNote);
}

int export_table(ExportOptions o, const CliStreams& io) {
  const std::optional<std::string> study = study_name_or_report("export", o.study, o.preset, io.err);
  if (!study) return kExitBadInput;
  const std::string& name = *study;
  table_format(o.format);
  SqliteDb db = open_database_for_reading(o.db);
  if (!o.out.empty()) prepare_output(o.out, OutputKind::kFile, {o.db, o.study});
  std::ostringstream out;  // written whole at the end, or not at all
  if (o.table == "percent-change") percent_change(db, o, name, out);
  else if (o.table == "spread") spread_table(db, name, o.preset).print(out, table_format(o.format));
  else if (o.table == "slip-curve") slip_curve_table(slip_curve_rows(db, name, o.preset)).print(out, table_format(o.format));
  else if (o.table == "accuracy-cost") accuracy_cost(db, o, name, out);
  else if (o.table == "replicates") replicates(db, o, name, out);
  else series(db, o, name, out);
  if (o.out.empty()) io.out << out.str();
  else wheelsoil::write_file_atomically(o.out, out.str());
  const auto missing = runs_not_done(db, name, o.preset);
  if (!missing.empty())
    fmt::print(io.err, "campaign export: {} run(s) of {} preset {} are not done, their cells are '-': {}\n",
               missing.size(), name, o.preset, fmt::join(missing, "; "));
  return kExitOk;
}

}  // namespace

Subcommand add_export_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("export", "Export the paper's tables for a study from the database");
  auto o = std::make_shared<ExportOptions>();
  cmd->add_option("study", o->study, "study file or name")->required();
  cmd->add_option("--table", o->table, "percent-change, spread, slip-curve, series, accuracy-cost or replicates")
      ->required()->check(CLI::IsMember({"percent-change", "spread", "slip-curve", "series", "accuracy-cost",
                                         "replicates"}));
  cmd->add_option("--preset", o->preset, "preset (default: the study's default_preset)");
  cmd->add_option("--format", o->format, "md or csv")->check(CLI::IsMember({"md", "csv", "text"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "write to this file instead of standard output (its folders are created; "
                                   "written whole or not at all)");
  cmd->add_option("--work-dir", o->work_dir, "folder of the runs' series files (--table series)")
      ->capture_default_str();
  cmd->add_option("--series-interval", o->series_interval, "seconds per row of --table series")
      ->capture_default_str();
  add_store_options(*cmd, o->db);
  return {cmd, [o, &streams]() { return export_table(*o, streams); }};
}

}  // namespace campaign
