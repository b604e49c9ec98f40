// `campaign run` end to end through the real executable: a tiny three-run study on
// two workers builds its one bed once; a campaign whose coordinator is killed with
// SIGKILL mid-run resumes inside the interrupted runs and ends with the metrics of
// an uninterrupted campaign, bit for bit.
#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "store/sqlite_db.hpp"

namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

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

pid_t start(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(CAMPAIGN_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> run_args(const std::string& study, const std::string& dir) {
  return {CAMPAIGN_EXE, "run", study, "-j", "2", "-t", "1", "--db", dir + "/campaign.db", "--work-dir",
          dir + "/work", "--quiet-progress", "--checkpoint-interval", "0.5"};
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// run id -> "quantity.statistic" -> value, for every stored metric except wall-clock ones
std::map<std::string, std::map<std::string, double>> metrics(const std::string& db_path) {
  campaign::SqliteDb db = campaign::SqliteDb::open(db_path, campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(
      "SELECT run_id, quantity, statistic, value FROM metrics WHERE quantity NOT LIKE '%wall%' AND value IS NOT NULL");
  std::map<std::string, std::map<std::string, double>> out;
  for (auto& row : q.rows()) out[row.column_text(0)][row.column_text(1) + "." + row.column_text(2)] = row.column_double(3);
  return out;
}

int count(const std::string& db_path, const std::string& sql) {
  campaign::SqliteDb db = campaign::SqliteDb::open(db_path, campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(sql);
  q.step();
  return static_cast<int>(q.column_int64(0));
}

// Waits (up to a minute) until some run of the campaign in dir has written a checkpoint.
// The run folder of the first run to write a checkpoint ("" after a minute without one).
std::string checkpointed_run(const std::string& dir) {
  for (int i = 0; i < 1200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(dir + "/work/runs")) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir + "/work/runs"))
      if (e.path().filename() == "checkpoint.h5") return e.path().parent_path().string();
  }
  return "";
}
bool wait_for_checkpoint(const std::string& dir) { return !checkpointed_run(dir).empty(); }

// Every metric of campaign a equals campaign b's, bit for bit.
void same_metrics(const std::string& db_a, const std::string& db_b) {
  const auto ma = metrics(db_a), mb = metrics(db_b);
  REQUIRE(ma.size() == 3);
  REQUIRE(mb.size() == 3);
  for (const auto& [id, values] : ma) {
    INFO("run " << id);
    REQUIRE(mb.count(id) == 1);
    CHECK(values.size() == mb.at(id).size());
    for (const auto& [name, v] : values) {
      INFO(name);
      CHECK(mb.at(id).at(name) == v);
    }
  }
}

// The worker processes of the campaign whose work folder is `work` (from /proc).
std::vector<pid_t> worker_pids(const std::string& work) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read(e.path() / "cmdline");
    for (char& ch : cmdline)
      if (ch == '\0') ch = ' ';
    if (cmdline.find(" worker run ") != std::string::npos && cmdline.find(work) != std::string::npos)
      out.push_back(std::stoi(name));
  }
  return out;
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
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
  REQUIRE(wait_for_checkpoint(b));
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
  // the worker of the run that has a checkpoint (another may not have one yet: under
  // load it would then rerun from the start, and the test would say nothing)
  const std::string checkpointed = checkpointed_run(c);
  REQUIRE(!checkpointed.empty());
  const std::vector<pid_t> workers = worker_pids(checkpointed);
  REQUIRE(!workers.empty());
  kill(workers.front(), SIGKILL);
  CHECK(wait_exit(coordinator_c) == 0);
  const std::string db_c = c + "/campaign.db";
  CHECK(count(db_c, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
  CHECK(count(db_c, "SELECT COUNT(*) FROM runs WHERE attempts = 2 AND resumed_from_step > 0") == 1);
  CHECK_THAT(read(c + "/out.txt"), Catch::Matchers::Contains("was killed by signal 9"));
  same_metrics(db_a, db_c);
}

TEST_CASE("Ctrl-C stops a campaign cleanly: its runs are recorded as interrupted and resume", "[campaign][run]") {
  const std::string study = tmp("tiny_run_sigint.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string c = tmp("campaign_c");
  fs::remove_all(c);
  fs::create_directories(c);
  const pid_t coordinator = start(run_args(study, c), c + "/out1.txt");
  REQUIRE(wait_for_checkpoint(c));
  kill(coordinator, SIGINT);
  CHECK(wait_exit(coordinator) == 130);
  const std::string db = c + "/campaign.db";
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'interrupted' AND error LIKE 'stopped by a signal%'") >= 1);
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'running'") == 0);
  CHECK_THAT(read(c + "/out1.txt"), Catch::Matchers::Contains("interrupted"));
  REQUIRE(wait_exit(start(run_args(study, c), c + "/out2.txt")) == 0);
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'done'") == 3);
}

TEST_CASE("campaign run --report keeps a live report, rewritten whole while it runs and at the end",
          "[campaign][run][report]") {
  const std::string study = tmp("tiny_run_report.yaml");
  std::ofstream(study) << kTinyStudy;
  const std::string d = tmp("campaign_report");
  fs::remove_all(d);
  fs::create_directories(d);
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
