#include "report/paper_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace campaign {

namespace {

double column(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

}  // namespace

const char* const kPercentChangeNote =
    "Change = 100 (rough − flat) / |flat| ± its standard error (batch means of both runs, propagated); ~ marks a "
    "change within two standard errors of zero. The paper labels ω_p \"cycles/m\"; the values are angular "
    "wavenumbers in rad/m (PAPER.md §6).";

bool within_two_standard_errors(double value, double std_error) {
  return !std::isfinite(std_error) || !(std::abs(value) >= 2 * std_error);
}

PercentChangeGrid percent_change_grid(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(
      "SELECT slip, amplitude, wavenumber, drawbar_pull_pct, drawbar_pull_pct_se, torque_pct, torque_pct_se, "
      "run_id, flat_run_id FROM percent_change WHERE study = ? AND preset = ? ORDER BY slip, amplitude, wavenumber");
  q.bind(1, study).bind(2, preset);
  PercentChangeGrid grid;
  for (Statement& row : q.rows()) {
    const double a = column(row, 1), w = column(row, 2);
    // one rough run and one flat control per cell, or the table would be a guess
    const auto [cell, fresh] = grid.by_slip[column(row, 0)].try_emplace(
        {a, w}, PercentChangeCell{column(row, 3), column(row, 4), column(row, 5), column(row, 6)});
    if (!fresh)
      throw std::runtime_error(fmt::format(
          "two comparisons for slip {} A {} m ω_p {} rad/m (runs {} against {}, and another): the study has more "
          "than one run or flat control for that cell; give them different studies or presets",
          column(row, 0), a, w, row.column_text(7), row.column_text(8)));
    grid.amplitudes.insert(a);
    grid.wavenumbers.insert(w);
  }
  return grid;
}

std::string percent_change_text(double value, double std_error) {
  if (!std::isfinite(value)) return "-";
  return fmt::format("{:+.1f} ± {:.1f}{}", value, std_error, within_two_standard_errors(value, std_error) ? " ~" : "");
}

std::vector<PercentChangeTable> percent_change_tables(const PercentChangeGrid& grid, TableFormat format) {
  const bool csv = format == TableFormat::kCsv;
  std::vector<PercentChangeTable> out;
  for (const auto& [slip, cells] : grid.by_slip)
    for (const bool torque : {false, true}) {
      PercentChangeTable t{slip, torque,
                           fmt::format("slip {:.2f}: mean {} of the rough run against the flat control, %", slip,
                                       torque ? "driving torque" : "drawbar pull"),
                           {}};
      t.table.header = csv ? std::vector<std::string>{"slip", "quantity", "amplitude_mm"}
                           : std::vector<std::string>{"A (mm) \\ ω_p"};
      for (double w : grid.wavenumbers)
        t.table.header.push_back(csv ? fmt::format("{:g}", w) : fmt::format("{:g} \"cycles/m\" ({:g} rad/m)", w, w));
      for (double a : grid.amplitudes) {
        std::vector<std::string> row;
        if (csv) row = {number_cell(slip, 3), torque ? "torque" : "drawbar_pull"};
        row.push_back(fmt::format("{:g}", a * 1e3));
        for (double w : grid.wavenumbers) {
          const auto it = cells.find({a, w});
          if (it == cells.end()) {
            row.push_back("-");
            continue;
          }
          const double v = torque ? it->second.torque : it->second.drawbar_pull;
          const double se = torque ? it->second.torque_se : it->second.drawbar_pull_se;
          row.push_back(csv ? fmt::format("{:.6g}±{:.3g}", v, se) : percent_change_text(v, se));
        }
        t.table.rows.push_back(std::move(row));
      }
      out.push_back(std::move(t));
    }
  return out;
}

Table spread_table(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(
      "SELECT slip, amplitude, wavenumber, quantity, min, p25, median, p75, max FROM spreads "
      "WHERE study = ? AND preset = ? ORDER BY slip, quantity, amplitude, wavenumber");
  q.bind(1, study).bind(2, preset);
  Table t{{"slip", "quantity", "A (mm)", "ω_p (rad/m)", "min", "p25", "median", "p75", "max"}, {}};
  for (Statement& row : q.rows())
    t.rows.push_back({number_cell(column(row, 0), 3), row.column_text(3), fmt::format("{:g}", column(row, 1) * 1e3),
                      fmt::format("{:g}", column(row, 2)), number_cell(column(row, 4), 3),
                      number_cell(column(row, 5), 3), number_cell(column(row, 6), 3), number_cell(column(row, 7), 3),
                      number_cell(column(row, 8), 3)});
  return t;
}

std::vector<SlipCurveRow> slip_curve_rows(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(std::string(
      "SELECT run_id, experiment, slip, held_slip, drawbar_pull, drawbar_pull_se, torque, torque_se, sinkage, "
      "sinkage_se FROM run_results WHERE study = ? AND preset = ? AND status = 'done' AND ") + kFlatDriveRuns +
      " ORDER BY slip, run_id");
  q.bind(1, study).bind(2, preset);
  std::vector<SlipCurveRow> out;
  for (Statement& row : q.rows())
    out.push_back({row.column_text(0), row.column_text(1), column(row, 2), column(row, 3),
                   {column(row, 4), column(row, 5)}, {column(row, 6), column(row, 7)},
                   {column(row, 8), column(row, 9)}});
  return out;
}

Table slip_curve_table(const std::vector<SlipCurveRow>& rows) {
  Table t{{"slip", "held slip", "drawbar pull (N)", "torque (N m)", "sinkage (mm)", "run"}, {}};
  for (const SlipCurveRow& r : rows)
    t.rows.push_back({number_cell(r.slip, 3), number_cell(r.held_slip, 4),
                      error_cell(r.drawbar_pull.mean, r.drawbar_pull.std_error, 2),
                      error_cell(r.torque.mean, r.torque.std_error, 3),
                      error_cell(1e3 * r.sinkage.mean, 1e3 * r.sinkage.std_error, 2), r.run_id});
  return t;
}

}  // namespace campaign
