#pragma once
// What a run should cost, before it runs: `campaign plan`'s estimate, and the default
// time limit of `campaign run --executor slurm` (slurm_jobs.hpp).
#include <string>

#include "scene/scene_file.hpp"

namespace campaign {

// Soil spheres the bed should hold: its volume at the solid fraction our beds reach
// (0.57, results/beds_and_wheels.md) over the mean volume of a grain with diameters
// uniform in [a, b] (E[d^3] = (b^4 - a^4) / (4 (b - a))).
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
  double core_seconds_per_step(double spheres) const;
  // The whole run: steps of the drive at the bed's estimated spheres.
  double core_seconds(const SceneFile& s) const;
};

// Fitted to the database at db_path (the default model when it does not exist).
CostModel measured_cost_model(const std::string& db_path);

}  // namespace campaign
