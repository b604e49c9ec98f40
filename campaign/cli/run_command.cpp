// campaign run <study.yaml> [--preset P] [-j N] [--executor local|slurm]: the study's
// runs on a local pool of worker processes or as SLURM job arrays, recorded in the
// database; running it again resumes (and, for SLURM, follows what is still queued).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <filesystem>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "run/coordinator.hpp"
#include "run/slurm_client.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct RunOptions {
  std::string study, preset;
  CampaignOptions campaign;
  std::string db = kDefaultDatabase, work_dir = ".campaign";
};

int run(RunOptions& o, const CliStreams& io) {
  const std::optional<Study> study = load_study_or_report("run", o.study, o.preset, io.err);
  if (!study) return 2;
  o.campaign.db = o.db;
  o.campaign.work_dir = o.work_dir;
  if (o.campaign.executor != "slurm" && (o.campaign.detach || !o.campaign.slurm.partition.empty())) {
    fmt::print(io.err, "campaign run: --detach and the cluster options need --executor slurm\n");
    return 2;
  }
  try {
    return run_campaign(*study, o.campaign, io.out, io.err);
  } catch (const SlurmError& e) {
    fmt::print(io.err, "campaign run: {}\n", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    // another coordinator, a database on NFS: said, nothing started
    fmt::print(io.err, "campaign run: {}\n", e.what());
    return 1;
  }
}

}  // namespace

std::optional<Study> load_study_or_report(const std::string& command, const std::string& file,
                                          const std::string& preset, std::ostream& err) {
  try {
    return load_study(file, preset.empty() ? std::nullopt : std::optional<std::string>(preset));
  } catch (const YamlError& e) {
    fmt::print(err, "campaign {}: {}\n", command, e.what());
    return std::nullopt;
  }
}

std::optional<std::string> study_name_or_report(const std::string& command, const std::string& study,
                                                std::string& preset, std::ostream& err) {
  if (!std::filesystem::is_regular_file(study)) {
    if (preset.empty()) preset = "default";
    return study;
  }
  const std::optional<Study> s = load_study_or_report(command, study, preset, err);
  if (!s) return std::nullopt;
  preset = s->preset;
  return s->name;
}

void add_store_options(CLI::App& cmd, std::string& db) {
  cmd.add_option("--db", db, "the campaign database (SQLite)")->capture_default_str();
}

void add_slurm_options(CLI::App& cmd, SlurmSettings& s) {
  const std::string group = "SLURM (--executor slurm; each passed to sbatch)";
  cmd.add_option("--partition", s.partition, "sbatch --partition")->group(group);
  cmd.add_option("--account", s.account, "sbatch --account")->group(group);
  cmd.add_option("--qos", s.qos, "sbatch --qos")->group(group);
  cmd.add_option("--time", s.time,
                 "sbatch --time per job (default: max(15 min, 2 x the run's estimate) + the signal margin)")
      ->group(group);
  cmd.add_option("--mem", s.mem, "sbatch --mem")->group(group);
  cmd.add_option("--max-parallel", s.max_parallel, "tasks of an array running at once (the array's %N)")
      ->group(group)->check(CLI::NonNegativeNumber);
  cmd.add_option("--signal-margin", s.signal_margin,
                 "seconds before the time limit that a task is told to checkpoint (--signal=B:TERM@margin)")
      ->group(group)->capture_default_str()->check(CLI::Range(10, 65535));
  cmd.add_option("--sbatch-arg", s.extra_args, "one more sbatch argument, as is (repeat it)")
      ->group(group)->allow_extra_args(false);
}

Subcommand add_run_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "run", "Run a study's runs on a local process pool or SLURM; rerun to resume (done runs are skipped)");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("study", o->study, "study file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--preset", o->preset, "preset to run (default: the study's default_preset)");
  cmd->add_option("--executor", o->campaign.executor, "local (a process pool here) or slurm (job arrays)")
      ->check(CLI::IsMember({"local", "slurm"}))->capture_default_str();
  cmd->add_option("-j,--jobs", o->campaign.jobs, "local: worker processes (default: cores / threads)");
  cmd->add_option("-t,--threads", o->campaign.threads,
                  "OpenMP threads per run and bed build (default: local cores / jobs; slurm 1, as --cpus-per-task)");
  add_store_options(*cmd, o->db);
  cmd->add_option("--work-dir", o->work_dir, "folder for beds, run logs, series and checkpoints")
      ->capture_default_str();
  cmd->add_flag("--retry-failed", o->campaign.retry_failed, "run the failed runs again");
  cmd->add_option("--timeout", o->campaign.timeout, "wall seconds a run attempt may take (0: no limit)");
  cmd->add_option("--checkpoint-interval", o->campaign.checkpoint_interval,
                  "wall seconds between a run's checkpoints")->capture_default_str();
  cmd->add_flag("--quiet-progress", o->campaign.force_quiet, "log lines instead of a live progress line");
  add_slurm_options(*cmd, o->campaign.slurm);
  cmd->add_flag("--detach", o->campaign.detach,
                "slurm: submit and return (`campaign status` or the same `campaign run` follow it later)")
      ->group("SLURM (--executor slurm; each passed to sbatch)");
  cmd->add_option("--poll-interval", o->campaign.poll_interval, "slurm: seconds between squeue calls")
      ->group("SLURM (--executor slurm; each passed to sbatch)")->capture_default_str()->check(CLI::Range(0.5, 3600.0));
  return {cmd, [o, &streams]() { return run(*o, streams); }};
}

}  // namespace campaign
