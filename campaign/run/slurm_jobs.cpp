#include "run/slurm_jobs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace campaign {

namespace {

constexpr double kFloorSeconds = 15 * 60;  // no job asks for less: queue time dwarfs it anyway
constexpr double kEstimateMargin = 2.0;    // the estimate's scatter, and slower cluster cores

// The task's body: the worker in the background so that the batch shell, which alone
// gets --signal=B:TERM, can pass SIGTERM on (the worker then checkpoints and exits);
// its exit code and whether the signal came go to an exit file beside the outcome.
std::string array_script(const Study& study, const SlurmJobSpec& job, const std::vector<std::string>& ids,
                         const SlurmSettings& s) {
  std::string runs;
  for (const std::string& id : ids) runs += " " + id;
  const std::string work = shell_quote(s.work_dir.string());
  return fmt::format(
      "#!/bin/bash\n"
      "# wheelsoil campaign: study {study}, preset {preset}: {n} run(s) as array tasks 0-{last}{after}.\n"
      "# Task i runs the run runs[i]; its log is runs/<id>/slurm-<array>_<i>.out in the work folder.\n"
      "runs=({runs} )\n"
      "id=\"${{runs[$SLURM_ARRAY_TASK_ID]}}\"\n"
      "work={work}\n"
      "dir=\"$work/runs/$id\"\n"
      "export OMP_NUM_THREADS={t}\n"
      "signalled=0\n"
      "trap 'signalled=1; kill -TERM \"$pid\" 2>/dev/null' TERM\n"
      "{exe} worker run \"$dir/scene.yaml\" --bed-cache \"$work/beds\" --run-dir \"$dir\" --id \"$id\" -j {t} "
      "--checkpoint-interval {ci} &\n"
      "pid=$!\n"
      "while :; do wait \"$pid\"; code=$?; kill -0 \"$pid\" 2>/dev/null || break; done\n"
      "printf 'exit %s signalled %s\\n' \"$code\" \"$signalled\" >\"$dir/slurm-${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}.exit\"\n"
      "exit \"$code\"\n",
      fmt::arg("study", study.name), fmt::arg("preset", study.preset), fmt::arg("n", ids.size()),
      fmt::arg("last", ids.size() - 1),
      fmt::arg("after", job.after >= 0 ? ", after bed " + job.bed_key : ""), fmt::arg("runs", runs),
      fmt::arg("work", work), fmt::arg("t", s.threads), fmt::arg("exe", shell_quote(s.executable.string())),
      fmt::arg("ci", s.checkpoint_interval));
}

std::string bed_script(const Study& study, const std::string& key, const SlurmSettings& s) {
  return fmt::format(
      "#!/bin/bash\n"
      "# wheelsoil campaign: study {}, preset {}: soil bed {} for the runs that wait on this job.\n"
      "export OMP_NUM_THREADS={}\n"
      "exec {} worker bed {} --bed-cache {} -j {}\n",
      study.name, study.preset, key, s.threads, shell_quote(s.executable.string()),
      shell_quote((s.work_dir / "beds" / (key + ".scene.yaml")).string()), shell_quote((s.work_dir / "beds").string()),
      s.threads);
}

// The options every job gets; the per-job ones are added by the caller. Only run tasks
// get --signal: they checkpoint on it, while a bed build cannot and would only be cut
// short by the margin.
std::vector<std::string> common_args(const SlurmSettings& s, const std::string& name, const std::string& time) {
  std::vector<std::string> a = {"--job-name=" + name, "--cpus-per-task=" + std::to_string(s.threads),
                                "--ntasks=1", "--time=" + time,
                                "--chdir=" + s.work_dir.string(), "--export=ALL", "--kill-on-invalid-dep=yes"};
  if (!s.partition.empty()) a.push_back("--partition=" + s.partition);
  if (!s.account.empty()) a.push_back("--account=" + s.account);
  if (!s.qos.empty()) a.push_back("--qos=" + s.qos);
  if (!s.mem.empty()) a.push_back("--mem=" + s.mem);
  a.insert(a.end(), s.extra_args.begin(), s.extra_args.end());
  return a;
}

}  // namespace

std::string shell_quote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                              "_-./=:,@%+") == std::string::npos)
    return text;
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int default_time_minutes(double estimated_wall, int signal_margin, std::optional<int> partition_max_minutes) {
  const double seconds = std::max(kFloorSeconds, kEstimateMargin * estimated_wall) + signal_margin;
  const int minutes = static_cast<int>(std::ceil(seconds / 60));
  return partition_max_minutes ? std::min(minutes, *partition_max_minutes) : minutes;
}

std::vector<SlurmJobSpec> slurm_jobs(const Study& study, const WorkPlan& plan, const SlurmSettings& s,
                                     const CostModel& model, int max_array_size,
                                     std::optional<int> partition_max_minutes, const std::string& stamp) {
  const std::filesystem::path dir = s.work_dir / "slurm" / fmt::format("{}.{}.{}", study.name, study.preset, stamp);
  const std::string prefix = fmt::format("ws.{}.{}", study.name, study.preset);
  // margin: the seconds a job keeps after its --signal (none for a bed job, which gets none)
  const auto time_for = [&](double wall, int margin, std::string& rule) {
    if (!s.time.empty()) {
      rule = "--time as given";
      return s.time;
    }
    const int minutes = default_time_minutes(wall, margin, partition_max_minutes);
    rule = fmt::format("max(15 min, 2 x {:.1f} min estimated){}{}", wall / 60,
                       margin > 0 ? fmt::format(" + {} s signal margin", margin) : "",
                       partition_max_minutes ? fmt::format(", at most the partition's {} min", *partition_max_minutes)
                                             : "");
    return std::to_string(minutes);
  };
  std::vector<SlurmJobSpec> jobs;
  int array_count = 0;
  for (const WorkPlan::Bed& bed : plan.beds) {
    int bed_job = -1;
    if (!bed.cached) {
      SlurmJobSpec b;
      b.kind = SlurmJobSpec::Kind::kBed;
      b.bed_key = bed.key;
      b.runs = {bed.builder};
      b.name = prefix + ".bed." + bed.key.substr(0, 8);
      // the slowest build per sphere in the database, at this bed's spheres
      b.time = time_for(model.bed_seconds_per_sphere * estimated_spheres(study.runs[bed.builder].scene), 0, b.time_rule);
      b.script = dir / ("bed." + bed.key.substr(0, 8) + ".sh");
      b.script_text = bed_script(study, bed.key, s);
      b.args = common_args(s, b.name, b.time);
      b.args.push_back("--output=" + (s.work_dir / "beds" / (bed.key + ".slurm-%j.out")).string());
      bed_job = static_cast<int>(jobs.size());
      jobs.push_back(std::move(b));
    }
    for (size_t first = 0; first < bed.runs.size(); first += static_cast<size_t>(max_array_size)) {
      SlurmJobSpec a;
      a.kind = SlurmJobSpec::Kind::kRuns;
      a.bed_key = bed.key;
      a.after = bed_job;
      const size_t end = std::min(bed.runs.size(), first + static_cast<size_t>(max_array_size));
      a.runs.assign(bed.runs.begin() + static_cast<std::ptrdiff_t>(first),
                    bed.runs.begin() + static_cast<std::ptrdiff_t>(end));
      a.name = fmt::format("{}.runs.{}", prefix, ++array_count);
      double longest = 0;
      std::vector<std::string> ids;
      for (size_t i : a.runs) {
        longest = std::max(longest, model.core_seconds(study.runs[i].scene) / s.threads);
        ids.push_back(study.runs[i].id);
      }
      a.time = time_for(longest, s.signal_margin, a.time_rule);
      a.script = dir / fmt::format("runs.{}.sh", array_count);
      a.script_text = array_script(study, a, ids, s);
      a.args = common_args(s, a.name, a.time);
      a.args.push_back(fmt::format("--signal=B:TERM@{}", s.signal_margin));
      const std::string throttle = s.max_parallel > 0 ? fmt::format("%{}", s.max_parallel) : "";
      a.args.push_back(fmt::format("--array=0-{}{}", a.runs.size() - 1, throttle));
      // %a -> the task's link to its run folder (slurm_executor.cpp makes them)
      a.args.push_back("--output=" + (dir / fmt::format("runs.{}", array_count) / "%a" / "slurm-%A_%a.out").string());
      jobs.push_back(std::move(a));
    }
  }
  return jobs;
}

std::string sbatch_command_line(const SlurmJobSpec& job, const std::string& dependency) {
  std::vector<std::string> words = {"sbatch", "--parsable"};
  for (const std::string& a : job.args) words.push_back(shell_quote(a));
  if (!dependency.empty()) words.push_back(shell_quote(fmt::format("--dependency=afterok:{}", dependency)));
  words.push_back(shell_quote(job.script.string()));
  return fmt::format("{}", fmt::join(words, " "));
}

}  // namespace campaign
