#include "run/run_scene.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "terra/bed_file.hpp"
#include "terra/checkpoint_file.hpp"

namespace campaign {

namespace {

// An exclusive flock held for the object's lifetime.
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open lock file " + path.string());
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw std::runtime_error("cannot lock " + path.string());
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

void log_layers(const std::string& key, const terra::SoilBed& bed, const std::function<void(const std::string&)>& log) {
  if (bed.figures.layers.enabled()) log("bed " + key + ": layers: " + terra::describe_layers(bed));
}

}  // namespace

std::filesystem::path bed_path(const std::filesystem::path& cache, const SceneFile& s) {
  return cache / (terra::bed_key(s.block, s.bed) + ".h5");
}

terra::SoilBed obtain_bed(const SceneFile& s, const std::filesystem::path& cache, int threads,
                          const std::function<void(const std::string&)>& log) {
  const std::string key = terra::bed_key(s.block, s.bed);
  const std::filesystem::path path = bed_path(cache, s);
  std::filesystem::create_directories(cache);
  const FileLock lock(path.string() + ".lock");
  if (std::filesystem::exists(path)) {
    try {
      terra::LoadedBed loaded = terra::load_bed(path.string(), key);
      log("bed " + key + ": from the cache " + path.string());
      log_layers(key, loaded.bed, log);
      return std::move(loaded.bed);
    } catch (const wheelsoil::IntegrityError& e) {
      // never used: kept aside for a look, and built again
      log("bed " + key + ": the cached file is refused: " + e.what() + "; moved aside to " +
          wheelsoil::set_aside(path).string() + "; building it again");
    }
  }
  log("bed " + key + ": building (PAPER.md §3: pour, compress at " + std::to_string(s.block.compaction_pressure) +
      " Pa, relax, tile, carve, freeze)");
  const terra::SoilBlock block =
      terra::build_block(s.block, threads, [&log](const std::string& line) { log("  block: " + line); });
  terra::SoilBed bed = terra::tile_and_carve(block, s.bed, s.block.material, threads);
  terra::save_bed(path.string(), bed, terra::bed_key_text(s.block, s.bed));  // atomic and sealed
  log_layers(key, bed, log);
  return bed;
}

terra::WheelTestResult run_scene(const SceneFile& s, const terra::SoilBed& bed, const RunSceneOptions& o) {
  const terra::WheelSpec wheel = terra::make_wheel_spec(s.wheel);
  std::filesystem::create_directories(o.run_dir);
  terra::WheelTestOutputs outputs;
  if (s.write_series) outputs.series = o.run_dir / "series.h5";
  if (s.snapshot_interval > 0) {
    outputs.snapshot_dir = o.run_dir / "snapshots";
    outputs.snapshot_interval = s.snapshot_interval;
  }
  outputs.series_identity = o.run_id;
  if (!o.fingerprint.empty()) {
    // always a path: a stop writes a checkpoint even when periodic ones are off (interval 0)
    outputs.checkpoint = o.run_dir / "checkpoint.h5";
    outputs.checkpoint_fingerprint = o.fingerprint;
    outputs.checkpoint_interval_wall = o.checkpoint_interval > 0 ? o.checkpoint_interval : 1e300;
  }
  outputs.progress = o.progress;
  outputs.stop_requested = o.stop_requested;
  try {
    return terra::run_wheel_test(bed, wheel, s.drive, o.threads, outputs);
  } catch (const terra::CheckpointError& e) {
    // a checkpoint of another run, thread count or output set-up cannot be continued
    // bit for bit, and a damaged one never: set it aside and start this run afresh
    if (!outputs.checkpoint || !std::filesystem::exists(*outputs.checkpoint)) throw;
    const std::filesystem::path aside = wheelsoil::set_aside(*outputs.checkpoint);
    if (o.log) o.log(std::string("checkpoint refused: ") + e.what() + "; moved aside to " + aside.string() +
                     "; the run starts again from t = 0");
    if (o.progress) o.progress(0.0, s.drive.rest_time + s.drive.ramp_time + s.drive.hold_time);
    return terra::run_wheel_test(bed, wheel, s.drive, o.threads, outputs);
  }
}

}  // namespace campaign
