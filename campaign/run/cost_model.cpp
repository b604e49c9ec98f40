#include "run/cost_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "terra/soil_bed.hpp"

namespace campaign {

namespace {

// Spheres of diameters uniform in [a, b] in a packed layer of the bed `thickness` deep.
double spheres_in_layer(const SceneFile& s, double a, double b, double thickness) {
  return 0.57 * s.bed.width * s.bed.length * thickness / terra::mean_sphere_volume(a, b);
}

}  // namespace

double estimated_spheres(const SceneFile& s) {
  const double a = s.block.min_diameter, b = s.block.max_diameter;
  if (!s.block.base.enabled()) return spheres_in_layer(s, a, b, s.bed.depth);
  // two resolutions: the top pour with its overfill, less what the carve takes above the
  // troughs (the peak-to-peak and a grain), reaches that far below the troughs, so on
  // average one amplitude more below the surface
  const double A = s.bed.profile.amplitude, k = s.block.base.scale;
  const double fine = std::min(s.bed.depth, s.block.base.top_height * (1 + s.block.overfill) - A - b);
  return spheres_in_layer(s, a, b, fine) + spheres_in_layer(s, k * a, k * b, s.bed.depth - fine);
}

double scheduled_time(const SceneFile& s) { return s.drive.rest_time + s.drive.ramp_time + s.drive.hold_time; }

double CostModel::core_seconds_per_step(double spheres) const { return c * std::pow(spheres, alpha); }

double CostModel::core_seconds(const SceneFile& s) const {
  return core_seconds_per_step(estimated_spheres(s)) * scheduled_time(s) / s.drive.dt;
}

CostModel measured_cost_model(SqliteDb& db) {
  CostModel m;
  Statement q = db.prepare(
      "SELECT r.soil_particles, COALESCE(NULLIF(r.cpu_seconds, 0), r.wall_seconds * r.threads) / (r.simulated_time / p.value) "
      "FROM runs r JOIN run_params p ON p.run_id = r.id AND p.name = 'drive.dt' "
      "WHERE r.status = 'done' AND r.wall_seconds > 0 AND r.soil_particles > 0 AND r.resumed_from_step = 0");
  std::vector<double> x, y;  // log N, log core-seconds per step
  for (Statement& row : q.rows()) {
    x.push_back(std::log(row.column_double(0)));
    y.push_back(std::log(row.column_double(1)));
  }
  Statement beds = db.prepare("SELECT MAX(build_seconds / particles) FROM beds WHERE particles > 0 AND build_seconds > 0");
  if (beds.step() && !beds.column_is_null(0)) m.bed_seconds_per_sphere = beds.column_double(0);
  const double n = static_cast<double>(x.size());
  if (x.empty()) return m;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0, sxy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  const bool fit = x.size() >= 3 && sxx / n > 0.25;  // N spread over more than a factor ~1.6
  m.alpha = fit ? sxy / sxx : 1.0;
  m.c = std::exp(my - m.alpha * mx);
  double scatter = 0;
  for (size_t k = 0; k < x.size(); ++k) scatter += std::pow(y[k] - std::log(m.c) - m.alpha * x[k], 2);
  m.source = fmt::format("measured on {} done runs in {}: core-s per step = {:.3g} N^{:.2f}, scatter ×{:.2f}",
                         x.size(), db.path(), m.c, m.alpha, std::exp(std::sqrt(scatter / n)));
  return m;
}

CostModel measured_cost_model(const std::filesystem::path& db_path) {
  if (!std::filesystem::exists(db_path)) return {};
  SqliteDb db = SqliteDb::open(db_path.string(), OpenMode::ReadOnly);
  return measured_cost_model(db);
}

RunCost estimated_run_cost(const SceneFile& scene, const CostModel& model) {
  RunCost cost{};
  cost.simulated_seconds = scheduled_time(scene);
  cost.steps = cost.simulated_seconds / scene.drive.dt;
  cost.spheres = estimated_spheres(scene);
  cost.core_seconds = model.core_seconds(scene);
  return cost;
}

std::map<std::string, RunStatus> run_statuses(SqliteDb& db) {
  std::map<std::string, RunStatus> out;
  Statement q = db.prepare("SELECT id, status FROM runs");
  for (Statement& row : q.rows()) out[row.column_text(0)] = parse_run_status(row.column_text(1));
  return out;
}

PresetCost preset_cost(const Study& study, const std::map<std::string, RunStatus>& statuses,
                       const CostModel& model) {
  PresetCost cost{study.preset, static_cast<int>(study.runs.size()), 0, 0.0};
  for (const StudyRun& r : study.runs) {
    const auto it = statuses.find(r.id);
    if (it != statuses.end() && it->second == RunStatus::kDone) ++cost.done;
    else cost.core_seconds_left += model.core_seconds(r.scene);
  }
  return cost;
}

double estimated_wall_seconds(const PresetCost& cost, int workers) {
  return cost.core_seconds_left / std::max(1, std::min(workers, cost.runs - cost.done));
}

}  // namespace campaign
