// campaign plan <study.yaml> [--preset P]: the runs and beds a study would make,
// which are already done, and what the rest should cost, without running anything.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <algorithm>
#include <map>
#include <memory>
#include <numeric>
#include <thread>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "report/table.hpp"
#include "run/run_scene.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"

namespace campaign {

namespace {

struct PlanOptions {
  std::string study, preset, db = kDefaultDatabase, work_dir = ".campaign";
  int jobs = 0;
};

// Soil spheres the bed should hold: its volume at the solid fraction our beds
// reach (0.57, results/beds_and_wheels.md) over the mean volume of a grain with
// diameters uniform in [a, b] (E[d^3] = (b^4 - a^4) / (4 (b - a))).
double estimated_spheres(const SceneFile& s) {
  const double a = s.block.min_diameter, b = s.block.max_diameter;
  const double d3 = b > a ? (b * b * b * b - a * a * a * a) / (4 * (b - a)) : a * a * a;
  return 0.57 * s.bed.width * s.bed.length * s.bed.depth / (M_PI / 6 * d3);
}

// Core-seconds per step of a run with N soil spheres, c N^alpha: fitted by least
// squares in log-log to the done runs in the database (their CPU seconds, or wall x
// threads for runs recorded before CPU time was), so that the wheel's fixed share of
// a small run and the cache misses of a large one are both in the measured scaling.
// Fewer than 3 runs (or too narrow a range of N to fit a slope): alpha = 1 and c from
// their mean rate; none: 5e6 sphere-steps per core-second (results/reduced_runs.md).
struct CostModel {
  double c = 1.0 / 5e6, alpha = 1.0;
  std::string source = "no runs measured yet: assumed 5e6 sphere-steps per core-second";
  double core_seconds_per_step(double spheres) const { return c * std::pow(spheres, alpha); }
};

CostModel measured_cost_model(const std::string& db_path) {
  CostModel m;
  if (!std::filesystem::exists(db_path)) return m;
  SqliteDb db = open_database_for_reading(db_path);
  Statement q = db.prepare(
      "SELECT r.soil_particles, COALESCE(NULLIF(r.cpu_seconds, 0), r.wall_seconds * r.threads) / (r.simulated_time / p.value) "
      "FROM runs r JOIN run_params p ON p.run_id = r.id AND p.name = 'drive.dt' "
      "WHERE r.status = 'done' AND r.wall_seconds > 0 AND r.soil_particles > 0 AND r.resumed_from_step = 0");
  std::vector<double> x, y;  // log N, log core-seconds per step
  for (Statement& row : q.rows()) {
    x.push_back(std::log(row.column_double(0)));
    y.push_back(std::log(row.column_double(1)));
  }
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
                         x.size(), db_path, m.c, m.alpha, std::exp(std::sqrt(scatter / n)));
  return m;
}

std::map<std::string, std::string> stored_statuses(const std::string& db_path) {
  std::map<std::string, std::string> out;
  if (!std::filesystem::exists(db_path)) return out;
  SqliteDb db = open_database_for_reading(db_path);
  Statement q = db.prepare("SELECT id, status FROM runs");
  for (Statement& row : q.rows()) out[row.column_text(0)] = row.column_text(1);
  return out;
}

int plan(const PlanOptions& o, const CliStreams& io) {
  const std::optional<Study> loaded = load_study_or_report("plan", o.study, o.preset, io.err);
  if (!loaded) return 2;
  const Study& study = *loaded;
  const auto statuses = stored_statuses(o.db);
  const CostModel model = measured_cost_model(o.db);
  const std::filesystem::path beds = std::filesystem::path(o.work_dir) / "beds";
  Table t{{"run", "status", "bed", "sim s", "steps", "spheres~", "core-h~", "label"}, {}};
  double core_seconds = 0;
  int done = 0;
  for (const StudyRun& r : study.runs) {
    const auto it = statuses.find(r.id);
    const std::string status = it == statuses.end() ? "new" : it->second;
    const terra::WheelTestParams& d = r.scene.drive;
    const double sim = d.rest_time + d.ramp_time + d.hold_time, steps = sim / d.dt;
    const double spheres = estimated_spheres(r.scene);
    const double cost = model.core_seconds_per_step(spheres) * steps;
    if (status == "done") ++done;
    else core_seconds += cost;
    t.rows.push_back({r.id, status, r.bed_key.substr(0, 8), fmt::format("{:.2f}", sim), fmt::format("{:.0f}", steps),
                      fmt::format("{:.0f}", spheres), fmt::format("{:.3f}", cost / 3600), r.label});
  }
  fmt::print(io.out, "study {} (preset {} of: {}) from {}\n", study.name, study.preset,
             fmt::join(study.presets, ", "), study.file);
  if (!study.description.empty()) fmt::print(io.out, "{}\n", study.description);
  t.print(io.out, TableFormat::kText);
  int cached = 0;
  const auto bed_list = study_beds(study);
  for (const auto& [key, run] : bed_list) cached += std::filesystem::exists(bed_path(beds, run->scene));
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  // -j N estimates for N workers, each as fast as one core here (a bigger node's
  // projection); without it, this machine's cores
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  fmt::print(io.out,
             "{} runs ({} done, {} to run{}); {} beds ({} cached in {}, {} to build)\n"
             "estimated cost of the runs left: {:.2f} core-hours, about {:.0f} min on {} worker(s) "
             "(beds not included; {})\n",
             study.runs.size(), done, study.runs.size() - done,
             study.merged_duplicates ? fmt::format(", {} duplicates merged", study.merged_duplicates) : "",
             bed_list.size(), cached, beds.string(), bed_list.size() - cached, core_seconds / 3600,
             core_seconds / std::max(1, std::min(jobs, static_cast<int>(study.runs.size()) - done)) / 60, jobs,
             model.source);
  return 0;
}

}  // namespace

Subcommand add_plan_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "plan", "List the runs and beds a study would make, which are done, and the estimated cost");
  auto o = std::make_shared<PlanOptions>();
  cmd->add_option("study", o->study, "study file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--preset", o->preset, "preset (default: the study's default_preset)");
  cmd->add_option("-j,--jobs", o->jobs, "workers to estimate the wall time for (default: cores)");
  add_store_options(*cmd, o->db);
  cmd->add_option("--work-dir", o->work_dir, "folder of the bed cache and runs")->capture_default_str();
  return {cmd, [o, &streams]() { return plan(*o, streams); }};
}

}  // namespace campaign
