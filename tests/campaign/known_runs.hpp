#pragma once
// Known rows for the tests of what reads the database (campaign plot, campaign report):
// a done run's outcome with given means, and a run's series file of known shape.
#include <cmath>

#include "run/outcome.hpp"
#include "terra/time_series.hpp"

namespace known_runs {

// Drawbar pull and torque means (standard errors 0.5 N and 0.1 N m), quartiles and
// extremes around them; sinkage 10 ± 1 mm; a 3 s run averaged over 1 to 3 s.
inline campaign::RunOutcome outcome(double dp, double torque) {
  campaign::RunOutcome o;
  o.status = campaign::RunStatus::kDone;
  o.simulated_time = 3.0;
  o.window_start = 1.0;
  o.window_end = 3.0;
  o.metrics["drawbar_pull"] = {{"mean", dp}, {"std_error", 0.5}, {"min", dp - 3}, {"p25", dp - 1},
                               {"p50", dp},  {"p75", dp + 1},    {"max", dp + 4}};
  o.metrics["torque"] = {{"mean", torque}, {"std_error", 0.1}, {"min", torque - 1}, {"p25", torque - 0.3},
                         {"p50", torque},  {"p75", torque + 0.2}, {"max", torque + 1}};
  o.metrics["sinkage"] = {{"mean", 0.01}, {"std_error", 0.001}};
  return o;
}

// 3000 rows over 3 s at 0.1 m/s, as a run's series file holds them.
inline terra::TimeSeries synthetic_series(double amplitude, double wavenumber) {
  terra::TimeSeries s;
  for (const char* name : {"time", "x", "z", "drawbar_pull", "torque", "sinkage", "slip", "contacts"})
    s.columns.push_back({name, "", ""});
  s.values.resize(s.columns.size());
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k, x = 0.1 * t, profile = amplitude * std::sin(wavenumber * x);
    const double sinkage = 0.01 + 0.3 * profile;
    const double row[] = {t, x, profile - sinkage + 0.125, 10 + 5 * std::sin(40 * t), 3 + std::cos(40 * t), sinkage,
                          0.3, 100.0};
    for (std::size_t c = 0; c < s.columns.size(); ++c) s.values[c].push_back(row[c]);
  }
  return s;
}

// A fidelity ladder: one flat scene at grains 1, 2 and 4 times the paper's.
inline const char* kLadderStudy = R"(study: ladder
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.08 m}
  drive: {slip: 0.3, hold: 3 s, dt_fraction: 0.45}
matrix:
  - rows: [{bed.grain_scale: 1}, {bed.grain_scale: 2}, {bed.grain_scale: 4}]
)";

}  // namespace known_runs
