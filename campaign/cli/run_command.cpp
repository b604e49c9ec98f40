// campaign run <study.yaml> [--preset P] [-j N]: the study's runs on a local pool
// of worker processes, recorded in the database; running it again resumes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "common/error.hpp"

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "run/coordinator.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct RunOptions {
  std::string study, preset;
  CampaignOptions campaign;
  std::string db = kDefaultDatabase, work_dir = ".campaign";
};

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
  return run_campaign(*study, o.campaign, io.out, io.err);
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

Subcommand add_run_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "run", "Run a study's runs on a local process pool; rerun to resume (done runs are skipped)");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("study", o->study, "study file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--preset", o->preset, "preset to run (default: the study's default_preset)");
  cmd->add_option("-j,--jobs", o->campaign.jobs, "worker processes (default: cores / threads)");
  cmd->add_option("-t,--threads", o->campaign.threads, "OpenMP threads per worker (default: cores / jobs)");
  add_store_options(*cmd, o->db);
  cmd->add_option("--work-dir", o->work_dir, "folder for beds, run logs, series and checkpoints")
      ->capture_default_str();
  cmd->add_flag("--retry-failed", o->campaign.retry_failed, "run the failed runs again");
  cmd->add_option("--timeout", o->campaign.timeout, "wall seconds a run attempt may take (0: no limit)");
  cmd->add_option("--checkpoint-interval", o->campaign.checkpoint_interval,
                  "wall seconds between a run's checkpoints")->capture_default_str();
  cmd->add_flag("--quiet-progress", o->campaign.force_quiet, "log lines instead of a live progress line");
  return {cmd, [o, &streams]() { return run(*o, streams); }};
}

}  // namespace campaign
