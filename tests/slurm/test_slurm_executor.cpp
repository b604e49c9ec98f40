// `campaign run --executor slurm` against the real local scheduler (scripts/local-slurm.sh):
// the smoke study gives the local pool's run ids and metrics bit for bit, through
// --detach, status and a following `campaign run`, with a second coordinator refused and
// no run executed twice; a task cancelled mid-run, and one signalled ahead of its time
// limit, checkpoint and resume; a failed bed job fails its runs; `campaign cancel`
// cancels only its own study's jobs.
#include <algorithm>
#include <signal.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "campaign_process.hpp"
#include "run/subprocess.hpp"

using Catch::Matchers::Contains;
using namespace campaign_process;

namespace {

// The local scheduler must be up: these tests do not fake it.
void require_scheduler() {
  const campaign::ProgramResult r = campaign::run_program({"sinfo", "--noheader", "--format=%T"});
  INFO("sinfo: " << r.out << r.err);
  if (r.exit_code != 0 || r.out.find("idle") == std::string::npos && r.out.find("mix") == std::string::npos &&
                              r.out.find("alloc") == std::string::npos)
    FAIL("no SLURM node answers: start one with scripts/local-slurm.sh start (and export SLURM_CONF as it says)");
}

std::vector<std::string> slurm_run(const std::string& study, const std::string& d, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {CAMPAIGN_EXE, "run", study, "--executor", "slurm", "-t", "1", "--db",
                                d + "/campaign.db", "--work-dir", d + "/work", "--quiet-progress", "--poll-interval",
                                "1"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// What squeue shows of this user's jobs: "<id> <name>" lines.
std::string queue_names() {
  return campaign::run_program({"squeue", "--me", "--noheader", "--array", "--format=%i %j %T"}).out;
}

// One slip drive on a coarse bed; `hold` seconds of it (about 3 s of work per
// simulated second on one thread here).
// The window is the last second of the hold, or the whole of a shorter one (it must lie within it).
std::string study_file(const std::string& name, double hold, double slip, double bed_width = 0.2) {
  const std::string path = tmp(name + ".yaml");
  std::ofstream(path) << "study: " << name << R"(
scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 3}
  bed: {width: )" << bed_width
                      << R"( m, length: 0.3 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, rest: 0.1 s, ramp: 0.05 s, hold: )"
                      << hold << R"( s, window: )" << std::min(hold, 1.0) << R"( s, dt: 6e-5 s,
          slip_tolerance: 0.3, speed_tolerance: 0.3}  # the machinery is tested here, not the physics
matrix:
  product: {drive.slip: [)" << slip << R"(]}
)";
  return path;
}

// Cancels this user's jobs whose names start with `prefix` (what a failed earlier run of a test left).
void cancel_leftovers(const std::string& prefix) {
  std::istringstream lines(queue_names());
  std::vector<std::string> ids = {"scancel"};
  for (std::string id, name, state; lines >> id >> name >> state;)
    if (name.rfind(prefix, 0) == 0) ids.push_back(id.substr(0, id.find('_')));
  if (ids.size() > 1) campaign::run_program(ids);
}

int max_array_size() {
  const std::string config = campaign::run_program({"scontrol", "show", "config"}).out;
  std::smatch m;
  REQUIRE(std::regex_search(config, m, std::regex(R"(MaxArraySize\s*=\s*(\d+))")));
  return std::stoi(m[1]);
}

}  // namespace

TEST_CASE("the smoke study through SLURM: the local pool's run ids and metrics bit for bit, detached or not",
          "[slurm]") {
  require_scheduler();
  const std::string study = std::string(WHEELSOIL_SOURCE_DIR) + "/studies/smooth_slip_sweep.yaml";
  const std::string d = fresh_dir("slurm_smoke");
  const std::string db = d + "/campaign.db";
  // the local pool: one thread per run and per bed build, as the SLURM tasks get
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "run", study, "--preset", "smoke", "-j", "2", "-t", "1", "--db",
                           d + "/local.db", "--work-dir", d + "/local", "--quiet-progress"},
                          d + "/local.txt")) == 0);

  // submitted and left: every run queued under a job id; --report written once, after submitting
  const std::string page = d + "/live.html";
  REQUIRE(wait_exit(start(slurm_run(study, d, {"--preset", "smoke", "--detach", "--report", page}),
                          d + "/detach.txt")) == 0);
  INFO(read(d + "/detach.txt"));
  CHECK_THAT(read(d + "/detach.txt"), Contains("submitted bed job") && Contains("submitted array"));
  CHECK(occurrences(read(d + "/detach.txt"), "report: " + page + " (7 runs, ") == 1);
  CHECK_THAT(read(page), Contains("<span class=\"st-queued\">7 queued</span>") && Contains("queued as job "));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'queued' AND executor = 'slurm' AND job_id LIKE '%\\_%' "
                  "ESCAPE '\\'") == 7);
  const int arrays = static_cast<int>(std::ceil(7.0 / max_array_size()));
  CHECK(count(db, "SELECT COUNT(*) FROM scheduler_jobs WHERE kind = 'runs'") == arrays);
  CHECK(count(db, "SELECT COUNT(*) FROM scheduler_jobs WHERE kind = 'bed'") == 1);

  // the same command again submits nothing: the runs are with the scheduler already
  REQUIRE(wait_exit(start(slurm_run(study, d, {"--preset", "smoke", "--detach"}), d + "/again.txt")) == 0);
  CHECK_THAT(read(d + "/again.txt"), Contains("0 to run, 7 already with the scheduler"));
  CHECK_THAT(read(d + "/again.txt"), !Contains("submitted"));
  CHECK(count(db, "SELECT COUNT(*) FROM scheduler_jobs") == arrays + 1);

  // the local pool on the same database leaves them to their jobs
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "run", study, "--preset", "smoke", "-j", "2", "-t", "1", "--db", db,
                           "--work-dir", d + "/work", "--quiet-progress"}, d + "/local_same.txt")) == 0);
  CHECK_THAT(read(d + "/local_same.txt"), Contains("7 run(s) are queued or running as SLURM jobs: left to them"));
  CHECK_THAT(read(d + "/local_same.txt"), !Contains("started"));

  // status looks at the queue and records what finished
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "status", study, "--db", db, "--work-dir", d + "/work"}, d + "/status.txt")) ==
          0);
  CHECK_THAT(read(d + "/status.txt"), Contains("study smooth_slip_sweep preset smoke: 7 runs:"));

  // following (the live report rewritten from the same loop as the local pool's): a second
  // coordinator on the same database is refused meanwhile
  const pid_t follow = start(slurm_run(study, d, {"--preset", "smoke", "--report", page, "--report-interval", "1"}),
                             d + "/follow.txt");
  for (int i = 0; i < 200 && read(d + "/follow.txt").find("database") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const pid_t second = start(slurm_run(study, d, {"--preset", "smoke"}), d + "/second.txt");
  CHECK(wait_exit(second) == 1);
  CHECK_THAT(read(d + "/second.txt"), Contains("another `campaign run` (host") && Contains("is using the database"));
  REQUIRE(wait_exit_within(follow, 300) == 0);
  INFO(read(d + "/follow.txt"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'done' AND attempts = 1 AND executor = 'slurm'") == 7);
  CHECK(count(db, "SELECT COUNT(*) FROM scheduler_jobs WHERE ended_at IS NULL") == 0);
  CHECK_THAT(read(d + "/follow.txt"), Contains("report: " + page + " (7 runs, "));
  CHECK_THAT(read(page), Contains("7 in all: <span class=\"st-done\">7 done</span>") && !Contains("queued as job"));
  // each run executed once: one worker start in one task log
  const auto starts = worker_starts(d + "/work");
  CHECK(starts.size() == 7);
  for (const auto& [id, n] : starts) {
    INFO("run " << id);
    CHECK(n == 1);
    CHECK(fs::exists(d + "/work/runs/" + id + "/slurm-" + text(db, "SELECT job_id FROM runs WHERE id = '" + id + "'") +
                     ".out"));
  }
  same_metrics(d + "/local.db", db, 7);
}

TEST_CASE("a task cancelled mid-run is recorded as interrupted and resumes from its checkpoint", "[slurm]") {
  require_scheduler();
  const std::string study = study_file("slurm_cancel", 5.0, 0.2);
  const std::string d = fresh_dir("slurm_cancel");
  const std::string db = d + "/campaign.db";
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "run", study, "-j", "1", "-t", "1", "--db", d + "/local.db", "--work-dir",
                           d + "/local", "--quiet-progress"}, d + "/local.txt")) == 0);

  const pid_t first = start(slurm_run(study, d, {"--checkpoint-interval", "0.5"}), d + "/first.txt");
  REQUIRE(wait_for_checkpoint(d + "/work", 120));
  const std::string job = text(db, "SELECT job_id FROM runs");
  REQUIRE(campaign::run_program({"scancel", job}).exit_code == 0);
  CHECK(wait_exit_within(first, 120) == 1);
  INFO(read(d + "/first.txt"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'interrupted' AND error LIKE '%cancelled job " + job +
                      " (scancel)%'") == 1);
  CHECK_THAT(read(d + "/first.txt"), Contains("checkpoint kept"));

  REQUIRE(wait_exit_within(start(slurm_run(study, d), d + "/second.txt"), 180) == 0);
  INFO(read(d + "/second.txt"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'done' AND attempts = 2 AND resumed_from_step > 0") == 1);
  same_metrics(d + "/local.db", db, 1);
}

TEST_CASE("a task near its --time is signalled, checkpoints, and the next campaign run resumes it", "[slurm]") {
  require_scheduler();
  // slurmctld checks time limits every 30 s, so with --time 1 and a 59 s margin the
  // signal comes 1 to 31 s into the task: the run must outlast that. 20 s simulated is
  // about 58 s of work on one thread here (2.9 s per simulated second, 2026-12-17); a
  // much faster engine would need a longer hold
  const std::string study = study_file("slurm_time_limit", 20.0, 0.2);
  const std::string d = fresh_dir("slurm_time_limit");
  const std::string db = d + "/campaign.db";
  const pid_t first = start(slurm_run(study, d, {"--time", "1", "--signal-margin", "59"}), d + "/first.txt");
  CHECK(wait_exit_within(first, 240) == 1);
  INFO(read(d + "/first.txt"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'interrupted' AND error LIKE '%ahead of its time limit%'") ==
        1);
  CHECK(text(db, "SELECT job_id FROM runs") != "");

  REQUIRE(wait_exit_within(start(slurm_run(study, d), d + "/second.txt"), 240) == 0);
  INFO(read(d + "/second.txt"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'done' AND attempts = 2 AND resumed_from_step > 0") == 1);
}

TEST_CASE("a bed job that fails fails its runs with the bed's reason, not a hang", "[slurm]") {
  require_scheduler();
  // a bed of its own (0.21 m wide) that cannot be built: a directory is where its lock file goes
  const std::string study = study_file("slurm_bad_bed", 0.2, 0.2, 0.21);
  const std::string d = fresh_dir("slurm_bad_bed");
  const std::string db = d + "/campaign.db";
  const std::string plan_log = d + "/plan.txt";
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "plan", study, "--executor", "slurm", "--db", db, "--work-dir", d + "/work"},
                          plan_log)) == 0);
  std::smatch m;
  const std::string plan = read(plan_log);
  REQUIRE(std::regex_search(plan, m, std::regex("builds bed ([0-9a-f]+)")));
  const std::string key = m[1];
  fs::create_directories(d + "/work/beds/" + key + ".h5.lock");

  const pid_t run = start(slurm_run(study, d), d + "/run.txt");
  CHECK(wait_exit_within(run, 180) == 1);
  INFO(read(d + "/run.txt"));
  CHECK_THAT(read(d + "/run.txt"), Contains("bed " + key + ": FAILED: the bed job"));
  CHECK(count(db, "SELECT COUNT(*) FROM runs WHERE status = 'failed' AND error LIKE 'the bed job % ended FAILED%'") == 1);
  CHECK(queue_names().find("ws.slurm_bad_bed.") == std::string::npos);
}

TEST_CASE("campaign cancel cancels its own study's jobs and no other's", "[slurm]") {
  require_scheduler();
  cancel_leftovers("ws.cancel_");
  // two studies on one bed; their jobs held (--sbatch-arg=--hold), so nothing runs
  const std::string a = study_file("cancel_a", 0.2, 0.1), b = study_file("cancel_b", 0.2, 0.3);
  const std::string d = fresh_dir("slurm_cancel_own");
  const std::string db = d + "/campaign.db";
  REQUIRE(wait_exit(start(slurm_run(a, d, {"--detach", "--sbatch-arg=--hold"}), d + "/a.txt")) == 0);
  REQUIRE(wait_exit(start(slurm_run(b, d, {"--detach", "--sbatch-arg=--hold"}), d + "/b.txt")) == 0);
  CHECK_THAT(read(d + "/b.txt"), Contains("already being built by job"));
  std::string q = queue_names();
  INFO(q);
  REQUIRE(occurrences(q, "ws.cancel_a.base.runs.1") == 1);
  REQUIRE(occurrences(q, "ws.cancel_a.base.bed.") == 1);
  REQUIRE(occurrences(q, "ws.cancel_b.base.runs.1") == 1);

  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "cancel", a, "--db", db}, d + "/cancel_a.txt")) == 0);
  CHECK_THAT(read(d + "/cancel_a.txt"), Contains("left: other studies' runs wait for its bed"));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  q = queue_names();
  INFO(q);
  CHECK(occurrences(q, "ws.cancel_a.base.runs.1") == 0);
  CHECK(occurrences(q, "ws.cancel_a.base.bed.") == 1);  // study b waits for it
  CHECK(occurrences(q, "ws.cancel_b.base.runs.1") == 1);

  // status records a's run: interrupted before it started, so the next run submits it again
  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "status", a, "--db", db, "--work-dir", d + "/work"}, d + "/status_a.txt")) == 0);
  CHECK(count(db, "SELECT COUNT(*) FROM runs r JOIN study_runs m ON m.run_id = r.id WHERE m.study = 'cancel_a' AND "
                  "r.status = 'interrupted' AND r.error LIKE '%before it started%'") == 1);
  CHECK(count(db, "SELECT COUNT(*) FROM runs r JOIN study_runs m ON m.run_id = r.id WHERE m.study = 'cancel_b' AND "
                  "r.status = 'queued'") == 1);

  REQUIRE(wait_exit(start({CAMPAIGN_EXE, "cancel", b, "--db", db}, d + "/cancel_b.txt")) == 0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  CHECK(queue_names().find("ws.cancel_") == std::string::npos);
}
