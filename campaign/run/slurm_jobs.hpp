#pragma once
// What `campaign run --executor slurm` submits, as data (so `campaign plan --executor
// slurm` prints exactly it): one job per missing soil bed, and the runs as job arrays,
// one array per bed (split at the cluster's MaxArraySize), each waiting for its bed's
// job (afterok). Every task runs `campaign worker run` on its run's scene; its log is
// <work>/runs/<id>/slurm-<array>_<task>.out, beside the run's outcome and checkpoint.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run/cost_model.hpp"
#include "run/work_plan.hpp"
#include "study/study.hpp"

namespace campaign {

// The cluster options of `campaign run --executor slurm`, each passed to sbatch.
struct SlurmSettings {
  std::string partition, account, qos, mem;
  std::string time;       // as sbatch takes it ("90", "4:00:00", "1-12"); empty: from the cost estimate
  int threads = 1;        // --cpus-per-task and OMP_NUM_THREADS, for runs and bed builds alike
  int max_parallel = 0;   // the array's %N throttle; 0: none
  int signal_margin = 300;  // seconds before the time limit that a task gets SIGTERM (it checkpoints)
  std::vector<std::string> extra_args;  // --sbatch-arg, each one argument
  double checkpoint_interval = 300.0;
  std::filesystem::path work_dir;       // absolute
  std::filesystem::path executable;     // the campaign binary the tasks run (on the shared filesystem)
};

// The default time limit of a job whose longest run (a bed job: its build, at the
// database's slowest seconds per sphere) is estimated at `estimated_wall` seconds: max(15 min, 2 x estimate) plus the signal margin, in whole minutes, and at
// most the partition's MaxTime (a run that needs longer checkpoints and is resumed by
// the next `campaign run`).
int default_time_minutes(double estimated_wall, int signal_margin, std::optional<int> partition_max_minutes);

struct SlurmJobSpec {
  enum class Kind { kBed, kRuns } kind = Kind::kRuns;
  std::string name;            // what squeue shows: "ws.<study>.<preset>.bed.<key8>" / ".runs.<k>"
  std::string bed_key;
  std::vector<size_t> runs;    // a bed job: the run it builds from; an array: its tasks in order
  int after = -1;              // index of the bed job this array waits for (-1: the bed is cached)
  std::string time;            // the --time passed
  std::string time_rule;       // how it was chosen
  std::filesystem::path script;
  std::string script_text;
  std::vector<std::string> args;  // sbatch's arguments, but --dependency (known only once the bed job is)
};

// `stamp` makes the job folder <work>/slurm/<study>.<preset>.<stamp>/ unique per submission.
std::vector<SlurmJobSpec> slurm_jobs(const Study& study, const WorkPlan& plan, const SlurmSettings& settings,
                                     const CostModel& model, int max_array_size,
                                     std::optional<int> partition_max_minutes, const std::string& stamp);

// The sbatch command line of a job as a person would type it (each argument shell-quoted).
std::string sbatch_command_line(const SlurmJobSpec& job, const std::string& dependency);

// 'text' for a POSIX shell: single quotes, a ' inside as '\''.
std::string shell_quote(const std::string& text);

}  // namespace campaign
