#pragma once
// A run's status: what the database's runs.status, an outcome file's status and the
// executors speak. The text each status is stored as is mapped here and nowhere else
// (store/schema.cpp's CHECK lists the same words).
#include <string>
#include <string_view>

namespace campaign {

enum class RunStatus {
  kPending,      // registered, never started (or put back)
  kQueued,       // handed to a scheduler (SLURM), not yet seen running
  kRunning,      // a worker is on it
  kDone,         // metrics committed
  kFailed,       // ended without a result; --retry-failed runs it again
  kInterrupted,  // stopped with its checkpoint kept; the next `campaign run` resumes it
};

// "pending", "queued", "running", "done", "failed", "interrupted"
[[nodiscard]] std::string_view status_text(RunStatus s);
// Throws std::invalid_argument naming the text when it is none of the above.
[[nodiscard]] RunStatus parse_run_status(std::string_view text);

// Queued or running: some worker or scheduler job may still be on it.
[[nodiscard]] inline bool in_flight(RunStatus s) { return s == RunStatus::kQueued || s == RunStatus::kRunning; }

}  // namespace campaign
