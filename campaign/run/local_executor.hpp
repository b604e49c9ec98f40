#pragma once
// The local process pool: N worker processes of T OpenMP threads each, started with
// fork + exec (`campaign worker run|bed <scene.yaml>`), their output read from pipes
// into the run's log.txt, stopped by SIGTERM (they checkpoint) and, if the coordinator
// dies, by the kernel (PR_SET_PDEATHSIG). A missing bed is built by one job while the
// runs that need it wait; runs whose bed is cached start as slots free up.
#include <filesystem>
#include <memory>
#include <string>

#include "run/executor.hpp"
#include "study/study.hpp"

namespace campaign {

struct LocalPoolOptions {
  int jobs = 0;     // worker processes; 0: one per core over threads
  int threads = 0;  // OpenMP threads per worker; 0: cores / jobs (at least 1)
  double timeout = 0.0;                // wall seconds per run attempt; 0: none
  double checkpoint_interval = 300.0;  // wall seconds between a run's checkpoints
  std::filesystem::path executable;    // the campaign binary (default /proc/self/exe)
  std::filesystem::path work_dir;
};

// `warn` gets the oversubscription warning when jobs x threads exceed the cores.
std::unique_ptr<Executor> make_local_executor(const Study& study, const LocalPoolOptions& options,
                                              std::ostream& warn);

}  // namespace campaign
