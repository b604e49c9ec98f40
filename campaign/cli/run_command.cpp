// campaign run <study.yaml> [--preset P] [-j N] [--executor local|slurm]: the study's
// runs on a local pool of worker processes or as SLURM job arrays, recorded in the
// database; running it again resumes (and, for SLURM, follows what is still queued).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "common/error.hpp"

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "report/html/study_report.hpp"
#include "run/coordinator.hpp"
#include "run/slurm_client.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct RunOptions {
  std::string study, preset;
  CampaignOptions campaign;
  std::string db = kDefaultDatabase, work_dir = ".campaign", report;
};

// --report: the coordinator calls it every report_interval and at the end. A report that
// cannot be written is a warning (said once while the reason stays), never the campaign's end.
class LiveReport {
 public:
  LiveReport(html::ReportOptions options, const CliStreams& io) : report_(std::move(options)), io_(io) {}

  void operator()(bool finished) {
    const std::string out = report_.options().out.string();
    try {
      const html::WrittenReport written = report_.write();
      if (finished) fmt::print(io_.out, "report: {} ({} runs, {} figures)\n", out, written.runs, written.figures);
      warn(written.failed_figures.empty()
               ? ""
               : fmt::format("the report {} lacks figures: {}", out, fmt::join(written.failed_figures, "; ")));
    } catch (const std::exception& e) {
      warn(fmt::format("the report {} was not rewritten: {}", out, e.what()));
    }
  }

 private:
  void warn(const std::string& what) {
    if (!what.empty() && what != last_warning_) fmt::print(io_.err, "campaign run: warning: {}\n", what);
    last_warning_ = what;
  }

  html::StudyReport report_;
  const CliStreams& io_;
  std::string last_warning_;
};

std::function<void(bool)> live_report(const RunOptions& o, const Study& study, const CliStreams& io) {
  html::ReportOptions options;
  options.db = o.db;
  options.out = o.report;
  options.inputs = {study.name, study.preset, {}, o.work_dir, version_line(),
                    fmt::format("campaign run {} --preset {} --executor {} --db {} --report {} (live, every {:g} s)",
                                o.study, study.preset, o.campaign.executor, o.db, o.report,
                                o.campaign.report_interval)};
  if (!prepare_report_or_report("run", &study, options, io.err)) return nullptr;
  auto report = std::make_shared<LiveReport>(std::move(options), io);
  return [report](bool finished) { (*report)(finished); };
}

// The work dir holds beds, runs and the coordinator's lock: a folder this user can
// write (made when missing), checked before the database is opened.
void check_work_dir(const std::filesystem::path& work) {
  std::error_code ec;
  for (std::filesystem::path walked; const auto& part : work) {
    walked /= part;
    if (std::filesystem::exists(walked, ec) && !std::filesystem::is_directory(walked, ec))
      throw wheelsoil::BadInputError(fmt::format("--work-dir {}: {} is a file, not a folder", work.string(),
                                                 walked.string()));
  }
  std::filesystem::path existing = work;
  while (!existing.empty() && !std::filesystem::exists(existing, ec)) existing = existing.parent_path();
  if (::access(existing.empty() ? "." : existing.c_str(), W_OK | X_OK) != 0)
    throw wheelsoil::BadInputError(fmt::format("--work-dir {}: {} is not writable", work.string(),
                                               existing.empty() ? "." : existing.string()));
}

int run(RunOptions& o, const CliStreams& io) {
  const std::optional<Study> study = load_study_or_report("run", o.study, o.preset, io.err);
  if (!study) return 2;
  check_work_dir(o.work_dir);
  o.campaign.db = o.db;
  o.campaign.work_dir = o.work_dir;
  if (o.campaign.executor != "slurm" && (o.campaign.detach || !o.campaign.slurm.partition.empty())) {
    fmt::print(io.err, "campaign run: --detach and the cluster options need --executor slurm\n");
    return 2;
  }
  if (!o.report.empty() && !(o.campaign.report = live_report(o, *study, io))) return 2;
  try {
    return run_campaign(*study, o.campaign, io.out, io.err);
  } catch (const wheelsoil::Error& e) {  // a refused database, work dir or file: its category's code
    return report_error("run", e, io.err);
  } catch (const SlurmError& e) {
    fmt::print(io.err, "campaign run: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // another coordinator, a database on NFS: said, nothing started
    fmt::print(io.err, "campaign run: {}\n", e.what());
    return kExitRunsFailed;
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
  cmd->add_option("--report", o->report,
                  "keep the study's HTML report (as campaign report writes it) in this file, rewritten atomically "
                  "every --report-interval and at the end (with --detach: written once, after submitting)");
  cmd->add_option("--report-interval", o->campaign.report_interval, "wall seconds between rewrites of --report")
      ->capture_default_str()->check(CLI::PositiveNumber);
  return {cmd, [o, &streams]() { return run(*o, streams); }};
}

}  // namespace campaign
