#include "report/accuracy_cost.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "report/replicates.hpp"

namespace campaign {

namespace {

double column(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

MeanWithError difference(const MeanWithError& a, const MeanWithError& b) {
  return {a.mean - b.mean, std::hypot(a.std_error, b.std_error)};
}

// One row per level: the replicates' means combined (report/replicates.hpp), the cost
// that of one run of the level (the mean over its replicates), the first run's id.
std::vector<AccuracyCostRow> combined_replicates(SqliteDb& db, const std::vector<AccuracyCostRow>& runs) {
  std::vector<std::string> ids;
  for (const AccuracyCostRow& r : runs) ids.push_back(r.run_id);
  std::vector<AccuracyCostRow> levels;
  for (const std::vector<std::size_t>& group : replicate_groups(db, ids)) {
    AccuracyCostRow level = runs[group.front()];
    level.wall_seconds = level.cpu_seconds = 0;
    for (std::size_t i : group) {
      level.run_ids.push_back(runs[i].run_id);
      level.wall_seconds += runs[i].wall_seconds / static_cast<double>(group.size());
      level.cpu_seconds += runs[i].cpu_seconds / static_cast<double>(group.size());
    }
    const ReplicateMeans means = combine_rows(runs, group);
    level.drawbar_pull = means.drawbar_pull.combined;
    level.torque = means.torque.combined;
    level.sinkage = means.sinkage.combined;
    levels.push_back(std::move(level));
  }
  return levels;
}

std::string scene_of(double slip, double amplitude, double wavenumber) {
  if (!(amplitude > 0)) return fmt::format("flat, slip {:.2f}", slip);
  return fmt::format("A {:g} mm, ω_p {:g} rad/m, slip {:.2f}", amplitude * 1e3, wavenumber, slip);
}

// "12.3 ± 0.4", "-" when missing; ~ when a difference is within two standard errors of zero
std::string cell(const MeanWithError& v, double scale, int digits, bool mark_unclear = false) {
  if (!std::isfinite(v.mean)) return "-";
  std::string s = fmt::format("{:.{}f}", v.mean * scale, digits);
  if (std::isfinite(v.std_error)) s += fmt::format(" ± {:.{}f}", v.std_error * scale, digits);
  if (mark_unclear && within_two_standard_errors(v.mean, v.std_error)) s += " ~";
  return s;
}

}  // namespace

std::vector<AccuracyCostRow> accuracy_cost_rows(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(
      "SELECT r.run_id, r.label, r.slip, r.amplitude, r.wavenumber, "
      "(SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'bed.min_diameter'), "
      "(SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'wheel.member_scale'), "
      "(SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'bed.depth'), "
      "(SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'drive.dt'), "
      "r.soil_particles, r.wheel_members, r.simulated_time, r.wall_seconds, "
      // a run recorded before CPU time was: its wall seconds times its threads
      "COALESCE(NULLIF(r.cpu_seconds, 0), r.wall_seconds * (SELECT threads FROM runs WHERE id = r.run_id)), "
      "r.drawbar_pull, r.drawbar_pull_se, r.torque, r.torque_se, r.sinkage, r.sinkage_se, "
      "COALESCE((SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'bed.fine_layer'), 0), "
      "COALESCE((SELECT value FROM run_params p WHERE p.run_id = r.run_id AND p.name = 'bed.coarse_scale'), 1) "
      "FROM run_results r JOIN study_runs m ON m.study = r.study AND m.preset = r.preset AND m.run_id = r.run_id "
      "WHERE r.study = ? AND r.preset = ? AND r.status = 'done' ORDER BY m.position");
  q.bind(1, study).bind(2, preset);
  std::vector<AccuracyCostRow> done;
  for (Statement& row : q.rows()) {
    AccuracyCostRow r;
    r.run_id = row.column_text(0);
    r.label = row.column_text(1);
    r.scene = scene_of(column(row, 2), column(row, 3), column(row, 4));
    r.grain_scale = column(row, 5) / 4e-3;  // the paper's smallest grain, Table 2
    r.member_scale = column(row, 6);
    r.depth = column(row, 7);
    r.dt = column(row, 8);
    r.soil_particles = row.column_int64(9);
    r.wheel_members = row.column_int64(10);
    r.steps = std::lround(column(row, 11) / r.dt);
    r.wall_seconds = column(row, 12);
    r.cpu_seconds = column(row, 13);
    r.drawbar_pull = {column(row, 14), column(row, 15)};
    r.torque = {column(row, 16), column(row, 17)};
    r.sinkage = {column(row, 18), column(row, 19)};
    r.fine_layer = column(row, 20);
    r.coarse_scale = column(row, 21);
    done.push_back(r);
  }
  std::map<std::string, std::vector<AccuracyCostRow>> by_scene;
  for (AccuracyCostRow& level : combined_replicates(db, done)) by_scene[level.scene].push_back(std::move(level));
  std::vector<AccuracyCostRow> out;
  for (auto& [scene, runs] : by_scene) {
    // cheapest first; the finest (most soil particles, then smallest step) is the reference
    std::sort(runs.begin(), runs.end(), [](const AccuracyCostRow& a, const AccuracyCostRow& b) {
      if (a.soil_particles != b.soil_particles) return a.soil_particles < b.soil_particles;
      return a.dt != b.dt ? a.dt > b.dt : a.run_id < b.run_id;  // ties: one order on every machine
    });
    const AccuracyCostRow reference = runs.back();
    for (AccuracyCostRow& r : runs) {
      r.finest = r.run_id == reference.run_id;
      r.drawbar_pull_diff = r.finest ? MeanWithError{0, 0} : difference(r.drawbar_pull, reference.drawbar_pull);
      r.torque_diff = r.finest ? MeanWithError{0, 0} : difference(r.torque, reference.torque);
      r.sinkage_diff = r.finest ? MeanWithError{0, 0} : difference(r.sinkage, reference.sinkage);
      out.push_back(r);
    }
  }
  return out;
}

Table accuracy_cost_table(const std::vector<AccuracyCostRow>& rows, TableFormat format) {
  const bool csv = format == TableFormat::kCsv;
  Table t;
  if (csv)
    t.header = {"scene", "grain_scale", "member_scale", "depth_m", "dt_s", "soil_particles", "wheel_members",
                "steps", "wall_s", "cpu_s", "drawbar_pull_N", "drawbar_pull_se", "torque_Nm", "torque_se",
                "sinkage_m", "sinkage_se", "drawbar_pull_diff", "torque_diff", "sinkage_diff", "fine_layer_m",
                "coarse_scale", "run"};
  else
    t.header = {"scene", "grains", "members", "depth (m)", "dt (s)", "soil", "wheel", "steps", "wall (s)",
                "core-h", "drawbar pull (N)", "torque (N m)", "sinkage (mm)", "Δ pull (N)", "Δ torque (N m)",
                "Δ sinkage (mm)", "run"};
  for (const AccuracyCostRow& r : rows) {
    if (csv) {
      const auto g = [](double v) { return fmt::format("{:.8g}", v); };
      t.rows.push_back({r.scene, g(r.grain_scale), g(r.member_scale), g(r.depth), g(r.dt),
                        std::to_string(r.soil_particles), std::to_string(r.wheel_members), std::to_string(r.steps),
                        g(r.wall_seconds), g(r.cpu_seconds), g(r.drawbar_pull.mean), g(r.drawbar_pull.std_error),
                        g(r.torque.mean), g(r.torque.std_error), g(r.sinkage.mean), g(r.sinkage.std_error),
                        g(r.drawbar_pull_diff.mean), g(r.torque_diff.mean), g(r.sinkage_diff.mean),
                        g(r.fine_layer), g(r.coarse_scale), r.run_id});
      continue;
    }
    const auto diff = [&r](const MeanWithError& d, double scale, int digits) {
      return r.finest ? std::string("finest") : cell(d, scale, digits, /*mark_unclear=*/true);
    };
    // a two-resolution bed: "1× on 2× below 40 mm"
    const std::string grains = r.fine_layer > 0 ? fmt::format("{:g}× on {:g}× below {:g} mm", r.grain_scale,
                                                              r.grain_scale * r.coarse_scale, r.fine_layer * 1e3)
                                                : fmt::format("{:g}×", r.grain_scale);
    t.rows.push_back({r.scene, grains, fmt::format("{:g}×", r.member_scale),
                      fmt::format("{:g}", r.depth), fmt::format("{:.3g}", r.dt), std::to_string(r.soil_particles),
                      std::to_string(r.wheel_members), std::to_string(r.steps), fmt::format("{:.0f}", r.wall_seconds),
                      std::isfinite(r.cpu_seconds) ? fmt::format("{:.3f}", r.cpu_seconds / 3600) : "-",
                      cell(r.drawbar_pull, 1, 2), cell(r.torque, 1, 3), cell(r.sinkage, 1e3, 2),
                      diff(r.drawbar_pull_diff, 1, 2), diff(r.torque_diff, 1, 3), diff(r.sinkage_diff, 1e3, 2),
                      runs_cell(r.run_ids)});
  }
  return t;
}

}  // namespace campaign
