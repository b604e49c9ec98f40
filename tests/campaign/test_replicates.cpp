// Replicates (issue #15): `replicates: N` runs each point on N beds of different seeds;
// replicate 0 is exactly the run a study without the key makes (the committed database's
// ids, bed keys and key texts stay what they are); the tables combine a point's beds with
// the estimator of report/replicates.hpp, checked against values computed by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "cli_runner.hpp"
#include "known_runs.hpp"
#include "report/accuracy_cost.hpp"
#include "report/paper_tables.hpp"
#include "report/replicates.hpp"
#include "store/campaign_store.hpp"
#include "study/replicates.hpp"
#include "study/study.hpp"

using Catch::Matchers::Contains;
using campaign::load_study;
using campaign::MeanWithError;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

// Two slips of one rough profile and their flat controls: 4 points.
const char* kTwoProfiles = R"(study: reps
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m, wavenumber: 32.2 rad/m}
  drive: {hold: 3 s}
matrix:
  product: {bed.amplitude: [0, 6.5 mm], drive.slip: [0.05, 0.3]}
)";

// A study file of this test case's own: ctest runs test cases side by side, and one
// writing another's file between its writes and reads made this file's tests flaky.
std::string with(const std::string& text, const std::string& extra) {
  const std::string test = Catch::getResultCapture().getCurrentTestName();
  const std::string folder = "reps_" + std::to_string(std::hash<std::string>{}(test));
  fs::create_directories(tmp(folder));
  return test_cli::write_file(folder + "/reps.yaml", text + extra);
}

}  // namespace

TEST_CASE("combined mean and standard error of replicates, by hand", "[replicates]") {
  using campaign::summarize_replicates;
  SECTION("one run: its own batch-means error, as without replicates") {
    const std::vector<MeanWithError> one{{5.0, 0.3}};
    const auto s = summarize_replicates(one);
    CHECK(s.combined.mean == 5.0);
    CHECK(s.combined.std_error == 0.3);
    CHECK(std::isnan(s.between_sd));
    CHECK(s.within_se == Approx(0.3));
  }
  SECTION("beds spread more than one run's noise: the between-bed variance decides") {
    // means 1, 2, 3, 4: mean 2.5, s^2 = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3; w^2 = 0.25
    const std::vector<MeanWithError> runs{{1, 0.5}, {2, 0.5}, {3, 0.5}, {4, 0.5}};
    const auto s = summarize_replicates(runs);
    CHECK(s.combined.mean == Approx(2.5));
    CHECK(s.between_sd == Approx(std::sqrt(5.0 / 3.0)));
    CHECK(s.within_se == Approx(0.5));
    CHECK(s.combined.std_error == Approx(std::sqrt(5.0 / 3.0 / 4.0)));  // 0.6455
  }
  SECTION("beds agree better than one run's noise: the within-run variance is the floor") {
    // s^2 = (0 + 0.01 + 0.01 + 0) / 3 = 0.00667 < w^2 = 0.25: SE = sqrt(0.25 / 4) = 0.25
    const std::vector<MeanWithError> runs{{10.0, 0.5}, {10.1, 0.5}, {9.9, 0.5}, {10.0, 0.5}};
    const auto s = summarize_replicates(runs);
    CHECK(s.combined.mean == Approx(10.0));
    CHECK(s.between_sd == Approx(std::sqrt(0.02 / 3)));
    CHECK(s.combined.std_error == Approx(0.25));
  }
  SECTION("unequal errors: w^2 is their mean square") {
    // means 2, 4: s^2 = 2; w^2 = (0.09 + 0.16) / 2 = 0.125; SE = sqrt(2 / 2) = 1
    const std::vector<MeanWithError> runs{{2, 0.3}, {4, 0.4}};
    const auto s = summarize_replicates(runs);
    CHECK(s.combined.mean == Approx(3.0));
    CHECK(s.within_se == Approx(std::sqrt(0.125)));
    CHECK(s.combined.std_error == Approx(1.0));
    // with w^2 above s^2: means 2, 2.2 (s^2 = 0.02), errors 0.3, 0.4: SE = sqrt(0.125 / 2)
    const std::vector<MeanWithError> close{{2, 0.3}, {2.2, 0.4}};
    CHECK(summarize_replicates(close).combined.std_error == Approx(0.25));
  }
  SECTION("a run without an error: the between-bed spread alone") {
    const std::vector<MeanWithError> runs{{2, NAN}, {4, 0.4}};
    CHECK(summarize_replicates(runs).combined.std_error == Approx(1.0));
  }
}

TEST_CASE("replicate seeds: replicate 0 is the point's, the others distinct and pinned", "[replicates][study]") {
  using campaign::replicate_seed;
  CHECK(replicate_seed(1, 0) == 1);
  CHECK(replicate_seed(7, 0) == 7);
  std::set<std::uint64_t> seeds{1};
  for (int k = 1; k <= campaign::kMaxReplicates; ++k) {
    const std::uint64_t s = replicate_seed(1, k);
    CHECK(s < (1ULL << 53));
    seeds.insert(s);
  }
  CHECK(seeds.size() == campaign::kMaxReplicates + 1);
  CHECK(replicate_seed(2, 1) != replicate_seed(1, 1));
  // splitmix64's published first output from state 0 is 0xe220a8397b1dcdaf (Vigna's
  // reference implementation); the derivation is in every replicate's id, so it is pinned
  CHECK(replicate_seed(0, 1) == (0xe220a8397b1dcdafULL & ((1ULL << 53) - 1)));
  CHECK(replicate_seed(1, 1) == 0xa2dec89025cc1ULL);
}

TEST_CASE("replicates: N expands every point onto N beds, replicate 0 unchanged", "[replicates][study]") {
  const campaign::Study plain = load_study(with(kTwoProfiles, ""));
  REQUIRE(plain.runs.size() == 4);
  CHECK(plain.replicates == 1);
  CHECK(load_study(with(kTwoProfiles, "replicates: 1\n")).runs.size() == 4);
  const campaign::Study three = load_study(with(kTwoProfiles, "replicates: 3\n"));
  CHECK(three.replicates == 3);
  REQUIRE(three.runs.size() == 12);
  std::set<std::string> ids, beds;
  for (std::size_t i = 0; i < three.runs.size(); ++i) {
    const campaign::StudyRun& r = three.runs[i];
    const campaign::StudyRun& point = plain.runs[i % 4];
    CHECK(r.replicate == static_cast<int>(i / 4));  // every point once, then every point again
    ids.insert(r.id);
    beds.insert(r.bed_key);
    if (r.replicate == 0) {
      CHECK(r.id == point.id);
      CHECK(r.bed_key == point.bed_key);
      CHECK(r.label == point.label);
      CHECK(campaign::run_key_text(r.scene) == campaign::run_key_text(point.scene));
      continue;
    }
    CHECK(r.scene.block.seed == campaign::replicate_seed(1, r.replicate));
    CHECK(r.id != point.id);
    CHECK(r.bed_key != point.bed_key);
    CHECK(r.label == point.label + " replicate=" + std::to_string(r.replicate));
    CHECK_THAT(campaign::run_key_text(r.scene),
               Contains("bed.seed=" + std::to_string(campaign::replicate_seed(1, r.replicate))));
    // everything else is the point's
    CHECK(r.scene.bed.profile.amplitude == point.scene.bed.profile.amplitude);
    CHECK(r.scene.drive.slip == point.scene.drive.slip);
    // the worker's resolved scene file gives the same id
    const std::string resolved = test_cli::write_file("rep_resolved.yaml", campaign::resolved_scene_yaml(r.scene));
    CHECK(campaign::run_id(campaign::load_scene_file(resolved)) == r.id);
  }
  CHECK(ids.size() == 12);
  // 2 beds (flat, rough; each shared by its 2 slips) per replicate
  CHECK(beds.size() == 6);
  CHECK(campaign::study_beds(three).size() == 6);

  SECTION("a preset's replicates win over the file's; absent, the file's apply") {
    const std::string text = std::string(kTwoProfiles) +
                             "replicates: 2\npresets: {single: {replicates: 1}, many: {replicates: 4, drive: {hold: 2 s}}, "
                             "plain: {}}\n";
    const std::string file = with(text, "");
    CHECK(load_study(file, std::string("single")).runs.size() == 4);
    CHECK(load_study(file, std::string("plain")).runs.size() == 8);
    const campaign::Study many = load_study(file, std::string("many"));
    CHECK(many.runs.size() == 16);
    CHECK(many.runs.back().scene.drive.hold_time == 2.0);
  }
  SECTION("a study of one run and a seed set by the matrix") {
    const std::string one = "scene:\n  experiment: rough_drive\n  wheel: {type: mer}\n"
                            "  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m, seed: 5}\n"
                            "  drive: {slip: 0.3, hold: 3 s}\nreplicates: 2\n";
    const campaign::Study s = load_study(test_cli::write_file("reps_one.yaml", one));
    REQUIRE(s.runs.size() == 2);
    CHECK(s.runs[0].scene.block.seed == 5);
    CHECK(s.runs[1].scene.block.seed == campaign::replicate_seed(5, 1));
  }
}

TEST_CASE("a bad replicates value names the file, line and key", "[replicates][study][errors]") {
  struct Bad {
    std::string extra, where, key;
  };
  const std::vector<Bad> cases = {
      {"replicates: 0\n", ":9:13:", "key 'replicates'"},
      {"replicates: 65\n", ":9:13:", "from 1 to 64"},
      {"replicates: 2.5\n", ":9:13:", "got '2.5'"},
      {"replicates: four\n", ":9:13:", "got 'four'"},
      {"replicates: [2]\n", ":9:", "got a list or map"},
      {"presets: {p: {replicates: -1}}\n", ":9:27:", "key 'presets.p.replicates'"},
  };
  for (const Bad& b : cases) {
    INFO(b.extra);
    try {
      (void)load_study(with(kTwoProfiles, b.extra));
      FAIL("accepted");
    } catch (const campaign::YamlError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK_THAT(what, Contains("reps.yaml") && Contains(b.where) && Contains(b.key));
    }
  }
  // not a scene value: a scene is one run
  CHECK_THROWS_WITH(load_study(with(kTwoProfiles, "presets: {p: {bed: {replicates: 2}}}\n")),
                    Contains("'bed.replicates' is not a scene value"));
}

TEST_CASE("the shipped studies plan exactly the committed database's runs", "[replicates][study]") {
  // every (study, preset) of results/campaign.db, planned from its shipped file now:
  // the same run ids, positions, bed keys and key texts (so with replicates absent
  // nothing stored is orphaned or renamed, and its metrics stand; labels are not
  // identity: the digging run's stored "" predates "(the study's one run)")
  const std::string db_file = tmp("committed_ids.db");
  fs::remove(db_file);
  fs::copy_file(std::string(WHEELSOIL_SOURCE_DIR) + "/results/campaign.db", db_file);
  campaign::SqliteDb db = campaign::SqliteDb::open(db_file, campaign::OpenMode::ReadOnly);
  campaign::Statement studies = db.prepare(
      "SELECT DISTINCT s.name, s.file, m.preset FROM studies s JOIN study_runs m ON m.study = s.name ORDER BY 1, 3");
  int checked = 0;
  for (campaign::Statement& row : studies.rows()) {
    const std::string name = row.column_text(0), preset = row.column_text(2);
    INFO(name << " preset " << preset);
    // "base": the file's own scene, no preset (a study without default_preset)
    const campaign::Study study = load_study(std::string(WHEELSOIL_SOURCE_DIR) + "/" + row.column_text(1),
                                             preset == "base" ? std::nullopt : std::optional<std::string>(preset));
    CHECK(study.name == name);
    CHECK(study.preset == preset);
    using Stored = std::tuple<std::string, std::string, std::string>;  // bed key, key text, position
    std::map<std::string, Stored> stored;
    campaign::Statement runs = db.prepare(
        "SELECT m.run_id, r.bed_key, r.key_text, m.position FROM study_runs m JOIN runs r ON r.id = m.run_id "
        "WHERE m.study = ? AND m.preset = ?");
    runs.bind(1, name).bind(2, preset);
    for (campaign::Statement& r : runs.rows())
      stored[r.column_text(0)] = {r.column_text(1), r.column_text(2), r.column_text(3)};
    REQUIRE(study.runs.size() == stored.size());
    for (std::size_t i = 0; i < study.runs.size(); ++i) {
      const campaign::StudyRun& r = study.runs[i];
      const auto it = stored.find(r.id);
      REQUIRE(it != stored.end());
      CHECK(std::get<0>(it->second) == r.bed_key);
      CHECK(std::get<1>(it->second) == campaign::run_key_text(r.scene));
      CHECK(std::get<2>(it->second) == std::to_string(i));
      ++checked;
    }
  }
  campaign::Statement all = db.prepare("SELECT COUNT(*) FROM study_runs");
  REQUIRE(all.step());
  CHECK(checked == all.column_int64(0));
  // the paper's studies and the ladder run one bed per point
  for (const char* file : {"rough_terrain.yaml", "smooth_slip_sweep.yaml", "wheel_digging.yaml", "accuracy_cost.yaml"})
    CHECK(load_study(std::string(WHEELSOIL_SOURCE_DIR) + "/studies/" + file).replicates == 1);
}

TEST_CASE("on the committed database the tables read as before: one run per point", "[replicates][export]") {
  const std::string db_file = tmp("committed_tables.db");
  fs::remove(db_file);
  fs::copy_file(std::string(WHEELSOIL_SOURCE_DIR) + "/results/campaign.db", db_file);
  campaign::SqliteDb db = campaign::SqliteDb::open(db_file, campaign::OpenMode::ReadOnly);
  // percent change: the grid, computed on points, equals view percent_change run by run
  const campaign::PercentChangeGrid grid = campaign::percent_change_grid(db, "rough_terrain", "default");
  campaign::Statement view = db.prepare(
      "SELECT slip, amplitude, wavenumber, drawbar_pull_pct, drawbar_pull_pct_se, torque_pct, torque_pct_se "
      "FROM percent_change WHERE study = 'rough_terrain' AND preset = 'default'");
  int cells = 0;
  for (campaign::Statement& row : view.rows()) {
    const auto& c = grid.by_slip.at(row.column_double(0)).at({row.column_double(1), row.column_double(2)});
    CHECK(c.drawbar_pull == Approx(row.column_double(3)).epsilon(1e-12));
    CHECK(c.drawbar_pull_se == Approx(row.column_double(4)).epsilon(1e-12));
    CHECK(c.torque == Approx(row.column_double(5)).epsilon(1e-12));
    CHECK(c.torque_se == Approx(row.column_double(6)).epsilon(1e-12));
    ++cells;
  }
  CHECK(cells == 60);
  // slip curve and accuracy-cost: each row one run, its own mean and batch-means error
  for (const campaign::SlipCurveRow& r : campaign::slip_curve_rows(db, "smooth_slip_sweep", "default")) {
    REQUIRE(r.run_ids.size() == 1);
    campaign::Statement q = db.prepare("SELECT drawbar_pull, drawbar_pull_se, torque_se FROM run_results WHERE run_id = ?");
    q.bind(1, r.run_ids[0]);
    REQUIRE(q.step());
    CHECK(r.drawbar_pull.mean == q.column_double(0));
    CHECK(r.drawbar_pull.std_error == q.column_double(1));
    CHECK(r.torque.std_error == q.column_double(2));
  }
  const auto ladder = campaign::accuracy_cost_rows(db, "accuracy_cost", "default");
  CHECK(ladder.size() == 22);
  for (const auto& r : ladder) CHECK(r.run_ids == std::vector<std::string>{r.run_id});
}

TEST_CASE("tables and export combine a point's replicates", "[replicates][export]") {
  const std::string file = with(kTwoProfiles, "replicates: 3\n");
  const std::string db = tmp("replicates.db");
  fs::remove(db);
  const campaign::Study study = load_study(file);
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    store.register_study(study);
    // replicate k adds 2k - 2 N of pull (-2, 0, +2: s = 2), and 0.1 (k - 1) N m of torque
    // (s = 0.1 < its 0.1 N m batch-means error); flat: 10 N, 2 N m; rough: 12 N, 2.5 N m
    for (const campaign::StudyRun& r : study.runs) {
      const bool rough = r.scene.bed.profile.amplitude > 0;
      const double k = r.replicate;
      store.record_outcome(r.id, known_runs::outcome((rough ? 12 : 10) + 2 * k - 2, (rough ? 2.5 : 2.0) + 0.1 * (k - 1)), 1);
    }
  }
  campaign::SqliteDb d = campaign::SqliteDb::open(db, campaign::OpenMode::ReadOnly);
  const auto points = campaign::point_results(d, "reps", "base");
  REQUIRE(points.size() == 4);
  for (const auto& p : points) {
    CHECK(p.run_ids.size() == 3);
    const bool rough = p.amplitude > 0;
    CHECK(p.drawbar_pull.combined.mean == Approx(rough ? 12 : 10));
    CHECK(p.drawbar_pull.between_sd == Approx(2));
    CHECK(p.drawbar_pull.within_se == Approx(0.5));
    CHECK(p.drawbar_pull.combined.std_error == Approx(2 / std::sqrt(3.0)));  // sqrt(max(4, 0.25) / 3)
    CHECK(p.torque.combined.mean == Approx(rough ? 2.5 : 2.0));
    CHECK(p.torque.combined.std_error == Approx(0.1 / std::sqrt(3.0)));  // s = w = 0.1
    CHECK(p.label.find("replicate") == std::string::npos);  // replicate 0's label
  }
  // percent change of the combined means: 100 (12 - 10) / 10 = 20 %, SE from both points'
  const campaign::PercentChangeGrid grid = campaign::percent_change_grid(d, "reps", "base");
  const auto& cell = grid.by_slip.at(0.05).at({6.5e-3, 32.2});
  const double se = 2 / std::sqrt(3.0);
  CHECK(cell.drawbar_pull == Approx(20));
  CHECK(cell.drawbar_pull_se == Approx(100 * std::sqrt(se * se + 1.2 * 1.2 * se * se) / 10));
  CHECK(cell.torque == Approx(25));
  // the slip curve: one row per flat point
  const auto curve = campaign::slip_curve_rows(d, "reps", "base");
  REQUIRE(curve.size() == 2);
  CHECK(curve[0].drawbar_pull.mean == Approx(10));
  CHECK(curve[0].drawbar_pull.std_error == Approx(se));
  CHECK_THAT(campaign::slip_curve_table(curve).rows[0].back(), Contains(" +2"));

  using test_cli::run;
  const test_cli::Result csv = run({"export", file, "--table", "replicates", "--format", "csv", "--db", db});
  REQUIRE(csv.code == 0);
  INFO(csv.out);
  CHECK_THAT(csv.out, Contains("point,beds,drawbar pull (N),drawbar pull s,drawbar pull w,drawbar pull s/w"));
  CHECK_THAT(csv.out, Contains("bed.amplitude=0 drive.slip=0.05,3,10±1.155,2,0.5,4,"));
  const test_cli::Result pc = run({"export", file, "--table", "percent-change", "--db", db});
  REQUIRE(pc.code == 0);
  CHECK_THAT(pc.out, Contains("+20.0 ± 18.0"));
}

TEST_CASE("plan shows each run's replicate and what the replicates cost", "[replicates][plan]") {
  const std::string file = with(kTwoProfiles, "replicates: 3\n");
  const test_cli::Result r = test_cli::run({"plan", file, "--db", tmp("no_such.db"), "--work-dir", tmp("plan_work")});
  REQUIRE(r.code == 0);
  INFO(r.out);
  CHECK_THAT(r.out, Contains(" rep "));
  CHECK_THAT(r.out, Contains("replicate=2"));
  CHECK_THAT(r.out, Contains("replicates: 3 beds of different seeds per point (4 points); replicates 1-2: 8 runs"));
  CHECK_THAT(r.out, Contains("12 runs (0 done, 12 to run); 6 beds"));
  // no replicates: the table as it was
  const test_cli::Result one = test_cli::run({"plan", with(kTwoProfiles, ""), "--db", tmp("no_such.db")});
  CHECK_THAT(one.out, !Contains(" rep ") && !Contains("replicates:"));
}
