#pragma once
// What a worker reports for one run: its status and every window statistic. The
// worker writes it as a small YAML file (atomically: temp file, then rename) and
// the coordinator reads it and commits it to the database in one transaction.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "run/run_status.hpp"
#include "terra/wheel_test.hpp"

namespace campaign {

struct RunOutcome {
  RunStatus status = RunStatus::kFailed;  // done, failed or interrupted
  std::string error;   // why it failed
  std::string effects;
  int soil_particles = 0, wheel_members = 0, escaped_grains = 0;
  double simulated_time = 0.0, wall_seconds = 0.0;  // wall: this attempt's process only
  // CPU seconds of this attempt's worker process, all threads (user + system): the
  // cost that other load on the machine does not inflate, unlike wall time
  double cpu_seconds = 0.0;
  double window_start = 0.0, window_end = 0.0;
  bool tracking_ok = false;
  std::string tracking_message;
  std::int64_t resumed_from_step = 0;
  std::string series_file;
  // provenance: the worker's own build, host and threads
  std::string engine_version, git_commit, host;
  int threads = 0;
  // quantity -> statistic -> value (mean, std_error, stddev, min, p05 ... max, samples)
  std::map<std::string, std::map<std::string, double>> metrics;
};

// The outcome of a wheel test (statuses: done, failed when a guard stopped it or
// the controllers did not hold what was asked, interrupted).
RunOutcome outcome_of(const terra::WheelTestResult& r, const terra::WheelTestParams& p);

void write_outcome(const std::filesystem::path& path, const RunOutcome& o);
// Throws std::runtime_error naming the file when it is missing or malformed.
RunOutcome read_outcome(const std::filesystem::path& path);

}  // namespace campaign
