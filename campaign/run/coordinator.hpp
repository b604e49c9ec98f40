#pragma once
// The campaign coordinator: registers a study's runs in the database, hands the ones
// left to an executor (executor.hpp: the local process pool, or SLURM job arrays),
// ingests every outcome as it lands (ingest.hpp), and shows progress
// (progress_line.hpp). Only the coordinator writes the database; workers report
// through files, wherever they run.
//
//   <work>/beds/<bed key>.h5           the bed cache, shared by every study
//   <work>/runs/<run id>/scene.yaml    the resolved scene (campaign run-one can rerun it)
//   <work>/runs/<run id>/log.txt       a local worker's output, every attempt appended
//   <work>/runs/<run id>/slurm-<array>_<task>.out, .exit   a SLURM task's output and exit
//   <work>/runs/<run id>/outcome.yaml  what the worker reported
//   <work>/runs/<run id>/series.h5, checkpoint.h5
//   <work>/slurm/<study>.<preset>.<stamp>/   job scripts of one submission
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "run/slurm_jobs.hpp"
#include "study/study.hpp"

namespace campaign {

struct CampaignOptions {
  std::filesystem::path db = "campaign.db";
  std::filesystem::path work_dir = ".campaign";
  std::string executor = "local";  // local | slurm
  int jobs = 0;     // local: worker processes; 0: one per core over threads
  int threads = 0;  // OpenMP threads per worker; 0: local: cores / jobs (at least 1), slurm: 1
  bool retry_failed = false;
  double timeout = 0.0;               // local: wall seconds per run attempt; 0: none
  double checkpoint_interval = 300.0; // wall seconds between a run's checkpoints
  std::filesystem::path executable;   // the campaign binary the workers run (default /proc/self/exe)
  bool force_tty = false, force_quiet = false;  // progress display: live line or log lines
  // --executor slurm
  SlurmSettings slurm;                // partition, account, qos, time, mem, max_parallel, sbatch args
  bool detach = false;                // submit and return
  double poll_interval = 30.0;        // seconds between squeue calls
  // Called by the coordinator's main loop between its polls, whichever the executor
  // (never inside a database write): at the first pass that goes on following, then at
  // most once per report_interval wall seconds, and once when the session ends (finished
  // = true; detached, that is the only call). campaign run --report rewrites the report in it.
  std::function<void(bool finished)> report;
  double report_interval = 60.0;
};

std::filesystem::path run_dir(const CampaignOptions& o, const std::string& run_id);

// Returns 0 when every run of the study is done (or, detached, submitted), 1 when some
// failed, 130 when stopped by SIGINT / SIGTERM (the runs it interrupted are recorded as
// such; SLURM jobs go on). Throws when another coordinator holds the database or work dir.
int run_campaign(const Study& study, const CampaignOptions& options, std::ostream& out, std::ostream& err);

// `campaign status`: records what SLURM tasks of the study have finished since the last
// look (one squeue call), unless a coordinator is following them right now. Returns
// false (saying why on `out`) when it could not look.
bool settle_cluster_runs(const Study& study, const CampaignOptions& options, std::ostream& out);

}  // namespace campaign
