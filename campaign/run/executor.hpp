#pragma once
// How a campaign's runs get executed. The coordinator (coordinator.cpp) owns the study,
// the database and every run's status; an executor only starts work, watches it and
// says what became of it, as events. Two exist: the local process pool
// (local_executor.cpp) and SLURM job arrays (slurm_executor.cpp). A third (a Kubernetes
// Job, say) is one more class: submit() hands it the work plan (runs and the beds they
// need), poll() reports what started and what ended, interrupt() is Ctrl-C; the
// coordinator ingests every outcome file the same way whoever ran the worker.
#include <memory>
#include <string>
#include <vector>

#include "run/work_plan.hpp"
#include "store/scheduler_jobs.hpp"

namespace campaign {

// How an attempt at a run ended, as far as the executor knows; the run's outcome file
// (written by the worker) says the rest (ingest.hpp).
// A worker (run or bed) killed from outside more often than this in one session fails;
// up to it, the run resumes from its last checkpoint and the bed is built again.
inline constexpr int kMaxKillsFromOutside = 3;

struct AttemptEnd {
  enum class Cause {
    kExited,             // the worker ended by itself (its exit code is in `how`)
    kKilledFromOutside,  // local: a signal nobody here sent (kill -9, the OOM killer)
    kTimedOut,           // local --timeout: stopped by the coordinator
    kScheduler,          // the scheduler ended it (`state`: TIMEOUT, NODE_FAIL, OUT_OF_MEMORY, ...)
    kNeverStarted,       // its bed failed, or it was cancelled while queued (`how` says which)
  };
  Cause cause = Cause::kExited;
  std::string how;    // "exited with code 3", "was killed by signal 9", "ended TIMEOUT (job 4711_3)"
  std::string state;  // the scheduler's final state, when it has one
  std::string log;    // where the worker's output went
  std::string said;   // its last error report, when the executor kept its output (the log may be on a full disk)
  double wall_seconds = 0.0;
  bool bed_failed = false;  // kNeverStarted because the bed could not be built
};

struct ExecutorEvent {
  enum class Kind {
    kJobSubmitted,  // a scheduler job (bed or run array) exists now: `job`, to keep in the database
    kRunQueued,     // the run is held by a scheduler job (`job_id`), not started
    kRunStarted,    // a worker is on the run (`job_id` when a scheduler's)
    kRunEnded,      // the attempt is over: `end`
    kBedBuilt,      // `bed_key` is in the cache
    kBedFailed,     // `bed_key` could not be built: `text`
    kJobEnded,      // the scheduler job `job_id` has left the queue, all its tasks
    kSubmitFailed,  // the scheduler refused a job (`text`: its own message); the rest was not submitted
    kNote,          // a line for the user: `text`
  };
  Kind kind = Kind::kNote;
  size_t run = 0;  // index into the study's runs
  std::string bed_key, job_id, text;
  AttemptEnd end;
  SchedulerJob job;
};

// A run in progress, for the progress line.
struct RunningRun {
  size_t run = 0;
  double sim_time = 0.0, total_time = 0.0, started = 0.0;  // started: steady-clock seconds
};

class Executor {
 public:
  virtual ~Executor() = default;
  // "local" or "slurm": what runs.executor records.
  [[nodiscard]] virtual std::string name() const = 0;
  // For the header line: "2 worker(s) x 1 thread(s)", "SLURM partition debug, ..."
  [[nodiscard]] virtual std::string describe() const = 0;
  [[nodiscard]] virtual int threads() const = 0;   // per run and per bed build
  [[nodiscard]] virtual int parallel() const = 0;  // runs at once, for the ETA (0: unknown)
  // Takes work: the plan's runs, after their beds (built once each when missing).
  // May be called again (a run put back in the queue).
  virtual void submit(const WorkPlan& plan) = 0;
  // Waits up to its own poll interval for something to happen and says what did.
  virtual std::vector<ExecutorEvent> poll() = 0;
  // Nothing it was given is waiting or running any more.
  [[nodiscard]] virtual bool idle() const = 0;
  [[nodiscard]] virtual std::vector<RunningRun> running() const = 0;
  [[nodiscard]] virtual int waiting() const = 0;  // given, not started (queued on a scheduler)
  [[nodiscard]] virtual std::vector<std::string> beds_in_progress() const = 0;  // bed keys
  // Whether an interrupted run goes straight back into this session's queue (the local
  // pool) or waits for the next `campaign run` (a scheduler's, whose users cancel on purpose).
  [[nodiscard]] virtual bool requeues_interrupted() const = 0;
  // Ctrl-C or SIGTERM (`again`: a second one). Returns true when the coordinator should
  // go on polling until idle (local workers writing checkpoints), false when it may
  // leave at once (scheduler jobs go on without it).
  virtual bool interrupt(bool again) = 0;
  // The session may end once everything is submitted (campaign run --detach).
  [[nodiscard]] virtual bool detached() const { return false; }
};

}  // namespace campaign
