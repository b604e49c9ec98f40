#include "run/coordinator.hpp"

#include <sys/vfs.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>
#include <set>
#include <span>
#include <thread>

#include "common/error.hpp"
#include "run/coordinator_lock.hpp"
#include "run/cost_model.hpp"
#include "run/ingest.hpp"
#include "run/local_executor.hpp"
#include "run/progress_line.hpp"
#include "run/run_scene.hpp"
#include "run/slurm_executor.hpp"
#include "store/database_file.hpp"
#include "store/schema.hpp"
#include "store/campaign_store.hpp"
#include "store/scheduler_jobs.hpp"
#include "terra/bed_file.hpp"

namespace campaign {

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_coordinator_signal(int sig) { g_signal.store(sig); }

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// The filesystem type of `dir` when it is a network one (SQLite's locking is not to be
// trusted there), else empty.
std::string network_filesystem(const std::filesystem::path& dir) {
  struct statfs fs{};
  if (statfs(dir.c_str(), &fs) != 0) return "";
  switch (static_cast<unsigned long>(fs.f_type)) {
    case 0x6969: return "NFS";
    case 0xFF534D42: case 0xFE534D42: case 0x517B: return "SMB/CIFS";
    case 0x0BD00BD0: return "Lustre";
    case 0x47504653: return "GPFS";
    case 0x19830326: return "BeeGFS";
    case 0x00C36400: return "CephFS";
    default: return "";
  }
}

class Coordinator {
 public:
  Coordinator(const Study& study, const CampaignOptions& o, std::ostream& out, std::ostream& err)
      : study_(study), o_(o), out_(out), err_(err), lock_(o.db, o.work_dir), store_(CampaignStore::open(o.db)),
        ingestor_(store_, o.work_dir),
        progress_(out, o.force_tty || (!o.force_quiet && isatty(STDOUT_FILENO))) {}

  int run() {
    std::signal(SIGINT, on_coordinator_signal);
    std::signal(SIGTERM, on_coordinator_signal);
    g_signal.store(0);
    prepare(/*register_runs=*/true);
    executor_ = make_executor(o_.executor);
    fmt::print(out_, "study {} (preset {}): {} runs: {} done, {} to run{} on {}; database {}\n", study_.name,
               study_.preset, study_.runs.size(), done_, to_run_.size(),
               held_.runs.empty() ? "" : fmt::format(", {} already with the scheduler", held_.runs.size()),
               executor_->describe(), o_.db.string());
    for (const std::string& line : notes_) progress_.event(line);
    executor_->submit(plan_work(study_, to_run_, o_.work_dir / "beds"));
    const bool detached = follow();
    progress_.finish();
    const int not_run = static_cast<int>(outstanding_.size());
    fmt::print(out_, "study {} (preset {}): {} done, {} failed, {} interrupted, {} {}\n", study_.name, study_.preset,
               done_, failed_, interrupted_, not_run,
               executor_->name() == "local" ? "not run" : "queued or running on the cluster");
    if (detached && not_run > 0)
      fmt::print(out_, "following: `campaign status {}`; resuming the follow: the same `campaign run` again; "
                       "cancelling: `campaign cancel {}`\n", study_.file, study_.file);
    if (o_.report) o_.report(true);
    if (stopping_) return 130;
    if (submit_failed_ || failed_ > 0 || interrupted_left_ > 0) return 1;
    return detached || not_run == 0 ? 0 : 1;
  }

  // One look at the SLURM tasks an earlier session left: ingest what ended.
  void settle() {
    prepare(/*register_runs=*/false);
    if (held_.runs.empty()) return;
    executor_ = make_executor("slurm");
    for (const ExecutorEvent& e : executor_->poll()) handle(e);
  }

 private:
  // Registers the study (or reads its runs), ingests outcomes that finished after an
  // earlier coordinator died, and sorts the runs: done, failed, with a scheduler, to run.
  void prepare(bool register_runs) {
    const std::vector<StoredRun> stored =
        register_runs ? store_.register_study(study_) : store_.statuses(study_.name, study_.preset);
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < study_.runs.size(); ++i) index[study_.runs[i].id] = i;
    int elsewhere = 0;
    for (const StoredRun& s : stored) {
      const auto it = index.find(s.id);
      if (it == index.end()) continue;
      const size_t i = it->second;
      RunStatus status = s.status;
      if (in_flight(status) && s.executor == "slurm" && !s.job_id.empty()) {
        // a scheduler's task may still be on it: follow it (SLURM, or status), never start it again
        if (o_.executor == "slurm" || !register_runs) {
          held_.runs.emplace_back(i, s.job_id);
          outstanding_.insert(i);
        } else {
          ++elsewhere;
        }
        continue;
      }
      if (status != RunStatus::kDone && ingestor_.ingest_done_leftover(study_.runs[i])) status = RunStatus::kDone;
      if (status == RunStatus::kDone) ++done_;
      else if (status == RunStatus::kFailed && !o_.retry_failed) ++failed_;
      else {
        to_run_.push_back(i);
        outstanding_.insert(i);
      }
    }
    if (elsewhere > 0)
      notes_.push_back(fmt::format("{} run(s) are queued or running as SLURM jobs: left to them (`campaign run "
                                   "--executor slurm` follows them, `campaign cancel` cancels them)", elsewhere));
    held_.jobs = open_jobs(store_.db(), "slurm");
    if (!register_runs) return;
    std::filesystem::create_directories(o_.work_dir / "beds");
    // beds cached by earlier campaigns (or other studies) are recorded too
    for (const auto& [key, run] : study_beds(study_)) {
      if (!bed_cached(o_.work_dir / "beds", *run) || store_.has_bed(key)) continue;
      record_bed(*run);
    }
  }

  std::unique_ptr<Executor> make_executor(const std::string& kind) {
    if (kind == "local") {
      LocalPoolOptions l;
      l.jobs = o_.jobs;
      l.threads = o_.threads;
      l.timeout = o_.timeout;
      l.checkpoint_interval = o_.checkpoint_interval;
      l.executable = o_.executable;
      l.work_dir = o_.work_dir;
      return make_local_executor(study_, l, err_);
    }
    SlurmExecutorOptions s;
    s.settings = o_.slurm;
    s.settings.threads = o_.threads > 0 ? o_.threads : 1;
    s.settings.checkpoint_interval = o_.checkpoint_interval;
    s.settings.work_dir = std::filesystem::absolute(o_.work_dir);
    s.poll_interval = o_.poll_interval;
    s.detach = o_.detach;
    s.cost_db = o_.db.string();
    return make_slurm_executor(study_, s, held_);
  }

  // The main loop: events in, database and progress out. Returns true when it left
  // with work still on the cluster (detached, or Ctrl-C on a scheduler's runs).
  bool follow() {
    while (true) {
      if (g_signal.load() && !stopping_) {
        g_signal.store(0);
        stopping_ = true;
        progress_.event(fmt::format("signal: {}", executor_->name() == "local" ? "stopping" : "leaving"));
        if (!executor_->interrupt(false)) {
          for (const ExecutorEvent& e : executor_->poll()) handle(e);
          return true;
        }
      } else if (stopping_ && g_signal.exchange(0) != 0) {
        executor_->interrupt(true);
      }
      for (const ExecutorEvent& e : executor_->poll()) handle(e);
      lock_.heartbeat();
      progress_.update(progress_state(), now());
      if (executor_->idle()) return false;
      if (executor_->detached() && !stopping_) return true;
      report_if_due();
    }
  }

  // --report, while following: between polls, never inside a database write; at the
  // first pass that goes on, then once per report_interval. run() writes it once more
  // at the end, so a detached session (which leaves after its first pass) writes it once.
  void report_if_due() {
    if (!o_.report || now() - last_report_ < o_.report_interval) return;
    last_report_ = now();
    o_.report(false);
  }

  void handle(const ExecutorEvent& e) {
    using Kind = ExecutorEvent::Kind;
    const StudyRun& r = study_.runs[e.run];
    switch (e.kind) {
      case Kind::kJobSubmitted: record_job(store_.db(), e.job); break;
      case Kind::kJobEnded: mark_job_ended(store_.db(), e.job_id); break;
      case Kind::kRunQueued:
        store_.mark_started(r.id, RunStatus::kQueued, executor_->threads(), executor_->name(), e.job_id);
        break;
      case Kind::kRunStarted:
        if (e.job_id.empty()) {
          store_.mark_started(r.id, RunStatus::kRunning, executor_->threads(), executor_->name());
          progress_.event(fmt::format("run {} started: {}", r.id, r.label));
        } else {
          store_.mark_running(r.id);
          progress_.event(fmt::format("run {} started: {} (job {})", r.id, r.label, e.job_id));
        }
        break;
      case Kind::kRunEnded: run_ended(e); break;
      case Kind::kBedBuilt:
        try {
          record_bed(r);
        } catch (const std::exception& ex) {
          progress_.event(fmt::format("bed {}: built, but could not be recorded: {}", r.bed_key, ex.what()));
        }
        progress_.event(e.text);
        break;
      case Kind::kBedFailed: progress_.event(fmt::format("bed {}: FAILED: {}", e.bed_key, e.text)); break;
      case Kind::kSubmitFailed:
        submit_failed_ = true;
        fmt::print(err_, "campaign run: {}\n", e.text);
        break;
      case Kind::kNote: progress_.event(e.text); break;
    }
  }

  void run_ended(const ExecutorEvent& e) {
    const StudyRun& r = study_.runs[e.run];
    Ingested got;
    try {
      got = ingestor_.record(r, e.end);
    } catch (const std::exception& ex) {
      // one bad outcome must not stop the campaign (nor leave the run 'running')
      store_.record_failure(r.id, RunStatus::kFailed, std::string("could not record the outcome: ") + ex.what(),
                            e.end.wall_seconds);
      got.status = RunStatus::kFailed;
      got.message = fmt::format("run {}: could not record its end: {}", r.id, ex.what());
    }
    progress_.event(got.message);
    if (got.status == RunStatus::kDone) {
      ++done_;
      done_sim_ += got.simulated_time;
      done_wall_ += got.wall_seconds;
    } else if (got.status == RunStatus::kFailed) {
      ++failed_;
    } else {
      ++interrupted_;
    }
    if (got.status == RunStatus::kInterrupted && got.retry && executor_->requeues_interrupted()) {
      executor_->submit(plan_work(study_, {e.run}, o_.work_dir / "beds"));
      return;
    }
    if (got.status == RunStatus::kInterrupted) ++interrupted_left_;
    outstanding_.erase(e.run);
  }

  ProgressState progress_state() const {
    ProgressState s;
    s.done = done_;
    s.failed = failed_;
    const std::vector<RunningRun> running = executor_->running();
    s.running = static_cast<int>(running.size());
    s.queued = executor_->waiting();
    s.left = std::max(0, static_cast<int>(outstanding_.size()) - s.running - s.queued);
    double sim_left = 0, rate_sum = 0;
    int rates = 0;
    std::set<size_t> busy;
    for (const RunningRun& r : running) {
      busy.insert(r.run);
      s.items.push_back({study_.runs[r.run].id.substr(0, 6), r.sim_time, r.total_time, false});
      sim_left += r.total_time - r.sim_time;
      if (r.sim_time > 0) {
        rate_sum += (now() - r.started) / r.sim_time;
        ++rates;
      }
    }
    for (const std::string& key : executor_->beds_in_progress()) s.items.push_back({"bed " + key.substr(0, 6), 0, 0, true});
    for (size_t i : outstanding_)
      if (!busy.count(i)) sim_left += scheduled_time(study_.runs[i].scene);
    // wall seconds per simulated second: from finished runs, else from the running ones
    const double rate = done_sim_ > 0 ? done_wall_ / done_sim_ : rates ? rate_sum / rates : 0.0;
    s.eta_seconds = estimate_eta(sim_left, rate, executor_->parallel());
    return s;
  }

  void record_bed(const StudyRun& r) {
    const std::filesystem::path file = bed_path(o_.work_dir / "beds", r.scene);
    const terra::LoadedBed bed = terra::load_bed(file.string());
    store_.record_bed(r.bed_key, bed.key_text, file.string(), bed.bed.figures);
  }

  const Study& study_;
  const CampaignOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  CoordinatorLock lock_;
  CampaignStore store_;
  Ingestor ingestor_;
  ProgressLine progress_;
  std::unique_ptr<Executor> executor_;
  std::vector<size_t> to_run_;
  SlurmLeftovers held_;
  std::set<size_t> outstanding_;  // runs not yet ended for good in this session
  std::vector<std::string> notes_;
  bool stopping_ = false, submit_failed_ = false;
  int done_ = 0, failed_ = 0, interrupted_ = 0, interrupted_left_ = 0;
  double done_sim_ = 0, done_wall_ = 0, last_report_ = -1e300;
};

}  // namespace

std::filesystem::path run_dir(const CampaignOptions& o, const std::string& run_id) {
  return o.work_dir / "runs" / run_id;
}

// A database refused before anything is made: no lock file, no folder, no bed.
void check_database(const CampaignOptions& options) {
  const std::span<const Migration> migrations = schema_migrations();
  try {
    check_database_for_writing(options.db, migrations.empty() ? 0 : migrations.back().version);
  } catch (const wheelsoil::Error&) {
    // a coordinator that started a moment earlier may be creating this database: it is
    // empty or half made until its schema is committed; name that coordinator instead
    // (calling the file damaged would invite removing it under the other's feet)
    if (std::string holder; CoordinatorLock::database_held(options.db, holder))
      throw std::runtime_error(holder + CoordinatorLock::kAdvice);
    throw;
  }
}

int run_campaign(const Study& study, const CampaignOptions& options, std::ostream& out, std::ostream& err) {
  check_database(options);
  if (options.executor == "slurm") {
    const std::filesystem::path db_dir = std::filesystem::absolute(options.db).parent_path();
    if (const std::string fs = network_filesystem(db_dir); !fs.empty())
      throw std::runtime_error(fmt::format(
          "the database {} is on a network filesystem ({}), where SQLite's locking cannot be trusted: keep it on "
          "this login node's local disk (--db /local/path/campaign.db) and only the work folder (--work-dir) on "
          "the filesystem the nodes share", options.db.string(), fs));
  }
  Coordinator c(study, options, out, err);
  return c.run();
}

bool settle_cluster_runs(const Study& study, const CampaignOptions& options, std::ostream& out) {
  check_database(options);
  std::string holder;
  if (!CoordinatorLock::available(options.db, options.work_dir, holder)) {
    fmt::print(out, "({}: it records what finishes)\n", holder);
    return false;
  }
  Coordinator c(study, options, out, out);
  c.settle();
  return true;
}

}  // namespace campaign
