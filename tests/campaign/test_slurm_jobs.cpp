// What `--executor slurm` would submit, without a scheduler: the job scripts, arrays
// split at MaxArraySize, afterok dependencies on bed jobs, quoting, the default time
// limit; SLURM's outputs parsed; and the error paths a fake sbatch on PATH can show
// (sbatch missing, sbatch refusing a partition: its own message). The real scheduler
// is label `slurm` (tests/slurm/).
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "run/slurm_client.hpp"
#include "run/slurm_jobs.hpp"
#include "store/campaign_store.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

// Seven slips on one bed, and one run on a bed of its own.
const char* kStudy = R"(study: slurm_plan
scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 3}
  bed: {width: 0.2 m, length: 0.3 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, rest: 0.1 s, ramp: 0.05 s, hold: 0.2 s, window: 0.1 s, dt: 6e-5 s}
matrix:
  product: {drive.slip: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}
)";

// Restores PATH when it leaves scope.
struct PathGuard {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  ~PathGuard() { setenv("PATH", saved.c_str(), 1); }
};

void write_tool(const fs::path& dir, const std::string& name, const std::string& body) {
  const fs::path p = dir / name;
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  chmod(p.c_str(), 0755);
}

}  // namespace

TEST_CASE("slurm jobs: one bed job, arrays split at MaxArraySize waiting on it, every path quoted", "[campaign][slurm_jobs]") {
  const std::string file = test_cli::write_file("slurm_plan.yaml", kStudy);
  const campaign::Study study = campaign::load_study(file, std::nullopt);
  REQUIRE(study.runs.size() == 7);
  std::vector<size_t> all(7);
  for (size_t i = 0; i < 7; ++i) all[i] = i;
  const fs::path work = tmp("work with 'spaces'");
  const campaign::WorkPlan plan = campaign::plan_work(study, all, work / "beds");
  campaign::SlurmSettings s;
  s.threads = 2;
  s.work_dir = work;
  s.executable = "/opt/my bin/campaign";
  s.partition = "short";
  s.max_parallel = 2;
  s.extra_args = {"--exclusive", "--constraint=a b"};
  const auto jobs = campaign::slurm_jobs(study, plan, s, campaign::CostModel{}, 3, 120, "stamp");
  REQUIRE(jobs.size() == 4);  // the bed, then 3 + 3 + 1 tasks
  CHECK(jobs[0].kind == campaign::SlurmJobSpec::Kind::kBed);
  for (size_t k = 1; k < 4; ++k) {
    CHECK(jobs[k].after == 0);
    CHECK(jobs[k].runs.size() == (k < 3 ? 3u : 1u));
  }
  const std::string line = campaign::sbatch_command_line(jobs[1], "4711");
  CHECK_THAT(line, Contains(" --dependency=afterok:4711 ") && Contains("--array=0-2%2") &&
                       Contains("--cpus-per-task=2") && Contains("--partition=short") && Contains("--exclusive") &&
                       Contains("'--constraint=a b'") && Contains("--signal=B:TERM@300") &&
                       Contains("'--chdir=" + work.string().substr(0, 10)));
  // the script's paths survive spaces and quotes
  CHECK_THAT(jobs[1].script_text, Contains("work='" + tmp("work with '\\''spaces'\\''") + "'") &&
                                      Contains("'/opt/my bin/campaign' worker run") &&
                                      Contains("export OMP_NUM_THREADS=2") && Contains(study.runs[0].id));
  CHECK_THAT(jobs[0].script_text, Contains("exec '/opt/my bin/campaign' worker bed"));
  // a bed build cannot checkpoint: no early signal to cut it short, and no margin for one
  CHECK_THAT(campaign::sbatch_command_line(jobs[0], ""), !Contains("--signal"));
  CHECK_THAT(jobs[0].time_rule, !Contains("signal margin"));
  CHECK(jobs[0].time == "15");  // the floor: no bed in the database to estimate from
  CHECK_THAT(jobs[1].time_rule, Contains("+ 300 s signal margin"));
  CHECK(jobs[1].time == "20");
}

TEST_CASE("slurm: the default time limit and SLURM's outputs", "[campaign][slurm_jobs]") {
  // max(15 min, 2 x estimate) + margin, whole minutes, at most the partition's limit
  CHECK(campaign::default_time_minutes(60, 300, std::nullopt) == 20);
  CHECK(campaign::default_time_minutes(3600, 300, std::nullopt) == 125);
  CHECK(campaign::default_time_minutes(3600, 300, 60) == 60);
  CHECK(campaign::parse_slurm_minutes("UNLIMITED") == std::nullopt);
  CHECK(campaign::parse_slurm_minutes("30") == 30);
  CHECK(campaign::parse_slurm_minutes("1:30:00") == 90);
  CHECK(campaign::parse_slurm_minutes("2-00:00:00") == 2880);
  CHECK(campaign::parse_slurm_minutes("2-6") == 2 * 1440 + 360);
  const auto q = campaign::parse_squeue("12_0|RUNNING|None|ws.a.smoke.runs.1\n12_1|PENDING|Dependency|ws.a.smoke.runs.1\n");
  REQUIRE(q.size() == 2);
  CHECK(q.at("12_1").state == "PENDING");
  CHECK(q.at("12_1").name == "ws.a.smoke.runs.1");
  const auto ended = campaign::parse_scontrol_jobs(
      "JobId=13 ArrayJobId=12 ArrayTaskId=1 JobName=x JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15\n"
      "JobId=11 JobName=bed JobState=FAILED Reason=NonZeroExitCode ExitCode=1:0\n");
  REQUIRE(ended.size() == 2);
  CHECK(ended[0].id == "12_1");
  CHECK(ended[0].state == "TIMEOUT");
  CHECK(ended[1].id == "11");
  CHECK(ended[1].exit_code == "1:0");
  CHECK(campaign::array_of("12_3") == "12");
  CHECK(campaign::shell_quote("it's") == "'it'\\''s'");
}

TEST_CASE("the SLURM executor without SLURM, or with sbatch refusing: the reason, nothing recorded as submitted",
          "[campaign][slurm_jobs]") {
  const std::string file = test_cli::write_file("slurm_fake.yaml", kStudy);
  const std::string dir = tmp("slurm_fake");
  fs::remove_all(dir);
  fs::create_directories(dir + "/bin");
  PathGuard guard;
  setenv("PATH", (dir + "/bin").c_str(), 1);  // no sbatch at all
  auto r = test_cli::run({"run", file, "--executor", "slurm", "--db", dir + "/c.db", "--work-dir", dir + "/work"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("needs SLURM's `sbatch` on PATH"));

  // a cluster whose sbatch refuses the partition: its own words reach the user
  write_tool(dir + "/bin", "sbatch", "echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1");
  write_tool(dir + "/bin", "squeue", "exit 0");
  write_tool(dir + "/bin", "scancel", "exit 0");
  write_tool(dir + "/bin", "scontrol",
             "case \"$*\" in *config*) echo 'MaxArraySize            = 1001';; "
             "*partition*) echo 'PartitionName=nope Default=YES MaxTime=UNLIMITED';; esac");
  setenv("PATH", (dir + "/bin:" + guard.saved).c_str(), 1);
  r = test_cli::run({"run", file, "--executor", "slurm", "--partition", "nope", "--db", dir + "/c.db", "--work-dir",
                     dir + "/work", "--quiet-progress"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("sbatch failed (exit 1): sbatch: error: invalid partition specified: nope"));
  campaign::SqliteDb db = campaign::SqliteDb::open(dir + "/c.db", campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare("SELECT COUNT(*) FROM runs WHERE status = 'pending'");
  REQUIRE(q.step());
  CHECK(q.column_int64(0) == 7);
}
