#pragma once
// What a worker reports for one run: its status and every window statistic. The
// worker writes it as a small YAML file (wheelsoil::AtomicFile) that names its run
// and ends with a checksum line over everything above it; the coordinator reads it
// (verified) and commits it to the database in one transaction.
//
//   run_id: 487b54318074a87c
//   status: done
//   ...
//   checksum: 0123456789abcdef      # FNV-1a 64 of every byte before this line
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "run/run_status.hpp"
#include "terra/wheel_test.hpp"

namespace campaign {

struct RunOutcome {
  std::string run_id;  // the run it is the outcome of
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
  std::string series_file;  // relative to the run's folder ("series.h5"); empty: none
  std::filesystem::path read_from;  // the outcome file it was read from (not written)
  // provenance: the worker's own build, host and threads
  std::string engine_version, git_commit, host;
  int threads = 0;
  // quantity -> statistic -> value (mean, std_error, stddev, min, p05 ... max, samples)
  std::map<std::string, std::map<std::string, double>> metrics;
};

// The outcome of a wheel test (statuses: done, failed when a guard stopped it or
// the controllers did not hold what was asked, interrupted).
RunOutcome outcome_of(const terra::WheelTestResult& r, const terra::WheelTestParams& p);

// Throws wheelsoil::Error (I/O) when it cannot be written.
void write_outcome(const std::filesystem::path& path, const RunOutcome& o);
// Throws wheelsoil::IntegrityError naming the file when it is missing, malformed,
// edited (its checksum fails), of an older format (no run id or checksum: refused,
// the run is run again), or of another run than `expected_run_id`. Without one, the
// run is the name of the outcome's folder (<work>/runs/<run id>/outcome.yaml) when that
// is a run id, so an outcome copied from another run's folder is refused too. A file
// refused so is first moved aside (wheelsoil::set_aside; the message names both), so
// it is never read again and the next attempt runs the run afresh.
RunOutcome read_outcome(const std::filesystem::path& path, const std::string& expected_run_id = "");

// What a worker that could not write its outcome (a full disk) or a bed said last: the last
// "campaign worker: ..." report in its output, on one line, without the prefix; empty if none.
std::string worker_error(std::string_view output);
std::string worker_error_in_log(const std::filesystem::path& log);

}  // namespace campaign
