#pragma once
// Database ingestion of a run attempt's end, the same for every executor: the worker's
// outcome file (when it wrote one) and how the attempt ended decide the run's status,
// committed in one transaction (done: metrics, series samples and status together).
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "run/executor.hpp"
#include "run/outcome.hpp"
#include "run/run_status.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

struct Ingested {
  RunStatus status = RunStatus::kFailed;
  bool retry = false;       // killed from outside: worth another attempt in this session
  std::string message;      // the event line for the user
  double simulated_time = 0.0, wall_seconds = 0.0;  // of this attempt
};

class Ingestor {
 public:
  Ingestor(CampaignStore& store, std::filesystem::path work_dir) : store_(store), work_dir_(std::move(work_dir)) {}

  // Records the end of an attempt at `run` and says what the run is now.
  Ingested record(const StudyRun& run, const AttemptEnd& end);
  // An outcome file left done by a worker whose coordinator was gone: recorded when it
  // is there and says done. Returns whether it did.
  bool ingest_done_leftover(const StudyRun& run);

  [[nodiscard]] std::filesystem::path run_dir(const std::string& id) const { return work_dir_ / "runs" / id; }

 private:
  // The attempt's outcome file, unless missing or not to be trusted for this end.
  // The attempt's outcome file, if it has one; a damaged one or another run's is moved
  // aside, and `refused` says why (the run fails with that reason; --retry-failed reruns it).
  static std::optional<RunOutcome> attempt_outcome(const std::filesystem::path& file, const std::string& run_id,
                                                   const AttemptEnd& e, std::string& refused);
  CampaignStore& store_;
  std::filesystem::path work_dir_;
  std::map<std::string, int> kills_;
};

}  // namespace campaign
