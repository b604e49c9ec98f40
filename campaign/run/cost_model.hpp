#pragma once
// What a run should cost, before it runs: `campaign plan`'s estimate per run, the
// projection of the presets not yet run in `campaign report`, and the default time
// limits of `campaign run --executor slurm` (slurm_jobs.hpp).
#include <filesystem>
#include <map>
#include <string>

#include "run/run_status.hpp"
#include "scene/scene_file.hpp"
#include "store/sqlite_db.hpp"
#include "study/study.hpp"

namespace campaign {

// Soil spheres the bed should hold: its volume at the solid fraction our beds reach
// (0.57, results/beds_and_wheels.md) over the mean volume of a grain
// (terra::mean_sphere_volume); with two resolutions, each layer's.
double estimated_spheres(const SceneFile& s);

// Simulated seconds of the drive: rest, ramp and hold.
double scheduled_time(const SceneFile& s);

// Core-seconds per step of a run with N soil spheres, c N^alpha: fitted by least
// squares in log-log to the done runs in the database (their CPU seconds, or wall x
// threads for runs recorded before CPU time was), so that the wheel's fixed share of
// a small run and the cache misses of a large one are both in the measured scaling.
// Fewer than 3 runs (or too narrow a range of N to fit a slope): alpha = 1 and c from
// their mean rate; none: 5e6 sphere-steps per core-second (results/reduced_runs.md).
struct CostModel {
  double c = 1.0 / 5e6, alpha = 1.0;
  std::string source = "no runs measured yet: assumed 5e6 sphere-steps per core-second";
  // Bed builds: the slowest wall seconds per sphere of the beds in the database (0: none).
  double bed_seconds_per_sphere = 0.0;
  [[nodiscard]] double core_seconds_per_step(double spheres) const;
  // The whole run: steps of the drive at the bed's estimated spheres.
  [[nodiscard]] double core_seconds(const SceneFile& s) const;
};

// Fitted to the database.
CostModel measured_cost_model(SqliteDb& db);
// Fitted to the database at db_path, opened read-only (the default model when it does not exist).
CostModel measured_cost_model(const std::filesystem::path& db_path);

// One run's estimate, as `campaign plan` lists it.
struct RunCost {
  double simulated_seconds, steps, spheres, core_seconds;
};
RunCost estimated_run_cost(const SceneFile& scene, const CostModel& model);

// The status of every run in the database, by id.
std::map<std::string, RunStatus> run_statuses(SqliteDb& db);

// A preset's runs, how many are done (by id, in any study), and the estimated cost of the rest.
struct PresetCost {
  std::string preset;
  int runs = 0, done = 0;
  double core_seconds_left = 0.0;
};
PresetCost preset_cost(const Study& study, const std::map<std::string, RunStatus>& statuses,
                       const CostModel& model);
// Wall seconds for the rest on `workers` one-thread workers, each as fast as a core here
// (no more workers than runs left).
double estimated_wall_seconds(const PresetCost& cost, int workers);

}  // namespace campaign
