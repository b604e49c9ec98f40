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
#include "report/table.hpp"
#include "run/cost_model.hpp"
#include "run/run_scene.hpp"
#include "run/slurm_client.hpp"
#include "run/slurm_jobs.hpp"
#include "run/work_plan.hpp"
#include "store/campaign_store.hpp"
#include "store/database_file.hpp"

namespace campaign {

namespace {

struct PlanOptions {
  std::string study, preset, db = kDefaultDatabase, work_dir = ".campaign";
  int jobs = 0;
  std::string executor = "local";
  int threads = 1;                // slurm: threads per run
  int nodes = 1, cores_per_node = 0;  // slurm: the projection's cluster (0: this machine's cores)
  SlurmSettings slurm;
};

// Wall seconds for runs of the given walls on `slots` parallel slots, longest first,
// each to the slot that frees first (LPT list scheduling).
double packed_wall(std::vector<double> walls, int slots) {
  std::sort(walls.rbegin(), walls.rend());
  std::vector<double> ends(static_cast<size_t>(std::max(1, slots)), 0.0);
  for (double w : walls) *std::min_element(ends.begin(), ends.end()) += w;
  return *std::max_element(ends.begin(), ends.end());
}

// What `campaign run --executor slurm` would submit for the runs not done, without submitting.
void print_slurm_plan(const Study& study, const PlanOptions& o, const CostModel& model,
                      const std::map<std::string, RunStatus>& statuses, std::ostream& out) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < study.runs.size(); ++i) {
    const auto it = statuses.find(study.runs[i].id);
    // done runs and those a scheduler already holds are not submitted again
    if (it == statuses.end() || (it->second != RunStatus::kDone && !in_flight(it->second)))
      todo.push_back(i);
  }
  SlurmSettings s = o.slurm;
  s.threads = std::max(1, o.threads);
  s.work_dir = std::filesystem::absolute(o.work_dir);
  s.executable = s.work_dir / "bin" / "campaign-<content hash>";
  int max_array = 1001;
  std::optional<int> partition_max;
  std::string cluster = "no SLURM here: SLURM's default MaxArraySize 1001, no partition limit";
  try {
    SlurmClient::require_tools();
    const SlurmClient client;
    max_array = client.max_array_size();
    partition_max = client.partition_max_minutes(s.partition);
    cluster = fmt::format("from this cluster: MaxArraySize {}, partition MaxTime {}", max_array,
                          partition_max ? fmt::format("{} min", *partition_max) : std::string("unlimited"));
  } catch (const SlurmError&) {
  }
  const WorkPlan plan = plan_work(study, todo, s.work_dir / "beds");
  const std::vector<SlurmJobSpec> jobs = slurm_jobs(study, plan, s, model, max_array, partition_max, "<stamp>");
  fmt::print(out, "\n--executor slurm would submit {} job(s) for {} run(s) ({}):\n", jobs.size(), todo.size(), cluster);
  int beds = 0, arrays = 0;
  std::vector<double> walls;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const SlurmJobSpec& j = jobs[k];
    const bool bed = j.kind == SlurmJobSpec::Kind::kBed;
    (bed ? beds : arrays) += 1;
    fmt::print(out, "  job {}: {} {}: {}; --time {} ({})\n", k + 1, bed ? "bed" : "array", j.name,
               bed ? "builds bed " + j.bed_key
                   : fmt::format("{} task(s){}", j.runs.size(),
                                 j.after >= 0 ? fmt::format(", after job {}", j.after + 1) : ", bed cached"),
               j.time, j.time_rule);
    fmt::print(out, "    {}\n", sbatch_command_line(j, j.after >= 0 ? fmt::format("<job {}>", j.after + 1) : ""));
    if (!bed)
      for (size_t i : j.runs) walls.push_back(model.core_seconds(study.runs[i].scene) / s.threads);
  }
  double core_seconds = 0;
  for (double w : walls) core_seconds += w * s.threads;
  const int cores = o.cores_per_node > 0 ? o.cores_per_node : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int slots = std::max(1, o.nodes * (cores / s.threads));
  fmt::print(out, "{} bed job(s), {} array(s) of {} task(s), {} thread(s) each; estimated {:.1f} core-hours of runs "
                  "(beds not included), about {:.1f} h of wall time on {} node(s) of {} cores ({} runs at once), the "
                  "longest run {:.1f} h\n",
             beds, arrays, walls.size(), s.threads, core_seconds / 3600, packed_wall(walls, slots) / 3600, o.nodes,
             cores, slots, walls.empty() ? 0.0 : *std::max_element(walls.begin(), walls.end()) / 3600);
}

// With replicates: how many points and beds, and what the replicates beyond the first cost.
void print_replicates(const Study& study, const std::map<std::string, RunStatus>& statuses, const CostModel& model,
                      std::ostream& out) {
  if (study.replicates <= 1) return;
  int points = 0, extra = 0, extra_left = 0;
  double all_seconds = 0, extra_seconds = 0, extra_seconds_left = 0;
  for (const StudyRun& r : study.runs) {
    const double seconds = model.core_seconds(r.scene);
    all_seconds += seconds;
    if (r.replicate == 0) {
      ++points;
      continue;
    }
    ++extra;
    extra_seconds += seconds;
    const auto it = statuses.find(r.id);
    if (it == statuses.end() || it->second != RunStatus::kDone) {
      ++extra_left;
      extra_seconds_left += seconds;
    }
  }
  fmt::print(out,
             "replicates: {} beds of different seeds per point ({} points); replicates 1-{}: {} runs, {:.2f} of the "
             "study's {:.2f} core-hours ({} runs, {:.2f} core-hours not done)\n",
             study.replicates, points, study.replicates - 1, extra, extra_seconds / 3600, all_seconds / 3600,
             extra_left, extra_seconds_left / 3600);
}

int plan(const PlanOptions& o, const CliStreams& io) {
  const std::optional<Study> loaded = load_study_or_report("plan", o.study, o.preset, io.err);
  if (!loaded) return 2;
  const Study& study = *loaded;
  std::map<std::string, RunStatus> statuses;
  CostModel model;
  if (std::filesystem::exists(o.db)) {
    SqliteDb db = open_database_for_reading(o.db);
    statuses = run_statuses(db);
    model = measured_cost_model(db);
  }
  const std::filesystem::path beds = std::filesystem::path(o.work_dir) / "beds";
  Table t{{"run", "status", "bed", "sim s", "steps", "spheres~", "core-h~", "label"}, {}};
  const bool replicated = study.replicates > 1;  // a column for the replicate only when there are several
  if (replicated) t.header.insert(t.header.begin() + 3, "rep");
  for (const StudyRun& r : study.runs) {
    const auto it = statuses.find(r.id);
    const std::string status = it == statuses.end() ? "new" : std::string(status_text(it->second));
    const RunCost cost = estimated_run_cost(r.scene, model);
    t.rows.push_back({r.id, status, r.bed_key.substr(0, 8), fmt::format("{:.2f}", cost.simulated_seconds),
                      fmt::format("{:.0f}", cost.steps), fmt::format("{:.0f}", cost.spheres),
                      fmt::format("{:.3f}", cost.core_seconds / 3600), r.label});
    if (replicated) t.rows.back().insert(t.rows.back().begin() + 3, std::to_string(r.replicate));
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
  print_replicates(study, statuses, model, io.out);
  if (o.executor == "slurm") print_slurm_plan(study, o, model, statuses, io.out);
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
  cmd->add_option("--executor", o->executor, "slurm: also print the jobs and sbatch lines it would submit")
      ->check(CLI::IsMember({"local", "slurm"}))->capture_default_str();
  cmd->add_option("-t,--threads", o->threads, "slurm: threads per run (--cpus-per-task)")->capture_default_str();
  cmd->add_option("--nodes", o->nodes, "slurm: nodes to project the wall time on")->capture_default_str();
  cmd->add_option("--cores-per-node", o->cores_per_node, "slurm: cores per node (default: this machine's)");
  add_slurm_options(*cmd, o->slurm);
  return {cmd, [o, &streams]() { return plan(*o, streams); }};
}

}  // namespace campaign
