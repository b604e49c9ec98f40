// The campaign database: the percent-change arithmetic of `campaign export` on
// known rows, other exports, and `campaign query` refusing to write.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "store/campaign_store.hpp"

using Catch::Matchers::Contains;

namespace {

std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

using Cli = test_cli::Result;
using test_cli::run;

campaign::RunOutcome outcome(double dp, double dp_se, double torque, double torque_se) {
  campaign::RunOutcome o;
  o.status = campaign::RunStatus::kDone;
  o.simulated_time = 1.0;
  o.wall_seconds = 2.0;
  o.metrics["drawbar_pull"] = {{"mean", dp}, {"std_error", dp_se}, {"min", dp - 3}, {"p25", dp - 1},
                               {"p50", dp},  {"p75", dp + 1},      {"max", dp + 4}};
  o.metrics["torque"] = {{"mean", torque}, {"std_error", torque_se}, {"min", 1}, {"p25", 1.5},
                         {"p50", 2},       {"p75", 2.5},             {"max", 3}};
  o.metrics["sinkage"] = {{"mean", 0.01}, {"std_error", 0.001}};
  return o;
}

// flat, and two rough profiles at one slip
const char* kStudy = R"(study: known_rows
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
  drive: {slip: 0.3, hold: 3 s}
matrix:
  - product: {bed.amplitude: [5 mm, 10 mm]}
    set: {bed.wavenumber: 32.2 rad/m}
  - rows: [{drive.slip: 0.3}]
)";

}  // namespace

TEST_CASE("export percent-change: 100 (rough - flat) / |flat| with the propagated error", "[store][export]") {
  const std::string study_file = tmp("known_rows.yaml");
  std::ofstream(study_file) << kStudy;
  const std::string db = tmp("known_rows.db");
  std::filesystem::remove(db);
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    const campaign::Study study = campaign::load_study(study_file);
    REQUIRE(study.runs.size() == 3);
    store.register_study(study);
    store.record_outcome(study.runs[0].id, outcome(12.0, 0.3, 2.1, 0.1), 1);  // A = 5 mm
    store.record_outcome(study.runs[1].id, outcome(7.0, 0.2, 3.0, 0.05), 1);  // A = 10 mm
    store.record_outcome(study.runs[2].id, outcome(10.0, 0.5, 2.0, 0.1), 1);  // flat
  }
  // 5 mm: (12 - 10)/10 = +20 %, error 100 sqrt(0.3^2 + 1.2^2 0.5^2)/10 = 6.708 %
  //       torque (2.1 - 2)/2 = +5 %, error 100 sqrt(0.1^2 + 1.05^2 0.1^2)/2 = 7.25 %: within 2 errors
  // 10 mm: (7 - 10)/10 = -30 %, error 100 sqrt(0.2^2 + 0.7^2 0.5^2)/10 = 4.031 %
  const Cli csv = run({"export", study_file, "--table", "percent-change", "--format", "csv", "--db", db});
  REQUIRE(csv.code == 0);
  CHECK_THAT(csv.out, Contains("0.300,drawbar_pull,5,20±6.71"));
  CHECK_THAT(csv.out, Contains("0.300,drawbar_pull,10,-30±4.03"));
  CHECK_THAT(csv.out, Contains("0.300,torque,5,5±7.25"));
  CHECK_THAT(csv.out, Contains("0.300,torque,10,50±7.91"));
  const Cli md = run({"export", study_file, "--table", "percent-change", "--db", db});
  REQUIRE(md.code == 0);
  CHECK_THAT(md.out, Contains("+20.0 ± 6.7  "));
  CHECK_THAT(md.out, Contains("+5.0 ± 7.3 ~"));  // not distinguishable from zero
  CHECK_THAT(md.out, Contains("32.2 \"cycles/m\" (32.2 rad/m)"));
  CHECK(md.err.empty());  // every run is done

  const Cli spread = run({"export", study_file, "--table", "spread", "--format", "csv", "--db", db});
  REQUIRE(spread.code == 0);
  CHECK_THAT(spread.out, Contains("0.300,drawbar_pull,5,32.2,9.000,11.000,12.000,13.000,16.000"));

  // the view is one SELECT away for sqlite3 users too
  const Cli q = run({"query", "--db", db, "--csv",
                     "SELECT amplitude, ROUND(drawbar_pull_pct, 6) FROM percent_change ORDER BY amplitude"});
  REQUIRE(q.code == 0);
  CHECK(q.out == "amplitude,\"ROUND(drawbar_pull_pct, 6)\"\n0.005,20.0\n0.01,-30.0\n");
}

TEST_CASE("campaign query opens the database read-only", "[store][query]") {
  const std::string db = tmp("readonly.db");
  std::filesystem::remove(db);
  const std::string study_file = tmp("readonly.yaml");
  std::ofstream(study_file) << kStudy;
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    store.register_study(campaign::load_study(study_file));
  }
  for (const std::string sql : {"DELETE FROM runs", "UPDATE runs SET status = 'done'",
                                "CREATE TABLE x(a)", "DROP VIEW percent_change"}) {
    INFO(sql);
    const Cli r = run({"query", "--db", db, sql});
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("refused") && Contains(sql));
  }
  const Cli count = run({"query", "--db", db, "--csv", "SELECT COUNT(*) AS n, MIN(status) AS s FROM runs"});
  CHECK(count.out == "n,s\n3,pending\n");
  // a missing run is named, not drawn as an empty table
  const Cli e = run({"export", study_file, "--table", "percent-change", "--db", db});
  CHECK_THAT(e.err, Contains("3 run(s) of known_rows preset base are not done"));
}

TEST_CASE("schema 5 migrates a shipped database: rows and views kept, 'queued' and job ids recorded",
          "[campaign][store]") {
  // a copy of a schema-4 database (tests/data/README.md): never written to itself
  const std::string db = tmp("migrate_v4.db");
  std::filesystem::remove(db);
  std::filesystem::copy_file(std::string(WHEELSOIL_SOURCE_DIR) + "/tests/data/campaign_schema4.db", db);
  const auto scalar = [](campaign::SqliteDb& d, const std::string& sql) {
    campaign::Statement q = d.prepare(sql);
    REQUIRE(q.step());
    return q.column_text(0);
  };
  std::string before_runs, before_results, before_metrics, version;
  {
    campaign::SqliteDb d = campaign::SqliteDb::open(db);
    version = scalar(d, "PRAGMA user_version");
    before_runs = scalar(d, "SELECT group_concat(id || status || attempts || COALESCE(cpu_seconds, ''), ',') FROM runs");
    before_results = scalar(d, "SELECT group_concat(run_id || COALESCE(drawbar_pull, '') || COALESCE(cpu_seconds, ''), ',') FROM run_results");
    before_metrics = scalar(d, "SELECT COUNT(*) || ' ' || SUM(value) FROM metrics");
  }
  REQUIRE(version == "4");
  campaign::CampaignStore store = campaign::CampaignStore::open(db);
  campaign::SqliteDb& d = store.db();
  CHECK(scalar(d, "PRAGMA user_version") == "5");
  CHECK(scalar(d, "SELECT group_concat(id || status || attempts || COALESCE(cpu_seconds, ''), ',') FROM runs") == before_runs);
  CHECK(scalar(d, "SELECT group_concat(run_id || COALESCE(drawbar_pull, '') || COALESCE(cpu_seconds, ''), ',') FROM run_results") ==
        before_results);
  CHECK(scalar(d, "SELECT COUNT(*) || ' ' || SUM(value) FROM metrics") == before_metrics);
  CHECK(scalar(d, "SELECT COUNT(*) FROM percent_change") != "0");
  CHECK(scalar(d, "SELECT COUNT(*) FROM runs WHERE attempts > 0 AND executor = 'local'") ==
        scalar(d, "SELECT COUNT(*) FROM runs WHERE attempts > 0"));
  campaign::Statement fk = d.prepare("PRAGMA foreign_key_check");
  CHECK_FALSE(fk.step());
  const std::string id = scalar(d, "SELECT id FROM runs LIMIT 1");
  store.mark_started(id, campaign::RunStatus::kQueued, 2, "slurm", "4711_3");
  CHECK(scalar(d, "SELECT status || ' ' || executor || ' ' || job_id FROM runs WHERE id = '" + id + "'") ==
        "queued slurm 4711_3");
  // the foreign keys still hold against the rebuilt table
  CHECK_THROWS_WITH(d.exec("INSERT INTO metrics(run_id, quantity, statistic, value) VALUES('nope', 'x', 'mean', 1)"),
                    Contains("FOREIGN KEY"));
}

TEST_CASE("status and plan read a shipped schema-4 database as it is: no job ids, nothing migrated",
          "[campaign][store]") {
  const std::string db = tmp("shipped_v4.db");
  std::filesystem::remove(db);
  std::filesystem::copy_file(std::string(WHEELSOIL_SOURCE_DIR) + "/tests/data/campaign_schema4.db", db);
  const std::string study = std::string(WHEELSOIL_SOURCE_DIR) + "/studies/rough_terrain.yaml";
  const Cli status = run({"status", study, "--db", db});
  INFO(status.out << status.err);
  CHECK(status.code == 0);
  CHECK_THAT(status.out, Contains("study rough_terrain preset default: 63 runs: 63 done"));
  const Cli plan = run({"plan", study, "--preset", "paper", "--db", db});
  INFO(plan.out << plan.err);
  CHECK(plan.code == 0);
  CHECK_THAT(plan.out, Contains("estimated cost of the runs left") && Contains("done runs in " + db));
  campaign::SqliteDb d = campaign::SqliteDb::open(db, campaign::OpenMode::ReadOnly);
  CHECK(campaign::schema_version(d) == 4);
}
