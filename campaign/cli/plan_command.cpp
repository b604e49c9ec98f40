// campaign plan <study.yaml> [--preset P]: the runs and beds a study would make,
// which are already done, and what the rest should cost, without running anything.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <algorithm>
#include <map>
#include <memory>
#include <thread>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "report/cost_model.hpp"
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

int plan(const PlanOptions& o, const CliStreams& io) {
  const std::optional<Study> loaded = load_study_or_report("plan", o.study, o.preset, io.err);
  if (!loaded) return 2;
  const Study& study = *loaded;
  std::map<std::string, std::string> statuses;
  CostModel model;
  if (std::filesystem::exists(o.db)) {
    SqliteDb db = open_database_for_reading(o.db);
    statuses = run_statuses(db);
    model = measured_cost_model(db);
  }
  const std::filesystem::path beds = std::filesystem::path(o.work_dir) / "beds";
  Table t{{"run", "status", "bed", "sim s", "steps", "spheres~", "core-h~", "label"}, {}};
  for (const StudyRun& r : study.runs) {
    const auto it = statuses.find(r.id);
    const std::string status = it == statuses.end() ? "new" : it->second;
    const RunCost cost = estimated_run_cost(r.scene, model);
    t.rows.push_back({r.id, status, r.bed_key.substr(0, 8), fmt::format("{:.2f}", cost.simulated_seconds),
                      fmt::format("{:.0f}", cost.steps), fmt::format("{:.0f}", cost.spheres),
                      fmt::format("{:.3f}", cost.core_seconds / 3600), r.label});
  }
  const PresetCost left = preset_cost(study, statuses, model);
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
             study.runs.size(), left.done, study.runs.size() - left.done,
             study.merged_duplicates ? fmt::format(", {} duplicates merged", study.merged_duplicates) : "",
             bed_list.size(), cached, beds.string(), bed_list.size() - cached, left.core_seconds_left / 3600,
             estimated_wall_seconds(left, jobs) / 60, jobs, model.source);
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
