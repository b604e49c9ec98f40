#include "run/coordinator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "run/outcome.hpp"
#include "run/run_scene.hpp"
#include "store/campaign_store.hpp"
#include "terra/bed_file.hpp"

namespace campaign {

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_coordinator_signal(int sig) { g_signal.store(sig); }

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// A worker process: its pipe, its log, and what it last said about its progress.
struct Child {
  pid_t pid = -1;
  int fd = -1;
  bool is_bed = false;
  size_t run = 0;  // index into the study's runs (the bed job: a run that needs the bed)
  double started = 0.0, sim_time = 0.0, total_time = 0.0;
  bool timed_out = false;
  double term_sent = 0.0;  // when SIGTERM went out (timeout): SIGKILL after a grace period
  std::ofstream log;
  std::string partial;
};

double scheduled_time(const SceneFile& s) { return s.drive.rest_time + s.drive.ramp_time + s.drive.hold_time; }

class Coordinator {
 public:
  Coordinator(const Study& study, const CampaignOptions& o, std::ostream& out, std::ostream& err)
      : study_(study), o_(o), out_(out), err_(err), store_(CampaignStore::open(o.db)) {
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    jobs_ = o.jobs > 0 ? o.jobs : std::max(1, cores / std::max(1, o.threads));
    threads_ = o.threads > 0 ? o.threads : std::max(1, cores / jobs_);
    if (jobs_ * threads_ > cores)
      fmt::print(err_, "campaign: warning: {} workers x {} threads exceed the {} cores; OpenMP's spinning "
                       "barriers make oversubscribed runs many times slower\n", jobs_, threads_, cores);
    tty_ = o.force_tty || (!o.force_quiet && isatty(STDOUT_FILENO));
    // /proc/self/exe is this very binary even if the file is rebuilt meanwhile, so
    // every worker of a campaign runs the coordinator's engine
    exe_ = o.executable.empty() ? std::filesystem::path("/proc/self/exe") : o.executable;
    // one coordinator per work folder: two would start the same runs twice
    std::filesystem::create_directories(o.work_dir);
    const std::string lock = (o.work_dir / "coordinator.lock").string();
    lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
      throw std::runtime_error("another `campaign run` is using " + o.work_dir.string() + " (lock " + lock +
                               "); wait for it, or give this one its own --work-dir");
  }
  ~Coordinator() {
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  int run() {
    std::signal(SIGINT, on_coordinator_signal);
    std::signal(SIGTERM, on_coordinator_signal);
    g_signal.store(0);
    prepare();
    fmt::print(out_, "study {} (preset {}): {} runs: {} done, {} to run on {} worker(s) x {} thread(s); "
                     "database {}\n",
               study_.name, study_.preset, study_.runs.size(), done_, queue_.size(), jobs_, threads_,
               o_.db.string());
    last_status_ = now();
    while (!queue_.empty() || !children_.empty()) {
      if (g_signal.load() && !stopping_) stop_all();
      if (stopping_ && g_signal.load() && second_signal()) kill_all();
      if (!stopping_) start_jobs();
      if (children_.empty()) break;  // nothing runnable (a failed bed left its runs)
      pump(500);
      reap();
      show_progress();
      if (o_.report && now() - last_report_ >= o_.report_interval) {
        last_report_ = now();
        o_.report(false);
      }
    }
    if (tty_) fmt::print(out_, "\n");
    fmt::print(out_, "study {} (preset {}): {} done, {} failed, {} interrupted, {} not run\n", study_.name,
               study_.preset, done_, failed_, interrupted_, queue_.size());
    if (o_.report) o_.report(true);
    if (stopping_) return 130;
    return failed_ > 0 || !queue_.empty() ? 1 : 0;
  }

 private:
  // Registers the study, ingests outcomes that finished after an earlier
  // coordinator died, and queues what is left.
  void prepare() {
    const std::vector<RunStatus> statuses = store_.register_study(study_);
    std::filesystem::create_directories(beds_dir());
    for (size_t i = 0; i < study_.runs.size(); ++i) {
      const StudyRun& r = study_.runs[i];
      std::string status = statuses[i].status;
      const std::filesystem::path outcome = run_dir(o_, r.id) / "outcome.yaml";
      if (status != "done" && std::filesystem::exists(outcome)) {
        const RunOutcome got = read_outcome(outcome);
        if (got.status == "done") {
          store_.record_outcome(r.id, got, threads_);
          status = "done";
        }
      }
      if (status == "done") ++done_;
      else if (status == "failed" && !o_.retry_failed) ++failed_;
      else queue_.push_back(i);
    }
    // beds cached by earlier campaigns (or other studies) are recorded too
    for (const auto& [key, run] : study_beds(study_)) {
      if (!bed_ready(run->scene) || store_.has_bed(key)) continue;
      record_bed(*run);
    }
  }

  void record_bed(const StudyRun& r) {
    const std::filesystem::path file = bed_path(beds_dir(), r.scene);
    const terra::LoadedBed bed = terra::load_bed(file.string());
    store_.record_bed(r.bed_key, bed.key_text, file.string(), bed.bed.figures);
  }

  std::filesystem::path beds_dir() const { return o_.work_dir / "beds"; }
  bool bed_ready(const SceneFile& s) const { return std::filesystem::exists(bed_path(beds_dir(), s)); }

  void start_jobs() {
    for (auto it = queue_.begin(); it != queue_.end() && static_cast<int>(children_.size()) < jobs_;) {
      const StudyRun& r = study_.runs[*it];
      if (bed_ready(r.scene)) {
        spawn(*it, false);
        it = queue_.erase(it);
        continue;
      }
      if (!building_.count(r.bed_key) && !failed_beds_.count(r.bed_key)) {
        building_.insert(r.bed_key);
        spawn(*it, true);
      }
      ++it;
    }
  }

  void spawn(size_t index, bool is_bed) {
    const StudyRun& r = study_.runs[index];
    const std::filesystem::path dir = is_bed ? beds_dir() : run_dir(o_, r.id);
    std::filesystem::create_directories(dir);
    const std::filesystem::path scene = (is_bed ? dir / (r.bed_key + ".scene.yaml") : dir / "scene.yaml");
    {
      // temp file and rename: another campaign's bed job may be reading the old one
      const std::filesystem::path tmp = scene.string() + "." + std::to_string(getpid());
      std::ofstream(tmp) << resolved_scene_yaml(r.scene);
      std::filesystem::rename(tmp, scene);
    }
    std::vector<std::string> args = {exe_.string(), "worker", is_bed ? "bed" : "run", scene.string(),
                                     "--bed-cache", beds_dir().string(), "-j", std::to_string(threads_)};
    if (!is_bed) {
      for (const std::string& a : {std::string("--run-dir"), dir.string(), std::string("--id"), r.id,
                                   std::string("--checkpoint-interval"), fmt::format("{}", o_.checkpoint_interval)})
        args.push_back(a);
      store_.mark_running(r.id, threads_);
    }
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      // the worker: its output to the pipe; it stops (and checkpoints) if the coordinator dies
      dup2(fds[1], STDOUT_FILENO);
      dup2(fds[1], STDERR_FILENO);
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(1);
      setenv("OMP_NUM_THREADS", std::to_string(threads_).c_str(), 1);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    Child c;
    c.pid = pid;
    c.fd = fds[0];
    c.is_bed = is_bed;
    c.run = index;
    c.started = now();
    c.total_time = scheduled_time(r.scene);
    c.log.open(is_bed ? dir / (r.bed_key + ".log") : dir / "log.txt", std::ios::app);
    event(is_bed ? fmt::format("bed {}: building for run {}", r.bed_key, r.id)
                 : fmt::format("run {} started: {}", r.id, r.label));
    children_.push_back(std::move(c));
  }

  // Reads what the workers wrote (waits up to timeout_ms for any of them).
  void pump(int timeout_ms) {
    std::vector<pollfd> fds;
    for (const Child& c : children_) fds.push_back({c.fd, POLLIN, 0});
    if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
    for (size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = read(children_[k].fd, buf, sizeof buf);
      if (n <= 0) continue;
      Child& c = children_[k];
      c.log.write(buf, n);
      c.log.flush();
      c.partial.append(buf, n);
      for (size_t nl; (nl = c.partial.find('\n')) != std::string::npos;) {
        const std::string line = c.partial.substr(0, nl);
        c.partial.erase(0, nl + 1);
        double t = 0, total = 0;
        if (std::sscanf(line.c_str(), "progress %lf %lf", &t, &total) == 2) c.sim_time = t;
      }
    }
  }

  void reap() {
    for (auto it = children_.begin(); it != children_.end();) {
      Child& c = *it;
      // timeout: SIGTERM (the run checkpoints), SIGKILL if it has not gone 30 s later
      if (o_.timeout > 0 && !c.timed_out && now() - c.started > o_.timeout) {
        kill(c.pid, SIGTERM);
        c.timed_out = true;
        c.term_sent = now();
      }
      if (c.timed_out && now() - c.term_sent > 30.0) kill(c.pid, SIGKILL);
      int wstatus = 0;
      if (waitpid(c.pid, &wstatus, WNOHANG) != c.pid) {
        ++it;
        continue;
      }
      pump_rest(c);
      close(c.fd);
      try {
        finish(c, wstatus);
      } catch (const std::exception& e) {
        // one bad outcome must not stop the campaign (nor leave the run 'running')
        const StudyRun& r = study_.runs[c.run];
        event(fmt::format("{} {}: could not record its end: {}", c.is_bed ? "bed" : "run",
                          c.is_bed ? r.bed_key : r.id, e.what()));
        if (!c.is_bed) {
          store_.record_failure(r.id, "failed", std::string("could not record the outcome: ") + e.what(),
                                now() - c.started);
          ++failed_;
        }
      }
      it = children_.erase(it);
    }
  }

  void pump_rest(Child& c) {
    char buf[4096];
    ssize_t n;
    while ((n = read(c.fd, buf, sizeof buf)) > 0) c.log.write(buf, n);
  }

  void finish(Child& c, int wstatus) {
    const StudyRun& r = study_.runs[c.run];
    const std::string how = WIFSIGNALED(wstatus) ? fmt::format("was killed by signal {}", WTERMSIG(wstatus))
                                                 : fmt::format("exited with code {}", WEXITSTATUS(wstatus));
    if (c.is_bed) {
      building_.erase(r.bed_key);
      if (bed_ready(r.scene)) {
        record_bed(r);
        event(fmt::format("bed {}: built in {:.0f} s", r.bed_key, now() - c.started));
      } else if (!stopping_) {
        // every run that needs this bed fails with the reason; the others go on
        failed_beds_.insert(r.bed_key);
        const std::string reason = fmt::format("the bed build {} (log: {})", how,
                                               (beds_dir() / (r.bed_key + ".log")).string());
        for (auto q = queue_.begin(); q != queue_.end();) {
          if (study_.runs[*q].bed_key != r.bed_key) {
            ++q;
            continue;
          }
          store_.record_failure(study_.runs[*q].id, "failed", reason, 0.0);
          ++failed_;
          q = queue_.erase(q);
        }
        event(fmt::format("bed {}: FAILED: {}", r.bed_key, reason));
      }
      return;
    }
    const std::filesystem::path outcome_file = run_dir(o_, r.id) / "outcome.yaml";
    const std::string log = (run_dir(o_, r.id) / "log.txt").string();
    const double wall = now() - c.started;
    std::optional<RunOutcome> outcome;
    if (std::filesystem::exists(outcome_file)) outcome = read_outcome(outcome_file);
    if (outcome && c.timed_out && outcome->status == "interrupted") outcome.reset();  // a timeout is a failure
    if (outcome && (outcome->status == "done" || outcome->status == "failed")) {
      store_.record_outcome(r.id, *outcome, wall);
      if (outcome->status == "done") {
        ++done_;
        done_sim_ += outcome->simulated_time;
        done_wall_ += now() - c.started;
        event(fmt::format("run {} done in {:.0f} s{}", r.id, now() - c.started,
                          outcome->resumed_from_step ? fmt::format(" (resumed at step {})", outcome->resumed_from_step)
                                                     : ""));
      } else {
        ++failed_;
        event(fmt::format("run {} FAILED: {} (log: {})", r.id, outcome->error, log));
      }
    } else if (outcome && outcome->status == "interrupted") {
      store_.record_failure(r.id, "interrupted", outcome->error, wall, outcome->cpu_seconds);
      ++interrupted_;
      queue_.push_back(c.run);  // resumed by the next `campaign run`
      event(fmt::format("run {} interrupted at t = {:.3f} s; checkpoint kept", r.id, c.sim_time));
    } else if (!c.timed_out && WIFSIGNALED(wstatus) && killed_by_someone(WTERMSIG(wstatus)) &&
               ++kills_[c.run] <= kMaxKills) {
      // killed from outside (kill -9, OOM killer, Ctrl-C before its handler was up): not
      // the run's fault; it goes back in the queue and resumes from its last checkpoint
      store_.record_failure(r.id, "interrupted", fmt::format("the worker {} at t = {:.3f} s", how, c.sim_time), wall);
      ++interrupted_;
      queue_.push_back(c.run);
      event(fmt::format("run {} interrupted: the worker {}; it will resume from its last checkpoint", r.id, how));
    } else {
      const std::string reason =
          c.timed_out ? fmt::format("timeout: stopped after {:.0f} s (--timeout {})", now() - c.started, o_.timeout)
                      : fmt::format("the worker {} without an outcome (log: {})", how, log);
      store_.record_failure(r.id, "failed", reason, wall);
      ++failed_;
      event(fmt::format("run {} FAILED: {}", r.id, reason));
    }
  }

  static bool killed_by_someone(int sig) { return sig == SIGKILL || sig == SIGTERM || sig == SIGINT; }

  void stop_all() {
    stopping_ = true;
    event(fmt::format("signal {}: stopping; the running runs write checkpoints (a second signal kills them)",
                      g_signal.load()));
    g_signal.store(0);
    for (const Child& c : children_) kill(c.pid, SIGTERM);
    // the queue stays as it is: `campaign run` again resumes it
  }
  bool second_signal() { return g_signal.exchange(0) != 0; }
  void kill_all() {
    event("second signal: killing the workers (their last periodic checkpoints remain)");
    for (const Child& c : children_) kill(c.pid, SIGKILL);
  }

  void event(const std::string& line) {
    if (tty_) fmt::print(out_, "\r\033[K");
    fmt::print(out_, "{}\n", line);
    out_.flush();
  }

  // "done 12 | running 2 | failed 0 | left 49 | a1b2 3.2/8.5 s | ETA 34 min"
  void show_progress() {
    const double t = now();
    if (!tty_ && t - last_status_ < 60) return;
    if (tty_ && t - last_status_ < 1) return;
    last_status_ = t;
    int running = 0;
    std::string each;
    double running_left = 0, rate_sum = 0;
    int rates = 0;
    for (const Child& c : children_) {
      if (c.is_bed) {
        each += fmt::format(" | bed {}", study_.runs[c.run].bed_key.substr(0, 6));
        continue;
      }
      ++running;
      each += fmt::format(" | {} {:.2f}/{:.2f} s", study_.runs[c.run].id.substr(0, 6), c.sim_time, c.total_time);
      running_left += c.total_time - c.sim_time;
      if (c.sim_time > 0) {
        rate_sum += (t - c.started) / c.sim_time;
        ++rates;
      }
    }
    // wall seconds per simulated second: from finished runs, else from the running ones
    const double rate = done_sim_ > 0 ? done_wall_ / done_sim_ : rates ? rate_sum / rates : 0.0;
    double left = running_left;
    for (size_t i : queue_) left += scheduled_time(study_.runs[i].scene);
    const std::string eta = rate > 0 ? fmt::format(" | ETA {:.0f} min", left * rate / jobs_ / 60) : "";
    const std::string line = fmt::format("done {} | running {} | failed {} | left {}{}{}", done_, running, failed_,
                                         queue_.size(), each, eta);
    if (tty_) fmt::print(out_, "\r\033[K{}", line.substr(0, 160));
    else fmt::print(out_, "{}\n", line);
    out_.flush();
  }

  const Study& study_;
  const CampaignOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  CampaignStore store_;
  int jobs_ = 1, threads_ = 1;
  bool tty_ = false, stopping_ = false;
  std::filesystem::path exe_;
  std::vector<size_t> queue_;
  std::vector<Child> children_;
  std::set<std::string> building_, failed_beds_;
  int done_ = 0, failed_ = 0, interrupted_ = 0;
  int lock_fd_ = -1;
  static constexpr int kMaxKills = 3;  // a run killed more often than this in one campaign fails
  std::map<size_t, int> kills_;
  double done_sim_ = 0, done_wall_ = 0, last_status_ = 0, last_report_ = -1e300;
};

}  // namespace

std::filesystem::path run_dir(const CampaignOptions& o, const std::string& run_id) {
  return o.work_dir / "runs" / run_id;
}

int run_campaign(const Study& study, const CampaignOptions& options, std::ostream& out, std::ostream& err) {
  Coordinator c(study, options, out, err);
  return c.run();
}

}  // namespace campaign
