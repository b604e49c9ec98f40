// campaign export <study> --table percent-change|spread|slip-curve|series|accuracy-cost:
// the paper's tables from the database (PAPER.md §7; Figs. 5, 7, 12, 13) and the
// fidelity ladder's (report/accuracy_cost.hpp), as Markdown or CSV.
#include <CLI/CLI.hpp>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/output_path.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "report/accuracy_cost.hpp"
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

std::string num(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }
std::string with_error(double v, double se, int digits) {
  if (!std::isfinite(v)) return "-";
  return std::isfinite(se) ? fmt::format("{:.{}f} ± {:.{}f}", v, digits, se, digits) : num(v, digits);
}
double column(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

// Figs. 12b, 13b: for each slip, amplitude x wavenumber of the change against the flat control.
void percent_change(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  const TableFormat f = table_format(o.format);
  Statement q = db.prepare(
      "SELECT slip, amplitude, wavenumber, drawbar_pull_pct, drawbar_pull_pct_se, torque_pct, torque_pct_se, "
      "run_id, flat_run_id FROM percent_change WHERE study = ? AND preset = ? ORDER BY slip, amplitude, wavenumber");
  q.bind(1, study).bind(2, o.preset);
  struct Cell {
    double dp, dp_se, tq, tq_se;
  };
  std::map<double, std::map<std::pair<double, double>, Cell>> by_slip;
  std::set<double> amplitudes, wavenumbers;
  for (Statement& row : q.rows()) {
    const double a = column(row, 1), w = column(row, 2);
    // one rough run and one flat control per cell, or the table would be a guess
    auto [cell, fresh] = by_slip[column(row, 0)].try_emplace({a, w}, Cell{column(row, 3), column(row, 4),
                                                                          column(row, 5), column(row, 6)});
    if (!fresh)
      throw std::runtime_error(fmt::format(
          "two comparisons for slip {} A {} m ω_p {} rad/m (runs {} against {}, and another): the study has more "
          "than one run or flat control for that cell; give them different studies or presets", column(row, 0),
          a, w, row.column_text(7), row.column_text(8)));
    amplitudes.insert(a);
    wavenumbers.insert(w);
  }
  const auto cell = [](double v, double se) {
    if (!std::isfinite(v)) return std::string("-");
    // ~: the change is within two standard errors of zero (not distinguishable)
    const bool unclear = !std::isfinite(se) || std::abs(v) < 2 * se;
    return fmt::format("{:+.1f} ± {:.1f}{}", v, se, unclear ? " ~" : "");
  };
  for (const auto& [slip, cells] : by_slip)
    for (const bool torque : {false, true}) {
      if (f == TableFormat::kMarkdown)
        fmt::print(out, "\n### slip {:.2f}: mean {} of the rough run against the flat control, %\n\n", slip,
                   torque ? "driving torque" : "drawbar pull");
      Table t;
      t.header.push_back(f == TableFormat::kCsv ? "slip,quantity,amplitude_mm" : "A (mm) \\ ω_p");
      if (f == TableFormat::kCsv) t.header = {"slip", "quantity", "amplitude_mm"};
      for (double w : wavenumbers)
        t.header.push_back(f == TableFormat::kCsv ? fmt::format("{:g}", w)
                                                  : fmt::format("{:g} \"cycles/m\" ({:g} rad/m)", w, w));
      for (double a : amplitudes) {
        std::vector<std::string> row;
        if (f == TableFormat::kCsv) row = {num(slip, 3), torque ? "torque" : "drawbar_pull"};
        row.push_back(fmt::format("{:g}", a * 1e3));
        for (double w : wavenumbers) {
          const auto it = cells.find({a, w});
          if (it == cells.end()) row.push_back("-");
          else if (f == TableFormat::kCsv)
            row.push_back(fmt::format("{:.6g}±{:.3g}", torque ? it->second.tq : it->second.dp,
                                      torque ? it->second.tq_se : it->second.dp_se));
          else row.push_back(torque ? cell(it->second.tq, it->second.tq_se) : cell(it->second.dp, it->second.dp_se));
        }
        t.rows.push_back(std::move(row));
      }
      t.print(out, f);
    }
  if (f == TableFormat::kMarkdown)
    fmt::print(out, "\nChange = 100 (rough − flat) / |flat| ± its standard error (batch means of both runs, "
                    "propagated); ~ marks a change within two standard errors of zero. The paper labels ω_p "
                    "\"cycles/m\"; the values are angular wavenumbers in rad/m (PAPER.md §6).\n");
}

// Figs. 12a, 13a: min, quartiles and max per profile and slip.
void spread(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  Statement q = db.prepare(
      "SELECT slip, amplitude, wavenumber, quantity, min, p25, median, p75, max FROM spreads "
      "WHERE study = ? AND preset = ? ORDER BY slip, quantity, amplitude, wavenumber");
  q.bind(1, study).bind(2, o.preset);
  Table t{{"slip", "quantity", "A (mm)", "ω_p (rad/m)", "min", "p25", "median", "p75", "max"}, {}};
  for (Statement& row : q.rows())
    t.rows.push_back({num(column(row, 0), 3), row.column_text(3), fmt::format("{:g}", column(row, 1) * 1e3),
                      fmt::format("{:g}", column(row, 2)), num(column(row, 4), 3), num(column(row, 5), 3),
                      num(column(row, 6), 3), num(column(row, 7), 3), num(column(row, 8), 3)});
  t.print(out, table_format(o.format));
}

// Fig. 5: slip against drawbar pull, torque and sinkage.
void slip_curve(SqliteDb& db, const ExportOptions& o, const std::string& study, std::ostream& out) {
  Statement q = db.prepare(
      "SELECT slip, held_slip, drawbar_pull, drawbar_pull_se, torque, torque_se, sinkage, sinkage_se, run_id "
      "FROM run_results WHERE study = ? AND preset = ? AND status = 'done' ORDER BY slip");
  q.bind(1, study).bind(2, o.preset);
  Table t{{"slip", "held slip", "drawbar pull (N)", "torque (N m)", "sinkage (mm)", "run"}, {}};
  for (Statement& row : q.rows())
    t.rows.push_back({num(column(row, 0), 3), num(column(row, 1), 4), with_error(column(row, 2), column(row, 3), 2),
                      with_error(column(row, 4), column(row, 5), 3),
                      with_error(1e3 * column(row, 6), 1e3 * column(row, 7), 2), row.column_text(8)});
  t.print(out, table_format(o.format));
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
        t.rows.push_back({row.column_text(0), num(time[k], 3), num(sum_t / n, 4), num(1e3 * sum_s / n, 3)});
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

int export_table(ExportOptions o, const CliStreams& io) {
  const std::optional<std::string> study = study_name_or_report("export", o.study, o.preset, io.err);
  if (!study) return kExitBadInput;
  const std::string& name = *study;
  table_format(o.format);
  SqliteDb db = open_database_for_reading(o.db);
  if (!o.out.empty()) prepare_output(o.out, OutputKind::kFile, {o.db, o.study});
  std::ostringstream out;  // written whole at the end, or not at all
  if (o.table == "percent-change") percent_change(db, o, name, out);
  else if (o.table == "spread") spread(db, o, name, out);
  else if (o.table == "slip-curve") slip_curve(db, o, name, out);
  else if (o.table == "accuracy-cost") accuracy_cost(db, o, name, out);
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
  cmd->add_option("--table", o->table, "percent-change, spread, slip-curve, series or accuracy-cost")
      ->required()->check(CLI::IsMember({"percent-change", "spread", "slip-curve", "series", "accuracy-cost"}));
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
