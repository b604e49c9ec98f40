#include "run/ingest.hpp"

#include <fmt/format.h>

#include <optional>

#include "run/outcome.hpp"

#include "common/error.hpp"

namespace campaign {

bool Ingestor::ingest_done_leftover(const StudyRun& run) {
  const std::filesystem::path outcome = run_dir(run.id) / "outcome.yaml";
  if (!std::filesystem::exists(outcome)) return false;
  RunOutcome got;
  try {
    got = read_outcome(outcome, run.id);
  } catch (const wheelsoil::IntegrityError&) {
    return false;  // damaged or another run's: moved aside by read_outcome, and the run is run again
  }
  if (got.status != RunStatus::kDone) return false;
  store_.record_outcome(run.id, got, got.wall_seconds);
  return true;
}

Ingested Ingestor::record(const StudyRun& r, const AttemptEnd& e) {
  using Cause = AttemptEnd::Cause;
  Ingested got;
  const std::string log = e.log.empty() ? (run_dir(r.id) / "log.txt").string() : e.log;
  const auto fail = [&](RunStatus status, const std::string& reason) {
    store_.record_failure(r.id, status, reason, e.wall_seconds);
    got.status = status;
    got.message = fmt::format("run {} {}: {}", r.id, status == RunStatus::kFailed ? "FAILED" : "interrupted", reason);
    return got;
  };
  if (e.cause == Cause::kNeverStarted)
    return fail(e.bed_failed ? RunStatus::kFailed : RunStatus::kInterrupted, e.how);

  const std::filesystem::path outcome_file = run_dir(r.id) / "outcome.yaml";
  std::string refused;  // why an outcome file was not taken
  const std::optional<RunOutcome> outcome = attempt_outcome(outcome_file, r.id, e, refused);
  if (!refused.empty()) return fail(RunStatus::kFailed, refused);
  // a scheduler's task seen only once it had ended: the worker's own wall time
  const double wall = e.wall_seconds > 0 || !outcome ? e.wall_seconds : outcome->wall_seconds;
  if (outcome && outcome->status != RunStatus::kInterrupted) {
    store_.record_outcome(r.id, *outcome, wall);
    got.status = outcome->status;
    got.simulated_time = outcome->simulated_time;
    got.wall_seconds = wall;
    got.message = outcome->status == RunStatus::kDone
                      ? fmt::format("run {} done in {:.0f} s{}", r.id, wall,
                                    outcome->resumed_from_step
                                        ? fmt::format(" (resumed at step {})", outcome->resumed_from_step)
                                        : "")
                      : fmt::format("run {} FAILED: {} (log: {})", r.id, outcome->error, log);
    return got;
  }
  if (outcome) {  // interrupted: its checkpoint is kept, the next attempt resumes it
    const std::string why = e.cause == Cause::kScheduler ? fmt::format("{}; the scheduler {}", outcome->error, e.how)
                                                          : outcome->error;
    store_.record_failure(r.id, RunStatus::kInterrupted, why, wall, outcome->cpu_seconds);
    got.status = RunStatus::kInterrupted;
    got.retry = true;
    got.message = fmt::format("run {} interrupted at t = {:.3f} s; checkpoint kept ({})", r.id,
                              outcome->simulated_time, why);
    return got;
  }
  if (e.cause == Cause::kKilledFromOutside && ++kills_[r.id] <= kMaxKillsFromOutside) {
    // not the run's fault: it goes back in the queue and resumes from its last checkpoint
    got = fail(RunStatus::kInterrupted, fmt::format("the worker {}", e.how));
    got.retry = true;
    got.message += "; it will resume from its last checkpoint";
    return got;
  }
  if (e.cause == Cause::kTimedOut) return fail(RunStatus::kFailed, e.how);
  if (e.cause == Cause::kScheduler)
    return fail(RunStatus::kFailed, fmt::format("the scheduler ended the task: {} (log: {})", e.how, log));
  const std::string said = e.said.empty() ? worker_error_in_log(log) : e.said;
  return fail(RunStatus::kFailed, fmt::format("the worker {} without an outcome{} (log: {})", e.how,
                                              said.empty() ? "" : ": " + said, log));
}

std::optional<RunOutcome> Ingestor::attempt_outcome(const std::filesystem::path& file, const std::string& run_id,
                                                    const AttemptEnd& e, std::string& refused) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  RunOutcome o;
  try {
    o = read_outcome(file, run_id);
  } catch (const wheelsoil::IntegrityError& bad) {
    refused = std::string("its outcome was refused: ") + bad.what();
    return std::nullopt;
  }
  // a timeout is a failure, even though the stopped worker wrote its checkpoint
  if (e.cause == AttemptEnd::Cause::kTimedOut && o.status == RunStatus::kInterrupted) return std::nullopt;
  return o;
}

}  // namespace campaign
