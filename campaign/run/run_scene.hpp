#pragma once
// One run of a scene, shared by `campaign run-one` and the campaign's workers:
// the soil bed from the cache (built once, under a file lock, when missing) and
// the wheel test with its outputs and checkpoints.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

#include "scene/scene_file.hpp"
#include "terra/soil_bed.hpp"
#include "terra/wheel_test.hpp"

namespace campaign {

// The bed's cache file: <cache>/<bed key>.h5.
std::filesystem::path bed_path(const std::filesystem::path& cache, const SceneFile& s);

// The bed of the scene. When the cache lacks it, builds it while holding an
// exclusive lock on <file>.lock (so concurrent runs and campaigns build it once:
// the others wait, then read it) and writes it atomically and sealed (terra/bed_file.hpp).
// A cached file that fails its checks (damaged, truncated, edited, of another bed, or
// from before sealed beds) is moved aside, named in the log, and the bed is built again.
// `log` gets one line per stage.
terra::SoilBed obtain_bed(const SceneFile& s, const std::filesystem::path& cache, int threads,
                          const std::function<void(const std::string&)>& log);

struct RunSceneOptions {
  std::filesystem::path run_dir;  // series.h5, snapshots/, checkpoint.h5
  int threads = 0;
  std::string run_id;              // the series is sealed under it (empty: left unsealed)
  std::string fingerprint;         // checkpoints are resumed only into the same run id
  // A refused checkpoint (another run's, damaged, unreadable) is moved aside, said
  // here, and the run starts from t = 0.
  std::function<void(const std::string&)> log;
  double checkpoint_interval = 300.0;  // wall seconds; 0: none
  std::function<void(double sim_time, double total_time)> progress;
  std::function<bool()> stop_requested;
};

terra::WheelTestResult run_scene(const SceneFile& s, const terra::SoilBed& bed, const RunSceneOptions& o);

}  // namespace campaign
