#pragma once
// What runs not yet done should cost: a model of core-seconds per step against soil
// spheres fitted to the done runs in the database. `campaign plan` prints it per run;
// `campaign report` projects the presets not yet run with it.
#include <map>
#include <string>

#include "scene/scene_file.hpp"
#include "store/sqlite_db.hpp"
#include "study/study.hpp"

namespace campaign {

// Core-seconds per step of a run with N soil spheres, c N^alpha: fitted by least
// squares in log-log to the done runs in the database (their CPU seconds, or wall x
// threads for runs recorded before CPU time was), so that the wheel's fixed share of
// a small run and the cache misses of a large one are both in the measured scaling.
// Fewer than 3 runs (or too narrow a range of N to fit a slope): alpha = 1 and c from
// their mean rate; none: 5e6 sphere-steps per core-second (results/reduced_runs.md).
struct CostModel {
  double c = 1.0 / 5e6, alpha = 1.0;
  std::string source = "no runs measured yet: assumed 5e6 sphere-steps per core-second";
  [[nodiscard]] double core_seconds_per_step(double spheres) const;
};

CostModel measured_cost_model(SqliteDb& db);

// Soil spheres the bed should hold: its volume at the solid fraction our beds reach
// (0.57, results/beds_and_wheels.md) over the mean volume of a grain.
double estimated_spheres(const SceneFile& scene);

struct RunCost {
  double simulated_seconds, steps, spheres, core_seconds;
};
RunCost estimated_run_cost(const SceneFile& scene, const CostModel& model);

// The status of every run in the database, by id.
std::map<std::string, std::string> run_statuses(SqliteDb& db);

// A preset's runs, how many are done (by id, in any study), and the estimated cost of the rest.
struct PresetCost {
  std::string preset;
  int runs = 0, done = 0;
  double core_seconds_left = 0.0;
};
PresetCost preset_cost(const Study& study, const std::map<std::string, std::string>& statuses,
                       const CostModel& model);
// Wall seconds for the rest on `workers` one-thread workers, each as fast as a core here
// (no more workers than runs left).
double estimated_wall_seconds(const PresetCost& cost, int workers);

}  // namespace campaign
