#include "run/local_executor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fstream>
#include <set>
#include <thread>

#include "run/cost_model.hpp"
#include "run/outcome.hpp"

namespace campaign {

namespace {

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// A worker process: its pipe, its log, and what it last said about its progress.
struct Child {
  pid_t pid = -1;
  int fd = -1;
  bool is_bed = false;
  size_t run = 0;  // index into the study's runs (a bed job: a run that needs the bed)
  double started = 0.0, sim_time = 0.0, total_time = 0.0;
  bool timed_out = false;
  double term_sent = 0.0;  // when SIGTERM went out (timeout): SIGKILL after a grace period
  std::ofstream log;
  std::string log_path, partial;
  std::string tail;  // its last output, kept here too: its log may be on a disk that is full

  void said(const char* buf, ssize_t n) {
    log.write(buf, n);
    tail.append(buf, static_cast<size_t>(n));
    if (tail.size() > 4096) tail.erase(0, tail.size() - 4096);
  }
};

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(const Study& study, const LocalPoolOptions& o, std::ostream& warn) : study_(study), o_(o) {
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    jobs_ = o.jobs > 0 ? o.jobs : std::max(1, cores / std::max(1, o.threads));
    threads_ = o.threads > 0 ? o.threads : std::max(1, cores / jobs_);
    if (jobs_ * threads_ > cores)
      fmt::print(warn, "campaign: warning: {} workers x {} threads exceed the {} cores; OpenMP's spinning "
                       "barriers make oversubscribed runs many times slower\n", jobs_, threads_, cores);
    // /proc/self/exe is this very binary even if the file is rebuilt meanwhile, so
    // every worker of a campaign runs the coordinator's engine
    exe_ = o.executable.empty() ? std::filesystem::path("/proc/self/exe") : o.executable;
  }
  ~LocalExecutor() override {
    for (Child& c : children_)
      if (c.fd >= 0) close(c.fd);
  }

  std::string name() const override { return "local"; }
  std::string describe() const override { return fmt::format("{} worker(s) x {} thread(s)", jobs_, threads_); }
  int threads() const override { return threads_; }
  int parallel() const override { return jobs_; }
  bool requeues_interrupted() const override { return !stopping_; }
  bool idle() const override { return children_.empty() && (queue_.empty() || stopping_); }
  int waiting() const override { return 0; }

  void submit(const WorkPlan& plan) override {
    for (size_t i : plan.runs) queue_.push_back(i);
  }

  std::vector<ExecutorEvent> poll() override {
    events_.clear();
    if (!stopping_) start_jobs();
    if (!children_.empty()) pump(500);
    else if (!queue_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    reap();
    return std::move(events_);
  }

  std::vector<RunningRun> running() const override {
    std::vector<RunningRun> out;
    for (const Child& c : children_)
      if (!c.is_bed) out.push_back({c.run, c.sim_time, c.total_time, c.started});
    return out;
  }

  bool interrupt(bool again) override {
    if (!again) {
      stopping_ = true;
      note("stopping; the running runs write checkpoints (a second signal kills them)");
      for (const Child& c : children_) kill(c.pid, SIGTERM);
    } else {
      note("second signal: killing the workers (their last periodic checkpoints remain)");
      for (const Child& c : children_) kill(c.pid, SIGKILL);
    }
    return true;  // wait for the workers' outcomes
  }

  std::vector<std::string> beds_in_progress() const override { return {building_.begin(), building_.end()}; }

 private:
  std::filesystem::path beds_dir() const { return o_.work_dir / "beds"; }

  void note(const std::string& text) {
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kNote;
    e.text = text;
    events_.push_back(std::move(e));
  }

  void start_jobs() {
    for (auto it = queue_.begin(); it != queue_.end() && static_cast<int>(children_.size()) < jobs_;) {
      const StudyRun& r = study_.runs[*it];
      if (bed_cached(beds_dir(), r)) {
        spawn(*it, false);
        it = queue_.erase(it);
        continue;
      }
      if (failed_beds_.count(r.bed_key)) {  // its bed failed while it waited
        never_started(*it, failed_beds_[r.bed_key]);
        it = queue_.erase(it);
        continue;
      }
      if (!building_.count(r.bed_key)) {
        building_.insert(r.bed_key);
        spawn(*it, true);
      }
      ++it;
    }
  }

  void never_started(size_t run, const std::string& reason) {
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kRunEnded;
    e.run = run;
    e.end.cause = AttemptEnd::Cause::kNeverStarted;
    e.end.bed_failed = true;
    e.end.how = reason;
    events_.push_back(std::move(e));
  }

  void spawn(size_t index, bool is_bed) {
    const StudyRun& r = study_.runs[index];
    const std::filesystem::path scene = is_bed ? write_bed_scene(o_.work_dir, r) : write_run_scene(o_.work_dir, r);
    const std::filesystem::path dir = scene.parent_path();
    std::vector<std::string> args = {exe_.string(), "worker", is_bed ? "bed" : "run", scene.string(),
                                     "--bed-cache", beds_dir().string(), "-j", std::to_string(threads_)};
    if (!is_bed)
      for (const std::string& a : {std::string("--run-dir"), dir.string(), std::string("--id"), r.id,
                                   std::string("--checkpoint-interval"), fmt::format("{}", o_.checkpoint_interval)})
        args.push_back(a);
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
    c.log_path = (is_bed ? dir / (r.bed_key + ".log") : dir / "log.txt").string();
    c.log.open(c.log_path, std::ios::app);
    ExecutorEvent e;
    e.kind = is_bed ? ExecutorEvent::Kind::kNote : ExecutorEvent::Kind::kRunStarted;
    e.run = index;
    if (is_bed) e.text = fmt::format("bed {}: building for run {}", r.bed_key, r.id);
    events_.push_back(std::move(e));
    children_.push_back(std::move(c));
  }

  // Reads what the workers wrote (waits up to timeout_ms for any of them).
  void pump(int timeout_ms) {
    std::vector<pollfd> fds;
    for (const Child& c : children_) fds.push_back({c.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
    for (size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = read(children_[k].fd, buf, sizeof buf);
      if (n <= 0) continue;
      Child& c = children_[k];
      c.said(buf, n);
      c.log.flush();
      c.partial.append(buf, static_cast<size_t>(n));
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
        kill(c.pid, SIGCONT);  // a stopped worker (SIGSTOP, Ctrl-Z) acts on SIGTERM only once continued
        c.timed_out = true;
        c.term_sent = now();
      }
      if (c.timed_out && now() - c.term_sent > 30.0) kill(c.pid, SIGKILL);
      int wstatus = 0;
      if (waitpid(c.pid, &wstatus, WNOHANG) != c.pid) {
        ++it;
        continue;
      }
      char buf[4096];
      for (ssize_t n; (n = read(c.fd, buf, sizeof buf)) > 0;) c.said(buf, n);
      close(c.fd);
      c.fd = -1;
      if (c.is_bed) bed_ended(c, wstatus);
      else run_ended(c, wstatus);
      it = children_.erase(it);
    }
  }

  // a signal that says someone stopped the worker, not that its own code crashed
  static bool killed_from_outside(int wstatus) {
    return WIFSIGNALED(wstatus) &&
           (WTERMSIG(wstatus) == SIGKILL || WTERMSIG(wstatus) == SIGTERM || WTERMSIG(wstatus) == SIGINT);
  }

  static std::string how(int wstatus) {
    return WIFSIGNALED(wstatus) ? fmt::format("was killed by signal {}", WTERMSIG(wstatus))
                                : fmt::format("exited with code {}", WEXITSTATUS(wstatus));
  }

  void bed_ended(const Child& c, int wstatus) {
    const StudyRun& r = study_.runs[c.run];
    building_.erase(r.bed_key);
    ExecutorEvent e;
    e.bed_key = r.bed_key;
    e.run = c.run;
    if (bed_cached(beds_dir(), r)) {
      e.kind = ExecutorEvent::Kind::kBedBuilt;
      e.text = fmt::format("bed {}: built in {:.0f} s", r.bed_key, now() - c.started);
      events_.push_back(std::move(e));
      return;
    }
    if (stopping_) return;  // stopped on purpose: the next campaign builds it
    if (!c.timed_out && killed_from_outside(wstatus) && ++bed_kills_[r.bed_key] <= kMaxKillsFromOutside) {
      // not the bed's fault (kill -9, the OOM killer): its runs still wait in the queue,
      // and the next start_jobs builds it again from the start (the cache file is atomic)
      note(fmt::format("bed {}: the build {}; building it again", r.bed_key, how(wstatus)));
      return;
    }
    // every run that needs this bed fails with the reason; the others go on
    const std::string said = worker_error(c.tail);
    const std::string reason =
        fmt::format("the bed build {}{} (log: {})", how(wstatus), said.empty() ? "" : ": " + said, c.log_path);
    failed_beds_[r.bed_key] = reason;
    e.kind = ExecutorEvent::Kind::kBedFailed;
    e.text = reason;
    events_.push_back(std::move(e));
    for (auto q = queue_.begin(); q != queue_.end();) {
      if (study_.runs[*q].bed_key != r.bed_key) {
        ++q;
        continue;
      }
      never_started(*q, reason);
      q = queue_.erase(q);
    }
  }

  void run_ended(const Child& c, int wstatus) {
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kRunEnded;
    e.run = c.run;
    e.end.wall_seconds = now() - c.started;
    e.end.log = c.log_path;
    e.end.how = how(wstatus);
    e.end.said = worker_error(c.tail);
    if (c.timed_out) {
      e.end.cause = AttemptEnd::Cause::kTimedOut;
      e.end.how = fmt::format("timeout: stopped after {:.0f} s (--timeout {})", e.end.wall_seconds, o_.timeout);
    } else if (killed_from_outside(wstatus)) {
      e.end.cause = AttemptEnd::Cause::kKilledFromOutside;
    }
    events_.push_back(std::move(e));
  }

  const Study& study_;
  LocalPoolOptions o_;
  int jobs_ = 1, threads_ = 1;
  bool stopping_ = false;
  std::filesystem::path exe_;
  std::deque<size_t> queue_;
  std::vector<Child> children_;
  std::set<std::string> building_;
  std::map<std::string, std::string> failed_beds_;  // bed key -> why
  std::map<std::string, int> bed_kills_;            // bed key -> builds killed from outside
  std::vector<ExecutorEvent> events_;
};

}  // namespace

std::unique_ptr<Executor> make_local_executor(const Study& study, const LocalPoolOptions& options,
                                              std::ostream& warn) {
  return std::make_unique<LocalExecutor>(study, options, warn);
}

}  // namespace campaign
