#pragma once
// The bed dependencies of the runs to execute: each run needs its soil bed in the
// cache; a missing bed is built once, by its own job, before any run that needs it
// (the local pool starts runs as their bed lands; SLURM gets afterok dependencies).
#include <filesystem>
#include <string>
#include <vector>

#include "study/study.hpp"

namespace campaign {

struct WorkPlan {
  struct Bed {
    std::string key;
    size_t builder = 0;         // the run whose scene the bed job builds it from
    std::vector<size_t> runs;   // the runs of the plan that need it, in study order
    bool cached = false;        // already in the bed cache: no job
  };
  std::vector<Bed> beds;        // in the order of their first run
  std::vector<size_t> runs;     // indices into the study's runs, in study order
};

// `runs`: indices into study.runs. Beds are looked up in beds_dir (the work dir's beds/).
WorkPlan plan_work(const Study& study, const std::vector<size_t>& runs, const std::filesystem::path& beds_dir);

// The cache file of the run's bed (run_scene.hpp's bed_path) exists.
bool bed_cached(const std::filesystem::path& beds_dir, const StudyRun& run);

// Writes the resolved scene a worker reads: <work>/runs/<id>/scene.yaml for a run,
// <work>/beds/<key>.scene.yaml for its bed job. Returns the path.
std::filesystem::path write_run_scene(const std::filesystem::path& work_dir, const StudyRun& run);
std::filesystem::path write_bed_scene(const std::filesystem::path& work_dir, const StudyRun& run);

}  // namespace campaign
