#pragma once
// SLURM's commands as functions: sbatch, squeue, scontrol and scancel, each run as a
// program with its arguments (never through a shell), their errors thrown with the
// command's own message. One squeue call answers for every job of a study.
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace campaign {

class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A job or array task in the queue: "4711" or "4711_3", and its state.
struct QueuedTask {
  std::string id, state, reason, name;  // PENDING, RUNNING, COMPLETING, ...; why pending; the job's name
};

// What scontrol still knows of a task that left the queue (for MinJobAge seconds).
struct EndedTask {
  std::string id, state, exit_code, reason;  // COMPLETED, FAILED, TIMEOUT, CANCELLED, NODE_FAIL, ...
};

class SlurmClient {
 public:
  // Throws SlurmError naming what is missing when sbatch, squeue, scontrol or scancel is not on PATH.
  static void require_tools();

  // sbatch --parsable <args> <script>: the new job's id.
  std::string submit(const std::vector<std::string>& args, const std::filesystem::path& script) const;
  // Every job and array task of this user in the queue, by id ("4711_3" per task; -r).
  std::map<std::string, QueuedTask> queue() const;
  // scontrol -o show job <id>: every task of a job (array) that slurmctld still knows.
  std::vector<EndedTask> show_job(const std::string& job_id) const;
  void cancel(const std::vector<std::string>& job_ids) const;
  // From scontrol show config / partition; nullopt when not set or unlimited.
  int max_array_size() const;
  std::optional<int> partition_max_minutes(const std::string& partition) const;
};

// "4711_3" -> "4711" (a plain job id is its own array id).
std::string array_of(const std::string& task_id);

// Parses `squeue -h -r -o '%i|%T|%r|%j'` and `scontrol -o show job` output (for tests).
std::map<std::string, QueuedTask> parse_squeue(const std::string& text);
std::vector<EndedTask> parse_scontrol_jobs(const std::string& text);

// A SLURM time ("UNLIMITED", "30", "1:00:00", "2-00:00:00") in minutes; nullopt for unlimited.
std::optional<int> parse_slurm_minutes(const std::string& text);

}  // namespace campaign
