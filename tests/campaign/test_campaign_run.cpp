// `campaign run` end to end through the real executable: a tiny three-run study on
// two workers builds its one bed once; a campaign whose coordinator is killed with
// SIGKILL mid-run resumes inside the interrupted runs and ends with the metrics of
// an uninterrupted campaign, bit for bit; so does one whose run worker, or whose bed's
// worker, is killed on its own.
#include <signal.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "campaign_process.hpp"
#include "run/coordinator_lock.hpp"

namespace fs = std::filesystem;

namespace {

using namespace campaign_process;

std::vector<std::string> run_args(const std::string& study, const std::string& dir) {
  return {CAMPAIGN_EXE, "run", study, "-j", "2", "-t", "1", "--db", dir + "/campaign.db", "--work-dir",
          dir + "/work", "--quiet-progress", "--checkpoint-interval", "0.5"};
}

bool wait_for_checkpoint_in(const std::string& dir) { return wait_for_checkpoint(dir + "/work"); }
void same_metrics(const std::string& a, const std::string& b) { campaign_process::same_metrics(a, b, 3); }

// Three slips on one coarse bed, about 5 s of work each on one thread.
const char* kTinyStudy = R"(study: tiny_run
scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 3}
  bed: {width: 0.2 m, length: 0.3 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, rest: 0.1 s, ramp: 0.05 s, hold: 1.2 s, window: 1 s, dt: 6e-5 s,
          slip_tolerance: 0.2, speed_tolerance: 0.2}  # the machinery is tested here, not the physics
matrix:
  product: {drive.slip: [0.1, 0.3, 0.5]}
)";

// The worker processes of kind `kind` ("run" or "bed") of the campaign whose work
// folder is `work` (from /proc), with the folder each was told to run in (--run-dir).
std::vector<std::pair<pid_t, std::string>> worker_processes(const std::string& work, const std::string& kind) {
  std::vector<std::pair<pid_t, std::string>> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read(e.path() / "cmdline");
    for (char& ch : cmdline)
      if (ch == '\0') ch = ' ';
    if (cmdline.find(" worker " + kind + " ") == std::string::npos || cmdline.find(work) == std::string::npos)
      continue;
    const size_t at = cmdline.find(" --run-dir ");
    const std::string dir =
        at == std::string::npos ? "" : cmdline.substr(at + 11, cmdline.find(' ', at + 11) - at - 11);
    out.emplace_back(std::stoi(name), dir);
  }
  return out;
}

// The run workers whose run has written a checkpoint: killing one of them must resume
// it, not restart it.
std::vector<pid_t> checkpointed_workers(const std::string& work) {
  std::vector<pid_t> out;
  for (const auto& [pid, dir] : worker_processes(work, "run"))
    if (fs::exists(dir + "/checkpoint.h5")) out.push_back(pid);
  return out;
}

bool any_bed_cached(const std::string& work) {
  if (!fs::exists(work + "/beds")) return false;
  for (const auto& e : fs::directory_iterator(work + "/beds"))
    if (e.path().extension() == ".h5") return true;
  return false;
}

}  // namespace

TEST_CASE("a campaign killed with SIGKILL resumes inside its runs and matches an uninterrupted one",
          "[campaign][run]") {
  const std::string study = tmp("tiny_run.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string a = tmp("campaign_a"), b = tmp("campaign_b");
  fs::remove_all(a);
  fs::remove_all(b);
  fs::create_directories(a);
  fs::create_directories(b);

  // uninterrupted
  REQUIRE(wait_exit(start(run_args(study, a), a + "/out.txt")) == 0);
  const std::string db_a = a + "/campaign.db";
  CHECK(count(db_a, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
  // each done run's series went into the database with its metrics, downsampled
  CHECK(count(db_a, "SELECT COUNT(DISTINCT run_id) FROM series_samples") == 3);
  CHECK(count(db_a, "SELECT MAX(n) FROM (SELECT COUNT(*) AS n FROM series_samples GROUP BY run_id)") <= 1000);
  // the bed was built once, by its own job, and every run read it from the cache
  CHECK(count(db_a, "SELECT COUNT(*) FROM beds") == 1);
  int builds = 0, cache_reads = 0;
  for (const auto& e : fs::recursive_directory_iterator(a + "/work")) {
    if (e.path().extension() != ".log" && e.path().filename() != "log.txt") continue;
    const std::string log = read(e.path());
    builds += occurrences(log, ": building");
    cache_reads += occurrences(log, ": from the cache");
  }
  CHECK(builds == 1);
  CHECK(cache_reads == 3);
  // rerunning finds everything done
  REQUIRE(wait_exit(start(run_args(study, a), a + "/again.txt")) == 0);
  CHECK_THAT(read(a + "/again.txt"), Catch::Matchers::Contains("3 runs: 3 done, 0 to run"));

  // interrupted: kill -9 the coordinator once a run has written a checkpoint
  const pid_t coordinator = start(run_args(study, b), b + "/out1.txt");
  REQUIRE(wait_for_checkpoint_in(b));
  kill(coordinator, SIGKILL);
  CHECK(wait_exit(coordinator) == 128 + SIGKILL);
  // the orphaned workers were told to stop (PR_SET_PDEATHSIG) and checkpoint; the
  // rerun waits for them on each run's lock
  REQUIRE(wait_exit(start(run_args(study, b), b + "/out2.txt")) == 0);
  const std::string db_b = b + "/campaign.db";
  CHECK(count(db_b, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
  CHECK(count(db_b, "SELECT COUNT(*) FROM runs WHERE resumed_from_step > 0") >= 1);
  CHECK(count(db_b, "SELECT COUNT(DISTINCT run_id) FROM metrics") == 3);

  same_metrics(db_a, db_b);

  // a worker killed with SIGKILL (the coordinator lives): the run goes back in the
  // queue and resumes from its checkpoint within the same campaign
  const std::string c = tmp("campaign_worker_kill");
  fs::remove_all(c);
  fs::create_directories(c);
  const pid_t coordinator_c = start(run_args(study, c), c + "/out.txt");
  REQUIRE(wait_for_checkpoint_in(c));
  const std::vector<pid_t> workers = checkpointed_workers(c + "/work");
  REQUIRE(!workers.empty());
  kill(workers.front(), SIGKILL);
  CHECK(wait_exit(coordinator_c) == 0);
  const std::string db_c = c + "/campaign.db";
  CHECK(count(db_c, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
  CHECK(count(db_c, "SELECT COUNT(*) FROM runs WHERE attempts = 2 AND resumed_from_step > 0") == 1);
  CHECK_THAT(read(c + "/out.txt"), Catch::Matchers::Contains("was killed by signal 9"));
  same_metrics(db_a, db_c);

  // the bed's worker killed with SIGKILL while it builds: not the bed's fault, so it is
  // built again in the same campaign, and its runs neither fail nor wait for a rerun
  const std::string d = fresh_dir("campaign_bed_kill");
  const pid_t coordinator_d = start(run_args(study, d), d + "/out.txt");
  std::vector<std::pair<pid_t, std::string>> builders;
  for (int i = 0; i < 3000 && builders.empty(); ++i) {
    builders = worker_processes(d + "/work", "bed");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  REQUIRE(builders.size() == 1);
  kill(builders.front().first, SIGKILL);
  REQUIRE_FALSE(any_bed_cached(d + "/work"));  // the kill landed inside the build
  CHECK(wait_exit(coordinator_d) == 0);
  const std::string db_d = d + "/campaign.db";
  CHECK(count(db_d, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
  CHECK(count(db_d, "SELECT COUNT(*) FROM beds") == 1);
  CHECK_THAT(read(d + "/out.txt"), Catch::Matchers::Contains("the build was killed by signal 9; building it again"));
  same_metrics(db_a, db_d);
}

TEST_CASE("Ctrl-C stops a campaign cleanly: its runs are recorded as interrupted and resume", "[campaign][run]") {
  const std::string study = tmp("tiny_run_sigint.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string c = tmp("campaign_c");
  fs::remove_all(c);
  fs::create_directories(c);
  const pid_t coordinator = start(run_args(study, c), c + "/out1.txt");
  REQUIRE(wait_for_checkpoint_in(c));
  kill(coordinator, SIGINT);
  CHECK(wait_exit(coordinator) == 130);
  const std::string db = c + "/campaign.db";
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'interrupted' AND error LIKE 'stopped by a signal%'") >= 1);
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'running'") == 0);
  CHECK_THAT(read(c + "/out1.txt"), Catch::Matchers::Contains("interrupted"));
  REQUIRE(wait_exit(start(run_args(study, c), c + "/out2.txt")) == 0);
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
}

TEST_CASE("two campaign runs on one database at once: the second refuses and no run executes twice",
          "[campaign][run]") {
  const std::string study = tmp("tiny_run_twice.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string d = fresh_dir("campaign_twice");
  const pid_t first = start(run_args(study, d), d + "/first.txt");
  REQUIRE(wait_for_checkpoint_in(d));  // the first is mid-run
  struct Second {
    std::string db, work, refusal;
  };
  // the same database and work folder; the same database, its own work folder; its own database, the same work folder
  for (const Second& s : {Second{d + "/campaign.db", d + "/work", "is using the database"},
                          Second{d + "/campaign.db", d + "/work2", "is using the database"},
                          Second{d + "/other.db", d + "/work", "is using the work folder"}}) {
    INFO(s.db << " " << s.work);
    const std::string log = d + "/second.txt";
    const pid_t second = start({CAMPAIGN_EXE, "run", study, "-j", "2", "-t", "1", "--db", s.db, "--work-dir", s.work,
                                "--quiet-progress"}, log);
    CHECK(wait_exit(second) == 1);
    CHECK_THAT(read(log), Catch::Matchers::Contains("another `campaign run` (host") &&
                              Catch::Matchers::Contains(s.refusal));
  }
  CHECK(wait_exit(first) == 0);
  CHECK(count(d + "/campaign.db", "SELECT COUNT(*) FROM runs WHERE status = 'done' AND attempts = 1") == 3);
  const auto starts = worker_starts(d + "/work");
  CHECK(starts.size() == 3);
  for (const auto& [id, n] : starts) {
    INFO("run " << id);
    CHECK(n == 1);
  }
}

TEST_CASE("a database another campaign run is still creating is named as in use, not called damaged",
          "[campaign][run]") {
  // two coordinators started at once on a new database (scripts/chaos.py race): the first holds
  // the lock and its database is an empty file until the schema is committed; the second said
  // "an empty file, not a database (truncated? remove it ...)" and exited 2
  const std::string study = tmp("tiny_run_creating.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string d = fresh_dir("campaign_creating");
  std::ofstream(d + "/campaign.db").close();
  {
    const campaign::CoordinatorLock first(d + "/campaign.db", d + "/work");
    CHECK(wait_exit(start(run_args(study, d), d + "/second.txt")) == 1);
    const std::string said = read(d + "/second.txt");
    CHECK_THAT(said, Catch::Matchers::Contains("another `campaign run` (host") &&
                         Catch::Matchers::Contains("is using the database"));
    CHECK_THAT(said, !Catch::Matchers::Contains("empty file"));
  }
  // nobody holds it: the empty file is refused as what it is, and nothing is made
  CHECK(wait_exit(start(run_args(study, d), d + "/alone.txt")) == 2);
  CHECK_THAT(read(d + "/alone.txt"), Catch::Matchers::Contains("an empty file"));
  CHECK(fs::file_size(d + "/campaign.db") == 0);
}

TEST_CASE("campaign run --report keeps a live report, rewritten whole while it runs and at the end",
          "[campaign][run][report]") {
  const std::string study = tmp("tiny_run_report.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string d = fresh_dir("campaign_report");
  const std::string page = d + "/live.html";
  // refused before anything runs: a report in a folder that does not exist
  std::vector<std::string> bad = run_args(study, d);
  for (const char* a : {"--report", "/nonexistent/folder/live.html"}) bad.push_back(a);
  CHECK(wait_exit(start(bad, d + "/bad.txt")) == 2);
  CHECK_THAT(read(d + "/bad.txt"), Catch::Matchers::Contains("the folder /nonexistent/folder of --out"));
  CHECK_FALSE(fs::exists(d + "/campaign.db"));

  std::vector<std::string> args = run_args(study, d);
  for (const char* a : {"--report", page.c_str(), "--report-interval", "1"}) args.push_back(a);
  const pid_t coordinator = start(args, d + "/out.txt");
  // while it runs, the page shows runs running, and is always whole when read
  bool seen_running = false;
  int status = 0;
  while (waitpid(coordinator, &status, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(page)) continue;
    const std::string text = read(page);
    CHECK(text.substr(text.size() - 8) == "</html>\n");
    seen_running = seen_running || text.find("running since") != std::string::npos;
  }
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(seen_running);
  const std::string out = read(d + "/out.txt");
  CHECK_THAT(out, Catch::Matchers::Contains("report: " + page + " (3 runs, "));
  const std::string text = read(page);
  CHECK(occurrences(text, "<tr data-key=") == 3);
  CHECK_THAT(text, Catch::Matchers::Contains("3 in all: <span class=\"st-done\">3 done</span>"));
  CHECK(occurrences(text, "data-figure=\"run-series\"") == 3);  // each run's series, from the database
}
