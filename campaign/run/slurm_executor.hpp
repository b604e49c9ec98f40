#pragma once
// SLURM as an executor: the work plan becomes bed jobs and run arrays (slurm_jobs.hpp),
// submitted with sbatch; one squeue call per poll interval follows every task of the
// study; a task that left the queue is explained by its outcome file, the exit file its
// job script wrote, or `scontrol show job` (no slurmdbd needed). Tasks submitted by an
// earlier (detached) session are followed the same way, never submitted again.
#include <memory>
#include <string>
#include <vector>

#include "run/executor.hpp"
#include "run/slurm_jobs.hpp"
#include "store/scheduler_jobs.hpp"
#include "study/study.hpp"

namespace campaign {

struct SlurmExecutorOptions {
  SlurmSettings settings;
  double poll_interval = 30.0;  // seconds between squeue calls
  bool detach = false;
  std::string cost_db;          // the database the time estimates come from
};

// What an earlier session left with the scheduler, for this study.
struct SlurmLeftovers {
  std::vector<std::pair<size_t, std::string>> runs;  // run index, its task id ("4711_3")
  std::vector<SchedulerJob> jobs;                    // every open job of the database (beds are shared)
};

// Throws SlurmError when SLURM's commands are missing.
std::unique_ptr<Executor> make_slurm_executor(const Study& study, const SlurmExecutorOptions& options,
                                              const SlurmLeftovers& leftovers);

}  // namespace campaign
