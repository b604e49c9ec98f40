#include "run/slurm_executor.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "common/atomic_file.hpp"
#include "run/run_scene.hpp"
#include "run/slurm_client.hpp"

namespace campaign {

namespace {

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// The last "progress <t> <total>" line of a worker's log (its last 4 KB).
double progress_in_log(const std::filesystem::path& log) {
  std::ifstream f(log, std::ios::binary);
  if (!f) return 0.0;
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  f.seekg(std::max<std::streamoff>(0, size - 4096));
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  double last = 0.0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    double t = 0, total = 0;
    if (std::sscanf(line.c_str(), "progress %lf %lf", &t, &total) == 2) last = t;
  }
  return last;
}

// A copy of this binary in the work folder, named by its content: every task of a
// campaign runs the coordinator's engine even if the build is replaced meanwhile, and
// the copy is on the filesystem the nodes share.
std::filesystem::path shared_executable(const std::filesystem::path& work_dir) {
  std::ifstream self("/proc/self/exe", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(self)), std::istreambuf_iterator<char>());
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  const std::filesystem::path dir = work_dir / "bin", exe = dir / fmt::format("campaign-{:016x}", h);
  if (std::filesystem::exists(exe)) return exe;
  std::filesystem::create_directories(dir);
  wheelsoil::write_file_atomically(exe, bytes, 0755);
  return exe;
}

// A task of a run array that this session follows.
struct Task {
  size_t run = 0;
  std::string bed_key;
  bool started = false;
  double seen_running = 0.0, sim_time = 0.0, total_time = 0.0;
};

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(const Study& study, const SlurmExecutorOptions& o, const SlurmLeftovers& left)
      : study_(study), o_(o), s_(o.settings) {
    SlurmClient::require_tools();
    max_array_ = client_.max_array_size();
    partition_max_ = client_.partition_max_minutes(s_.partition);
    std::set<std::string> keys;
    for (const auto& [run, task] : left.runs) {
      follow(task, run);
      keys.insert(study_.runs[run].bed_key);
    }
    for (const SchedulerJob& j : left.jobs)
      if (j.kind == "bed") open_beds_[j.bed_key] = j.job_id;
    for (const auto& [key, job] : open_beds_)
      if (keys.count(key)) beds_[job] = key;
  }

  std::string name() const override { return "slurm"; }
  std::string describe() const override {
    return fmt::format("SLURM{} with {} thread(s) per run{}", s_.partition.empty() ? "" : " partition " + s_.partition,
                       s_.threads, o_.detach ? " (detached)" : "");
  }
  int threads() const override { return s_.threads; }
  int parallel() const override { return running_count_ > 0 ? running_count_ : 0; }
  bool requeues_interrupted() const override { return false; }
  bool detached() const override { return o_.detach; }
  bool idle() const override { return tasks_.empty() && beds_.empty(); }
  int waiting() const override {
    int n = 0;
    for (const auto& [id, t] : tasks_) n += !t.started;
    return n;
  }
  std::vector<RunningRun> running() const override {
    std::vector<RunningRun> out;
    for (const auto& [id, t] : tasks_)
      if (t.started) out.push_back({t.run, t.sim_time, t.total_time, t.seen_running});
    return out;
  }
  std::vector<std::string> beds_in_progress() const override {
    std::vector<std::string> out;
    for (const auto& [job, key] : beds_) out.push_back(key);
    return out;
  }

  bool interrupt(bool) override {
    note(fmt::format("stopped following; the jobs stay queued and running on the cluster. `campaign status` "
                     "shows them (and records what finished), `campaign run` with the same options follows them "
                     "again, `campaign cancel {}` cancels them", study_.name));
    return false;
  }

  void submit(const WorkPlan& plan) override {
    try {
      submit_jobs(plan);
    } catch (const SlurmError& e) {
      ExecutorEvent failed;
      failed.kind = ExecutorEvent::Kind::kSubmitFailed;
      failed.text = std::string(e.what()) + "; the runs not yet submitted stay pending";
      events_.push_back(std::move(failed));
    }
    next_poll_ = now() + std::min(o_.poll_interval, 2.0);
  }

  std::vector<ExecutorEvent> poll() override {
    if (now() < next_poll_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return std::move(events_);
    }
    next_poll_ = now() + o_.poll_interval;
    std::map<std::string, QueuedTask> queue;
    try {
      queue = client_.queue();
    } catch (const SlurmError& e) {
      note(std::string(e.what()) + "; trying again at the next poll");
      return std::move(events_);
    }
    check_beds(queue);
    check_tasks(queue);
    return std::move(events_);
  }

 private:
  void submit_jobs(const WorkPlan& plan) {
    if (s_.executable.empty()) s_.executable = shared_executable(s_.work_dir);
    const CostModel model = measured_cost_model(o_.cost_db);
    const std::string stamp = fmt::format("{:.0f}-{}", unix_now(), getpid());
    const std::vector<SlurmJobSpec> jobs = slurm_jobs(study_, plan, s_, model, max_array_, partition_max_, stamp);
    std::map<int, std::string> job_ids;  // spec index -> its bed job's id
    for (size_t k = 0; k < jobs.size(); ++k) {
      const SlurmJobSpec& j = jobs[k];
      if (j.kind == SlurmJobSpec::Kind::kBed) {
        job_ids[static_cast<int>(k)] = bed_job(j);
        continue;
      }
      const std::string dependency = j.after >= 0 ? job_ids.at(j.after) : "";
      prepare_tasks(j);
      const std::string id = sbatch(j, dependency);
      record(j, id, "runs", static_cast<int>(j.runs.size()));
      note(fmt::format("submitted array {} ({}, {} run(s), --time {}{})", id, j.name, j.runs.size(), j.time,
                       dependency.empty() ? "" : ", after bed job " + dependency));
      for (size_t t = 0; t < j.runs.size(); ++t) {
        const std::string task = fmt::format("{}_{}", id, t);
        follow(task, j.runs[t]);
        ExecutorEvent e;
        e.kind = ExecutorEvent::Kind::kRunQueued;
        e.run = j.runs[t];
        e.job_id = task;
        events_.push_back(std::move(e));
      }
    }
  }

  void note(const std::string& text) {
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kNote;
    e.text = text;
    events_.push_back(std::move(e));
  }

  void follow(const std::string& task, size_t run) {
    Task t;
    t.run = run;
    t.bed_key = study_.runs[run].bed_key;
    t.total_time = scheduled_time(study_.runs[run].scene);
    tasks_[task] = t;
    ++array_tasks_[array_of(task)];
  }

  std::filesystem::path run_dir(size_t run) const { return s_.work_dir / "runs" / study_.runs[run].id; }
  std::filesystem::path task_log(const std::string& task, size_t run) const {
    return run_dir(run) / ("slurm-" + task + ".out");
  }

  std::string sbatch(const SlurmJobSpec& j, const std::string& dependency) {
    std::filesystem::create_directories(j.script.parent_path());
    wheelsoil::write_file_atomically(j.script, j.script_text);
    std::vector<std::string> args = j.args;
    if (!dependency.empty()) args.push_back("--dependency=afterok:" + dependency);
    return client_.submit(args, j.script);
  }

  void record(const SlurmJobSpec& j, const std::string& id, const std::string& kind, int tasks) {
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kJobSubmitted;
    e.job = {id, "slurm", kind, study_.name, study_.preset, j.bed_key, j.name,
             std::filesystem::relative(j.script, s_.work_dir).string(), s_.work_dir.string(), tasks, unix_now(), false};
    events_.push_back(std::move(e));
  }

  // A bed job, or the one already queued for the same bed (by this or another study).
  std::string bed_job(const SlurmJobSpec& j) {
    if (const auto it = open_beds_.find(j.bed_key); it != open_beds_.end()) {
      beds_[it->second] = j.bed_key;
      note(fmt::format("bed {}: already being built by job {}", j.bed_key, it->second));
      return it->second;
    }
    write_bed_scene(s_.work_dir, study_.runs[j.runs.front()]);
    const std::string id = sbatch(j, "");
    record(j, id, "bed", 1);
    open_beds_[j.bed_key] = id;
    beds_[id] = j.bed_key;
    note(fmt::format("submitted bed job {} ({}, --time {})", id, j.name, j.time));
    return id;
  }

  // The run folders, their scenes, and the task links the array's --output goes through.
  void prepare_tasks(const SlurmJobSpec& j) {
    const std::filesystem::path links = j.script.parent_path() / j.script.stem();
    std::filesystem::create_directories(links);
    for (size_t t = 0; t < j.runs.size(); ++t) {
      const StudyRun& r = study_.runs[j.runs[t]];
      write_run_scene(s_.work_dir, r);
      // an outcome of an earlier attempt (failed, interrupted) must not pass for this one's
      std::filesystem::remove(run_dir(j.runs[t]) / "outcome.yaml");
      const std::filesystem::path link = links / std::to_string(t);
      std::filesystem::remove(link);
      std::filesystem::create_directory_symlink(std::filesystem::path("../../..") / "runs" / r.id, link);
    }
  }

  // "COMPLETED", "CANCELLED", ... of the task, from slurmctld's memory of finished jobs.
  std::optional<EndedTask> scheduler_record(const std::string& task) {
    const std::string array = array_of(task);
    if (!shown_.count(array))
      for (const EndedTask& t : client_.show_job(array)) shown_[array][t.id] = t;
    const auto& tasks = shown_[array];
    const auto it = tasks.find(task);
    return it == tasks.end() ? std::nullopt : std::optional<EndedTask>(it->second);
  }

  void check_beds(const std::map<std::string, QueuedTask>& queue) {
    for (auto it = beds_.begin(); it != beds_.end();) {
      const std::string& job = it->first;  // not a structured binding: clang 14 (the fuzz
      const std::string& key = it->second;  // preset) cannot capture one in a lambda (C++20)
      if (queue.count(job)) {
        ++it;
        continue;
      }
      open_beds_.erase(key);
      ExecutorEvent e;
      e.bed_key = key;
      e.job_id = job;
      const auto run = std::find_if(study_.runs.begin(), study_.runs.end(), [&](const StudyRun& r) { return r.bed_key == key; });
      if (run != study_.runs.end() && bed_cached(s_.work_dir / "beds", *run)) {
        e.kind = ExecutorEvent::Kind::kBedBuilt;
        e.run = static_cast<size_t>(run - study_.runs.begin());
        e.text = fmt::format("bed {}: built by job {}", key, job);
        events_.push_back(std::move(e));
      } else {
        const std::optional<EndedTask> rec = scheduler_record(job);
        const std::string reason = fmt::format(
            "the bed job {} ended {} without the bed (log: {})", job,
            rec ? fmt::format("{} (exit {})", rec->state, rec->exit_code) : std::string("with no record left"),
            (s_.work_dir / "beds" / (key + ".slurm-" + job + ".out")).string());
        e.kind = ExecutorEvent::Kind::kBedFailed;
        e.text = reason;
        events_.push_back(std::move(e));
        fail_dependants(key, reason, queue);
      }
      ExecutorEvent ended;
      ended.kind = ExecutorEvent::Kind::kJobEnded;
      ended.job_id = job;
      events_.push_back(std::move(ended));
      it = beds_.erase(it);
    }
  }

  // Runs waiting on a bed that failed: their tasks are cancelled (SLURM's
  // --kill-on-invalid-dep usually has already) and they fail with the bed's reason.
  void fail_dependants(const std::string& key, const std::string& reason,
                       const std::map<std::string, QueuedTask>& queue) {
    std::vector<std::string> cancel;
    for (auto it = tasks_.begin(); it != tasks_.end();) {
      if (it->second.bed_key != key || it->second.started) {
        ++it;
        continue;
      }
      if (queue.count(it->first)) cancel.push_back(it->first);
      ExecutorEvent e;
      e.kind = ExecutorEvent::Kind::kRunEnded;
      e.run = it->second.run;
      e.job_id = it->first;
      e.end.cause = AttemptEnd::Cause::kNeverStarted;
      e.end.bed_failed = true;
      e.end.how = reason;
      events_.push_back(std::move(e));
      task_gone(it->first);
      it = tasks_.erase(it);
    }
    try {
      client_.cancel(cancel);
    } catch (const SlurmError& e) {
      note(e.what());
    }
  }

  void check_tasks(const std::map<std::string, QueuedTask>& queue) {
    shown_.clear();
    running_count_ = 0;
    for (auto it = tasks_.begin(); it != tasks_.end();) {
      const std::string& id = it->first;
      Task& t = it->second;
      const auto q = queue.find(id);
      if (q != queue.end()) {
        if (q->second.state != "PENDING" && !t.started) {
          t.started = true;
          t.seen_running = now();
          ExecutorEvent e;
          e.kind = ExecutorEvent::Kind::kRunStarted;
          e.run = t.run;
          e.job_id = id;
          events_.push_back(std::move(e));
        }
        if (t.started) {
          ++running_count_;
          t.sim_time = progress_in_log(task_log(id, t.run));
        }
        ++it;
        continue;
      }
      ExecutorEvent e;
      e.kind = ExecutorEvent::Kind::kRunEnded;
      e.run = t.run;
      e.job_id = id;
      e.end = ended(id, t);
      events_.push_back(std::move(e));
      task_gone(id);
      it = tasks_.erase(it);
    }
  }

  void task_gone(const std::string& task) {
    const std::string array = array_of(task);
    if (--array_tasks_[array] > 0) return;
    array_tasks_.erase(array);
    ExecutorEvent e;
    e.kind = ExecutorEvent::Kind::kJobEnded;
    e.job_id = array;
    events_.push_back(std::move(e));
  }

  // How a task that left the queue ended: its exit file (written by the job script),
  // else what slurmctld still remembers.
  AttemptEnd ended(const std::string& task, const Task& t) {
    AttemptEnd end;
    const std::filesystem::path log = task_log(task, t.run);
    end.log = log.string();
    end.wall_seconds = t.started ? now() - t.seen_running : 0.0;
    int code = -1, signalled = 0;
    if (std::ifstream f(run_dir(t.run) / ("slurm-" + task + ".exit")); f) {
      std::string word1, word2;
      f >> word1 >> code >> word2 >> signalled;
    }
    if (code >= 0 && !signalled) {
      end.cause = AttemptEnd::Cause::kExited;
      end.how = fmt::format("exited with code {} (job {})", code, task);
      return end;
    }
    const std::optional<EndedTask> rec = scheduler_record(task);
    if (rec) end.state = rec->state;
    if (code >= 0) {  // it had SIGTERM: a cancel, or the --signal ahead of its time limit
      end.cause = AttemptEnd::Cause::kScheduler;
      end.how = rec && rec->state.rfind("CANCELLED", 0) == 0
                    ? fmt::format("cancelled job {} (scancel)", task)
                    : fmt::format("sent SIGTERM to job {} ahead of its time limit (--signal B:TERM@{})", task,
                                  s_.signal_margin);
      return end;
    }
    if (!std::filesystem::exists(log)) {  // never ran
      end.cause = AttemptEnd::Cause::kNeverStarted;
      end.how = rec ? fmt::format("job {} ended {} before it started", task, rec->state)
                    : fmt::format("job {} left the queue before it started", task);
      return end;
    }
    end.cause = AttemptEnd::Cause::kScheduler;
    end.how = rec ? fmt::format("{} (job {}, exit {}{})", rec->state, task, rec->exit_code,
                                rec->reason.empty() || rec->reason == "None" ? "" : ", " + rec->reason)
                  : fmt::format("job {} left the queue with no exit file and no record in slurmctld (a node "
                                "failure?)", task);
    return end;
  }

  const Study& study_;
  SlurmExecutorOptions o_;
  SlurmSettings s_;
  SlurmClient client_;
  int max_array_ = 1001;
  std::optional<int> partition_max_;
  std::map<std::string, Task> tasks_;                   // task id -> task
  std::map<std::string, int> array_tasks_;              // array id -> tasks still followed
  std::map<std::string, std::string> beds_;             // bed job id -> bed key, followed
  std::map<std::string, std::string> open_beds_;        // bed key -> a queued job building it
  std::map<std::string, std::map<std::string, EndedTask>> shown_;  // this poll's scontrol answers
  std::vector<ExecutorEvent> events_;
  double next_poll_ = 0.0;
  int running_count_ = 0;
};

}  // namespace

std::unique_ptr<Executor> make_slurm_executor(const Study& study, const SlurmExecutorOptions& options,
                                              const SlurmLeftovers& leftovers) {
  return std::make_unique<SlurmExecutor>(study, options, leftovers);
}

}  // namespace campaign
