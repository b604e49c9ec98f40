// `campaign plot` on a small database of known rows: every figure is a valid PNG and
// SVG drawn by gnuplot, series samples are stored from a work folder's series file,
// and a figure of a study without its data names the runs it lacks. Needs gnuplot
// (scripts/install-deps.sh installs gnuplot-nox).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/exit_codes.hpp"
#include "cli_runner.hpp"
#include "known_runs.hpp"
#include "store/campaign_store.hpp"
#include "store/series_samples.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The PNG signature, then the IHDR chunk: width and height big-endian at bytes 16 and 20.
void check_png(const fs::path& file) {
  INFO(file);
  const std::string png = read(file);
  REQUIRE(png.size() > 33);
  CHECK(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(png.substr(12, 4) == "IHDR");
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  CHECK(be32(16) >= 400);
  CHECK(be32(20) >= 300);
}

void check_svg(const fs::path& file) {
  INFO(file);
  const std::string svg = read(file);
  CHECK_THAT(svg, Contains("<?xml"));
  CHECK_THAT(svg, Contains("<svg"));
  CHECK_THAT(svg, Contains("</svg>"));
}

// 2 amplitudes x 2 wavenumbers x 2 slips, and the flat control of each slip
const char* kRough = R"(study: plot_rough
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
  drive: {slip: 0.3, hold: 3 s}
matrix:
  - product: {bed.amplitude: [5 mm, 10 mm], bed.wavenumber: [32.2, 64.4], drive.slip: [0.05, 0.3]}
  - rows: [{drive.slip: 0.05}, {drive.slip: 0.3}]
)";
const char* kSweep = R"(study: plot_sweep
scene:
  experiment: slip_drive
  wheel: {type: ding}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
matrix:
  product: {drive.slip: [0.05, 0.3, 0.55]}
)";
const char* kDigging = R"(study: plot_digging
scene:
  experiment: digging
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
)";

// The three studies in one database, every run done; series for all but `without_series`.
std::string known_database(const std::string& name, const std::string& without_series = "") {
  const std::string db = tmp(name + ".db");
  fs::remove(db);
  campaign::CampaignStore store = campaign::CampaignStore::open(db);
  int k = 0;
  for (const char* text : {kRough, kSweep, kDigging}) {
    const std::string file = test_cli::write_file(name + "_" + std::to_string(k++) + ".yaml", text);
    const campaign::Study study = campaign::load_study(file);
    store.register_study(study);
    for (const campaign::StudyRun& r : study.runs) {
      const double a = r.scene.bed.profile.amplitude, slip = r.scene.drive.slip;
      store.record_outcome(r.id, known_runs::outcome(20 * slip - 2 + 300 * a, 4 * slip + 100 * a * (slip < 0.1 ? 1 : -1)), 1);
      if (r.id == without_series) continue;
      campaign::Transaction t(store.db());  // one commit, not one per row
      campaign::store_series_samples(store.db(), r.id,
                                     campaign::downsample(known_runs::synthetic_series(a, r.scene.bed.profile.wavenumber)));
      t.commit();
    }
  }
  return db;
}

}  // namespace

TEST_CASE("series samples: means of consecutive rows, at most the cap", "[plot][store]") {
  const terra::TimeSeries s = known_runs::synthetic_series(0.01, 32.2);
  const campaign::SeriesSamples d = campaign::downsample(s, 1000);
  REQUIRE(d.rows.size() == 1000);  // 3000 rows in threes
  CHECK(d.source_rows.front() == 3);
  CHECK(d.rows[0][0] == Approx(0.001));           // time: mean of 0, 0.001 and 0.002
  CHECK(d.rows[10][6] == Approx(0.3));            // slip
  const campaign::SeriesSamples odd = campaign::downsample(s, 7);  // 7 rows of 429, the last of 426
  CHECK(odd.rows.size() == 7);
  CHECK(odd.source_rows.back() == 3000 - 6 * 429);
}

TEST_CASE("campaign plot draws every figure a study's data supports, as PNG and SVG", "[plot]") {
  const std::string db = known_database("plot_all");
  const std::string rough = tmp("plot_all_0.yaml");
  const fs::path out = tmp("plot_all_rough");
  fs::remove_all(out);
  const test_cli::Result r = test_cli::run({"plot", rough, "--db", db, "--out", out.string()});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  for (const char* figure : {"percent-change-drawbar-pull", "percent-change-torque", "spread-drawbar-pull",
                             "spread-torque", "profile-period", "wheel-path", "slip-curve"}) {
    INFO(figure);
    CHECK_THAT(r.out, Contains(std::string("drew ") + figure));
    check_png(out / (std::string(figure) + ".png"));
    check_svg(out / (std::string(figure) + ".svg"));
    CHECK(fs::file_size(out / (std::string(figure) + ".gp")) > 0);  // kept for editing
  }
  CHECK_THAT(r.out, Contains("skipped digging: the study has no digging runs"));
  // the flat controls are the paper's flat MER runs: its published means are drawn beside them
  CHECK_THAT(read(out / "slip-curve.gp"), Contains("Smith & Peng 2013"));
  CHECK_THAT(read(out / "slip-curve-paper.dat"), Contains("0.3 8.56 3.45"));
  // the map's cells are the percent_change view's: slip 0.05, A 5 mm: dp 0.5 vs flat -1 -> +150 %
  CHECK_THAT(read(out / "percent-change-drawbar-pull.dat"), Contains("0 0 32.2 5 150 "));

  for (const auto& [study, figure] : {std::pair{"plot_all_1.yaml", "slip-curve"}, {"plot_all_2.yaml", "digging"}}) {
    const fs::path dir = tmp(std::string("plot_all_") + figure);
    const test_cli::Result one = test_cli::run({"plot", tmp(study), "--figure", figure, "--db", db, "--out", dir.string()});
    INFO(one.out << one.err);
    REQUIRE(one.code == 0);
    check_png(dir / (std::string(figure) + ".png"));
    check_svg(dir / (std::string(figure) + ".svg"));
  }
}

TEST_CASE("campaign plot stores missing series samples from the work folder's series file", "[plot][store]") {
  const campaign::Study study = campaign::load_study(test_cli::write_file("plot_fill_0.yaml", kRough));
  const std::string id = study.runs.front().id;
  const std::string db = known_database("plot_fill", id);
  const fs::path work = tmp("plot_fill_work");
  fs::remove_all(work);
  fs::create_directories(work / "runs" / id);
  {
    const terra::TimeSeries s = known_runs::synthetic_series(0.005, 32.2);
    std::vector<terra::SeriesColumn> columns = s.columns;
    terra::TimeSeriesWriter w(work / "runs" / id / "series.h5", columns);
    for (std::size_t k = 0; k < s.rows(); ++k) {
      std::vector<double> row;
      for (const auto& c : s.values) row.push_back(c[k]);
      w.append(row);
    }
  }
  const fs::path out = tmp("plot_fill_out");
  const test_cli::Result r = test_cli::run({"plot", tmp("plot_fill_0.yaml"), "--figure", "profile-period", "--db", db,
                                            "--out", out.string(), "--work-dir", work.string(), "--run", id});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("stored the series samples of 1 run(s)"));
  const test_cli::Result n =
      test_cli::run({"query", "--db", db, "--csv", "SELECT COUNT(*) FROM series_samples WHERE run_id = '" + id + "'"});
  CHECK(n.out == "COUNT(*)\n1000\n");
  check_png(out / "profile-period.png");
}

TEST_CASE("campaign plot names the runs a figure lacks and draws nothing", "[plot]") {
  const std::string db = tmp("plot_missing.db");
  fs::remove(db);
  const std::string rough = test_cli::write_file("plot_missing.yaml", kRough);
  const campaign::Study study = campaign::load_study(rough);
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    store.register_study(study);
  }
  const fs::path out = tmp("plot_missing_out");
  fs::remove_all(out);
  const test_cli::Result r =
      test_cli::run({"plot", rough, "--figure", "percent-change-torque", "--db", db, "--out", out.string()});
  CHECK(r.code == campaign::kExitMissingResults);
  CHECK_THAT(r.err, Contains("10 run(s) of plot_rough preset base are not done"));
  CHECK_THAT(r.err, Contains(study.runs.front().id));
  CHECK_FALSE(fs::exists(out / "percent-change-torque.png"));

  const test_cli::Result all = test_cli::run({"plot", rough, "--db", db, "--out", out.string()});
  CHECK(all.code == campaign::kExitMissingResults);
  CHECK_THAT(all.out, Contains("skipped wheel-path"));
  CHECK_THAT(all.err, Contains("no figure of plot_rough preset base has its data"));

  const test_cli::Result digging = test_cli::run({"plot", rough, "--figure", "digging", "--db", db});
  CHECK(digging.code == campaign::kExitMissingResults);
  CHECK_THAT(digging.err, Contains("digging does not apply"));
}

TEST_CASE("campaign plot: --list, an unknown figure, and a gnuplot that fails name what is wrong", "[plot]") {
  const test_cli::Result list = test_cli::run({"plot", "--list"});
  CHECK(list.code == 0);
  CHECK_THAT(list.out, Contains("percent-change-drawbar-pull"));
  CHECK_THAT(list.out, Contains("accuracy-cost"));
  const test_cli::Result unknown = test_cli::run({"plot", "x", "--figure", "nope"});
  CHECK(unknown.code == 2);
  CHECK_THAT(unknown.err, Contains("no figure 'nope'"));

  const std::string db = known_database("plot_fail");
  const fs::path out = tmp("plot_fail_out");
  const test_cli::Result failing = test_cli::run({"plot", tmp("plot_fail_0.yaml"), "--figure", "spread-torque", "--db",
                                                  db, "--out", out.string(), "--gnuplot", "false"});
  CHECK(failing.code == 2);
  CHECK_THAT(failing.err, Contains("gnuplot failed (exit 1) on " + (out / "spread-torque.gp").string()));
  const test_cli::Result absent = test_cli::run({"plot", tmp("plot_fail_0.yaml"), "--figure", "spread-torque", "--db",
                                                 db, "--out", out.string(), "--gnuplot", "/nonexistent/gnuplot"});
  CHECK(absent.code == 2);
  CHECK_THAT(absent.err, Contains("could not run /nonexistent/gnuplot"));
}

TEST_CASE("export and plot accuracy-cost: cost and means per level against the finest", "[plot][export]") {
  using Cli = test_cli::Result;
  using test_cli::run;
  const std::string study_file = tmp("ladder.yaml");
  // the ladder, and its finest level again on a two-resolution bed
  std::string ladder = known_runs::kLadderStudy;
  const std::string levels = "{bed.grain_scale: 4}]";
  ladder.replace(ladder.find(levels), levels.size(), "{bed.grain_scale: 4}, {bed.grain_scale: 1, bed.fine_layer: 20 mm}]");
  std::ofstream(study_file) << ladder;
  const std::string db = tmp("ladder.db");
  std::filesystem::remove(db);
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    const campaign::Study study = campaign::load_study(study_file);
    REQUIRE(study.runs.size() == 4);
    store.register_study(study);
    const double pulls[] = {10.0, 12.0, 13.0, 10.5}, errors[] = {0.5, 0.3, 0.4, 0.2};
    const int soil[] = {80000, 10000, 1250, 30000};
    for (int k = 0; k < 4; ++k) {
      campaign::RunOutcome o = known_runs::outcome(pulls[k], 2.0 + k);
      o.metrics["drawbar_pull"]["std_error"] = errors[k];
      o.simulated_time = 1.0;
      o.soil_particles = soil[k];
      o.cpu_seconds = 3600.0 / (k + 1);  // 1, 0.5, 0.333 core-hours
      store.record_outcome(study.runs[static_cast<size_t>(k)].id, o, 1);
    }
  }
  const Cli csv = run({"export", study_file, "--table", "accuracy-cost", "--format", "csv", "--db", db});
  REQUIRE(csv.code == 0);
  INFO(csv.out);
  // cheapest first; the differences from the finest (scale 1): 13 - 10 and 12 - 10
  const auto coarse = csv.out.find("\"flat, slip 0.30\",4,"),
             middle = csv.out.find("\"flat, slip 0.30\",2,"), finest = csv.out.find("\"flat, slip 0.30\",1,");
  REQUIRE(coarse != std::string::npos);
  REQUIRE(middle != std::string::npos);
  REQUIRE(finest != std::string::npos);
  CHECK(coarse < middle);
  CHECK(middle < finest);
  // soil, wheel, steps (1 s at 0.45 T_R of 16 mm grains), wall, cpu (3600/3 s), means, Δ pull 3, Δ torque 2
  CHECK_THAT(csv.out, Contains(",1250,0,8359,1,1200,13,0.4,4,0.1,0.01,0.001,3,2,0,"));
  CHECK_THAT(csv.out, Contains(",80000,0,33438,1,3600,10,0.5,2,0.1,0.01,0.001,0,0,0,"));
  const Cli md = run({"export", study_file, "--table", "accuracy-cost", "--db", db});
  REQUIRE(md.code == 0);
  CHECK_THAT(md.out, Contains("3.00 ± 0.64"));   // hypot(0.4, 0.5)
  CHECK_THAT(md.out, Contains("2.00 ± 0.58"));   // hypot(0.3, 0.5)
  CHECK_THAT(md.out, Contains("0.333"));         // core-hours of the coarsest
  CHECK_THAT(md.out, Contains("finest"));

  // the figure draws the same rows: core-hours and differences, one block per scene
  const fs::path out = tmp("ladder_plot");
  fs::remove_all(out);
  const Cli plot = run({"plot", study_file, "--db", db, "--out", out.string()});
  INFO(plot.out << plot.err);
  REQUIRE(plot.code == 0);
  CHECK_THAT(plot.out, Contains("drew accuracy-cost"));
  CHECK_THAT(plot.out, Contains("skipped slip-curve"));
  check_png(out / "accuracy-cost.png");
  check_svg(out / "accuracy-cost.svg");
  const std::string data = read(out / "accuracy-cost.dat");
  CHECK_THAT(data, Contains("# flat, slip 0.30"));
  CHECK_THAT(data, Contains("0.333333333 3 0.640312424 2 0.141421356 0 1.41421356 4 0.08 0 1\n"));
  CHECK_THAT(data, Contains("1 0 0 0 0 0 0 1 0.08 0 1\n"));  // the finest (one resolution)
  // the two-resolution bed: a block of its own, drawn as a point, not on the ladder's line
  CHECK_THAT(data, Contains("# flat, slip 0.30, two-resolution beds\n0.25 0.5 0.538516481 3 0.141421356 0 1.41421356 1 "
                            "0.08 0.02 2\n"));
  const std::string script = read(out / "accuracy-cost.gp");
  CHECK_THAT(script, Contains("index 1 using 1:2:3 with yerrorbars"));
  CHECK_THAT(script, Contains("index 0 using 1:2:3 with yerrorlines"));
}
