// campaign worker run|bed <scene.yaml>: what the coordinator starts, one process
// per run or bed. It writes its outcome to <run-dir>/outcome.yaml (the coordinator
// records it) and progress lines "progress <t> <total>" on stdout. SIGTERM or
// SIGINT make a run write a checkpoint and stop ("interrupted"); a rerun resumes it.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "run/outcome.hpp"
#include "run/run_scene.hpp"

namespace campaign {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

struct WorkerOptions {
  std::string kind, scene, run_dir, bed_cache, id;
  int threads = 1;
  double checkpoint_interval = 300.0;
};

int run_worker(const WorkerOptions& o, const CliStreams& io) {
  // a worker whose coordinator died writes into a pipe nobody reads: that must not
  // kill it before it has written its checkpoint and outcome
  std::signal(SIGPIPE, SIG_IGN);
  const auto log = [&io](const std::string& line) {
    fmt::print(io.out, "{}\n", line);
    io.out.flush();
  };
  const SceneFile s = load_scene_file(o.scene);
  // the scene file is what the run id promises, or the run is not that run
  if (!o.id.empty() && run_id(s) != o.id)
    throw wheelsoil::BadInputError(o.scene + ": its physics give run id " + run_id(s) + ", not " + o.id +
                                   " (edited after the coordinator wrote it?)");
  // a bed job keeps the default signals: killing it is safe (the bed is written to a
  // temp file and renamed), and it has no checkpoint to write
  if (o.kind == "bed") {
    obtain_bed(s, o.bed_cache, o.threads, log);
    return 0;
  }
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  // one process per run at a time: a worker of an earlier coordinator may still be
  // writing its checkpoint; wait for it rather than race it
  std::filesystem::create_directories(o.run_dir);
  const std::string lock_path = (std::filesystem::path(o.run_dir) / "lock").string();
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + lock_path);
  const std::filesystem::path outcome_path = std::filesystem::path(o.run_dir) / "outcome.yaml";
  // an earlier worker may have finished this run after its coordinator died: keep that
  if (std::filesystem::exists(outcome_path)) try {
      if (read_outcome(outcome_path, o.id).status == RunStatus::kDone) {
        log("outcome: done (by an earlier worker; kept)");
        return 0;
      }
    } catch (const wheelsoil::IntegrityError& e) {
      log(std::string("outcome of an earlier attempt refused: ") + e.what());
    }
  std::filesystem::remove(outcome_path);

  RunOutcome outcome;
  try {
    const terra::SoilBed bed = obtain_bed(s, o.bed_cache, o.threads, log);
    RunSceneOptions run;
    run.run_dir = o.run_dir;
    run.threads = o.threads;
    run.run_id = o.id;
    run.log = log;
    // bit-identical continuation needs the same thread count (summation order)
    run.fingerprint = o.id + " threads=" + std::to_string(o.threads);
    run.checkpoint_interval = o.checkpoint_interval;
    double last = -1.0;
    run.progress = [&](double t, double total) {
      if (t - last < 0.01 * total) return;  // about a hundred lines per run
      last = t;
      fmt::print(io.out, "progress {:.6g} {:.6g}\n", t, total);
      io.out.flush();
    };
    run.stop_requested = [] { return g_stop.load(); };
    log("run " + o.id + ": " + terra::experiment_name(s.drive.experiment) + " on " + std::to_string(o.threads) +
        " thread(s)");
    const terra::WheelTestResult r = run_scene(s, bed, run);
    outcome = outcome_of(r, s.drive);
    outcome.resumed_from_step = r.resumed_from_step;
    if (r.interrupted) {
      outcome.status = RunStatus::kInterrupted;
      outcome.error = "stopped by a signal at t = " + std::to_string(r.simulated_time) + " s (checkpoint written)";
    }
    if (s.write_series) outcome.series_file = "series.h5";  // beside the outcome: the work dir can move
  } catch (const std::exception& e) {
    outcome.status = RunStatus::kFailed;
    outcome.error = e.what();
  }
  outcome.run_id = o.id;
  outcome.threads = o.threads;
  outcome.cpu_seconds = terra::process_cpu_seconds();  // the whole worker: bed, run and all
  write_outcome(outcome_path, outcome);  // first: the log line below may fail on a dead pipe
  log("tracking: " + outcome.tracking_message);
  log("outcome: " + std::string(status_text(outcome.status)) + (outcome.error.empty() ? "" : ": " + outcome.error));
  return outcome.status == RunStatus::kDone ? 0 : 3;
}

}  // namespace

Subcommand add_worker_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("worker", "(internal) one run or bed, as started by 'campaign run'");
  cmd->group("");  // not listed in --help: users run `campaign run`
  auto o = std::make_shared<WorkerOptions>();
  cmd->add_option("kind", o->kind, "run or bed")->required()->check(CLI::IsMember({"run", "bed"}));
  cmd->add_option("scene", o->scene, "resolved scene file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--run-dir", o->run_dir, "the run's folder");
  cmd->add_option("--bed-cache", o->bed_cache, "folder of cached beds")->required();
  cmd->add_option("--id", o->id, "the run id (checkpoint fingerprint)");
  cmd->add_option("-j,--threads", o->threads, "OpenMP threads");
  cmd->add_option("--checkpoint-interval", o->checkpoint_interval, "wall seconds between checkpoints");
  return {cmd, [o, &streams]() { return run_worker(*o, streams); }};
}

}  // namespace campaign
