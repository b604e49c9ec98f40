#include "report/paper_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "report/replicates.hpp"

namespace campaign {

namespace {

double column(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

}  // namespace

const char* const kPercentChangeNote =
    "Change = 100 (rough − flat) / |flat| ± its standard error (batch means of both runs, propagated; with "
    "replicates, of both points' means over their beds, with the between-bed spread); ~ marks a "
    "change within two standard errors of zero. The paper labels ω_p \"cycles/m\"; the values are angular "
    "wavenumbers in rad/m (PAPER.md §6).";

bool within_two_standard_errors(double value, double std_error) {
  return !std::isfinite(std_error) || !(std::abs(value) >= 2 * std_error);
}

// 100 (rough - flat) / |flat| and its standard error to first order, the two taken as
// independent (the formula of view percent_change, on the points' combined means).
MeanWithError percent_change(const MeanWithError& rough, const MeanWithError& flat) {
  const double ratio = rough.mean / flat.mean;
  return {100.0 * (rough.mean - flat.mean) / std::abs(flat.mean),
          100.0 * std::sqrt(rough.std_error * rough.std_error + ratio * ratio * flat.std_error * flat.std_error) /
              std::abs(flat.mean)};
}

PercentChangeGrid percent_change_grid(SqliteDb& db, const std::string& study, const std::string& preset) {
  // points, so that replicates count once; a cell still has one rough point and one flat control
  const std::vector<PointResult> points =
      point_results(db, study, preset, "v.amplitude IS NOT NULL", "v.slip, v.amplitude, v.wavenumber, m.position");
  std::map<double, const PointResult*> flat;
  for (const PointResult& p : points)
    if (p.amplitude == 0 && !flat.try_emplace(p.slip, &p).second)
      throw std::runtime_error(fmt::format(
          "two flat controls for slip {} (runs {} and {}): the study has more than one flat run for that slip that "
          "differs in more than its bed's seed; give them different studies or presets",
          p.slip, flat.at(p.slip)->run_ids.front(), p.run_ids.front()));
  PercentChangeGrid grid;
  for (const PointResult& p : points) {
    const auto control = flat.find(p.slip);
    if (!(p.amplitude > 0) || control == flat.end()) continue;
    const PointResult& f = *control->second;
    const MeanWithError dp = percent_change(p.drawbar_pull.combined, f.drawbar_pull.combined);
    const MeanWithError torque = percent_change(p.torque.combined, f.torque.combined);
    const auto [cell, fresh] = grid.by_slip[p.slip].try_emplace(
        {p.amplitude, p.wavenumber}, PercentChangeCell{dp.mean, dp.std_error, torque.mean, torque.std_error});
    if (!fresh)
      throw std::runtime_error(fmt::format(
          "two comparisons for slip {} A {} m ω_p {} rad/m (runs {} against {}, and another): the study has more "
          "than one run for that cell that differs in more than its bed's seed; give them different studies or "
          "presets",
          p.slip, p.amplitude, p.wavenumber, p.run_ids.front(), f.run_ids.front()));
    grid.amplitudes.insert(p.amplitude);
    grid.wavenumbers.insert(p.wavenumber);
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
  std::vector<SlipCurveRow> out;
  for (const PointResult& p : point_results(db, study, preset, kFlatDriveRuns, "v.slip, v.run_id"))
    out.push_back({p.run_ids, p.experiment, p.slip, p.held_slip, p.drawbar_pull.combined, p.torque.combined,
                   p.sinkage.combined});
  return out;
}

Table slip_curve_table(const std::vector<SlipCurveRow>& rows) {
  Table t{{"slip", "held slip", "drawbar pull (N)", "torque (N m)", "sinkage (mm)", "run"}, {}};
  for (const SlipCurveRow& r : rows)
    t.rows.push_back({number_cell(r.slip, 3), number_cell(r.held_slip, 4),
                      error_cell(r.drawbar_pull.mean, r.drawbar_pull.std_error, 2),
                      error_cell(r.torque.mean, r.torque.std_error, 3),
                      error_cell(1e3 * r.sinkage.mean, 1e3 * r.sinkage.std_error, 2), runs_cell(r.run_ids)});
  return t;
}

}  // namespace campaign
