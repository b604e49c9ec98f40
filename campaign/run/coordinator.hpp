#pragma once
// The campaign coordinator: runs a study's pending runs on a local pool of worker
// processes, builds each missing soil bed once (as its own job, while the runs
// that need it wait), records every outcome in the database, and shows progress.
// Only the coordinator writes the database; workers report through files.
//
//   <work>/beds/<bed key>.h5           the bed cache, shared by every study
//   <work>/runs/<run id>/scene.yaml    the resolved scene (campaign run-one can rerun it)
//   <work>/runs/<run id>/log.txt       the worker's output, every attempt appended
//   <work>/runs/<run id>/outcome.yaml  what the worker reported
//   <work>/runs/<run id>/series.h5, checkpoint.h5
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "study/study.hpp"

namespace campaign {

struct CampaignOptions {
  std::filesystem::path db = "campaign.db";
  std::filesystem::path work_dir = ".campaign";
  int jobs = 0;     // worker processes; 0: one per core over threads
  int threads = 0;  // OpenMP threads per worker; 0: cores / jobs (at least 1)
  bool retry_failed = false;
  double timeout = 0.0;               // wall seconds per run attempt; 0: none
  double checkpoint_interval = 300.0; // wall seconds between a run's checkpoints
  std::filesystem::path executable;   // the campaign binary the workers run (default /proc/self/exe)
  bool force_tty = false, force_quiet = false;  // progress display: live line or log lines
  // Called by the main loop between its polls (never inside a database write): at the
  // first pass, then at most once per report_interval wall seconds, and once after the
  // last run ends (finished = true). campaign run --report rewrites the report in it.
  std::function<void(bool finished)> report;
  double report_interval = 60.0;
};

std::filesystem::path run_dir(const CampaignOptions& o, const std::string& run_id);

// Returns 0 when every run of the study is done, 1 when some failed, 130 when
// stopped by SIGINT / SIGTERM (the runs it interrupted are recorded as such).
int run_campaign(const Study& study, const CampaignOptions& options, std::ostream& out, std::ostream& err);

}  // namespace campaign
