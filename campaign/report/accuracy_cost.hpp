#pragma once
// The accuracy-cost table (issue #6): for each run of a fidelity-ladder study, what
// it cost (particles, steps, CPU seconds) and its means with their standard errors,
// against the finest run of the same scene. `campaign export --table accuracy-cost`
// prints it; the figure of error against cost draws the same rows.
#include <string>
#include <vector>

#include "report/paper_tables.hpp"
#include "report/table.hpp"
#include "store/sqlite_db.hpp"

namespace campaign {

struct AccuracyCostRow {
  std::string run_id, label;  // the level's first run (replicate 0)
  std::vector<std::string> run_ids;  // all its replicates' runs (report/replicates.hpp), first run first
  std::string scene;  // "flat, slip 0.30" or "A 19.5 mm, ω_p 32.2 rad/m, slip 0.05"
  double grain_scale = 0.0;   // smallest grain / the paper's 4 mm
  double member_scale = 0.0, depth = 0.0, dt = 0.0;
  double fine_layer = 0.0, coarse_scale = 1.0;  // a two-resolution bed's (bed.fine_layer; 0: one resolution)
  long soil_particles = 0, wheel_members = 0;
  long steps = 0;
  // cpu: the workers' CPU seconds; for a run recorded before they were (schema 3), its
  // wall seconds times its threads; with replicates, the mean over them (one run's cost)
  double wall_seconds = 0.0, cpu_seconds = 0.0;
  MeanWithError drawbar_pull, torque, sinkage;
  // this run minus the scene's finest run (most soil particles), and the standard
  // error of that difference (independent runs); zero for the finest itself
  MeanWithError drawbar_pull_diff, torque_diff, sinkage_diff;
  bool finest = false;
};

// The done runs of the study's preset, replicates of a level combined, grouped by scene,
// each group from the cheapest to the finest level.
std::vector<AccuracyCostRow> accuracy_cost_rows(SqliteDb& db, const std::string& study, const std::string& preset);

Table accuracy_cost_table(const std::vector<AccuracyCostRow>& rows, TableFormat format);

}  // namespace campaign
