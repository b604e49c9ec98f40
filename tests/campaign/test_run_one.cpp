// campaign run-one: scene-file errors name file, line and key; a tiny scene runs
// end to end, its bed is built once and then read from the cache.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "terra/time_series.hpp"

using Catch::Matchers::Contains;

namespace {

using test_cli::run;
using test_cli::write_file;
using Run = test_cli::Result;

// A shrunk slip drive: coarse grains, a low-resolution wheel, fractions of a second.
const char* kTinyScene = R"(experiment: slip_drive
wheel: {type: mer, member_scale: 3}
bed: {width: 0.2, length: 0.3, depth: 0.035, min_diameter: 0.008, max_diameter: 0.016, block_side: 0.05}
drive: {forward_speed: 0.05, slip: 0.3, rest: 0.1, ramp: 0.05, hold: 0.25, window: 0.2, dt: 6.0e-5}
)";

}  // namespace

TEST_CASE("a scene file with an unknown key is refused with its file, line and key",
          "[campaign][run-one]") {
  const std::string path = write_file("bad_key.yaml", R"(experiment: slip_drive
wheel: {type: mer}
bed: {width: 0.2, length: 0.3, depth: 0.035}
drive:
  forward_speed: 0.05
  slipp: 0.3
  hold: 1
)");
  const Run r = run({"run-one", path});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("bad_key.yaml:6:") && Contains("slipp"));
}

TEST_CASE("a scene file missing a required key or with a bad value says which", "[campaign][run-one]") {
  const std::string missing = write_file("no_wheel.yaml", R"(experiment: slip_drive
bed: {width: 0.2, length: 0.3, depth: 0.035}
drive: {forward_speed: 0.05, slip: 0.3}
)");
  const Run a = run({"run-one", missing});
  CHECK(a.code == 2);
  CHECK_THAT(a.err, Contains("no_wheel.yaml:1:") && Contains("wheel"));
  const std::string negative = write_file("negative_hold.yaml", R"(experiment: slip_drive
wheel: {type: mer}
drive: {slip: 0.3, hold: -1}
)");
  const Run c = run({"run-one", negative});
  CHECK(c.code == 2);
  CHECK_THAT(c.err, Contains("negative_hold.yaml:3:") && Contains("hold") && Contains("positive"));
  const std::string bad = write_file("bad_wheel.yaml", R"(experiment: slip_drive
wheel: {type: tank}
bed: {width: 0.2, length: 0.3, depth: 0.035}
drive: {forward_speed: 0.05, slip: 0.3, hold: 1}
)");
  const Run b = run({"run-one", bad});
  CHECK(b.code == 2);
  CHECK_THAT(b.err, Contains("bad_wheel.yaml:2:") && Contains("unknown wheel 'tank'"));
}

TEST_CASE("a tiny scene runs end to end, its bed built once and then cached", "[campaign][run-one]") {
  const std::string dir = std::string(WHEELSOIL_TEST_TMP) + "/run_one";
  std::filesystem::remove_all(dir);
  const std::string scene = write_file("tiny_slip.yaml", kTinyScene);
  const std::vector<std::string> args = {"run-one", scene, "-j", "1", "--out", dir + "/runs",
                                         "--bed-cache", dir + "/beds"};
  const Run first = run(args);
  INFO(first.out << first.err);
  CHECK((first.code == 0 || first.code == 4));  // 4: ran, but the slip was not held
  CHECK_THAT(first.out, Contains("building") && Contains("drawbar_pull") && Contains("torque") &&
                            Contains("sinkage") && Contains("tracking:"));
  CHECK(std::filesystem::exists(dir + "/runs/tiny_slip/series.h5"));
  int beds = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/beds")) beds += e.path().extension() == ".h5";
  CHECK(beds == 1);
  const Run second = run(args);
  CHECK_THAT(second.out, Contains("from the cache"));
  CHECK(second.code == first.code);
}

TEST_CASE("run-one --energy prints the energy ledger at the end and puts its terms in the series",
          "[campaign][run-one][energy]") {
  const std::string dir = std::string(WHEELSOIL_TEST_TMP) + "/run_one_energy";
  std::filesystem::remove_all(dir);
  const std::string scene = write_file("tiny_energy.yaml", kTinyScene);
  const Run r = run({"run-one", scene, "-j", "1", "--out", dir + "/runs", "--bed-cache", dir + "/beds", "--energy"});
  INFO(r.out << r.err);
  CHECK((r.code == 0 || r.code == 4));
  const std::size_t ledger = r.out.find("energy ledger at t = ");
  REQUIRE(ledger != std::string::npos);
  CHECK(ledger > r.out.find("tracking:"));  // at the end
  const std::string tail = r.out.substr(ledger);
  CHECK_THAT(tail, Contains("kinetic_translation") && Contains("work_bodies") && Contains("sliding") &&
                       Contains("rolling") && Contains("residual"));
  const terra::TimeSeries series = terra::read_time_series(dir + "/runs/tiny_energy/series.h5");
  CHECK(series.column("energy_residual").size() == series.column("time").size());
  CHECK(series.column("energy_work_bodies").back() != 0.0);
  // the same scene asking for it in its outputs
  std::string with_outputs = std::string(kTinyScene) + "outputs: {energy: true}\n";
  const std::string asked = write_file("tiny_energy_outputs.yaml", with_outputs);
  const Run s = run({"run-one", asked, "-j", "1", "--out", dir + "/runs", "--bed-cache", dir + "/beds"});
  CHECK_THAT(s.out, Contains("energy ledger at t = "));
  // the run id is the same with or without the ledger: it is not physics
  const Run plain = run({"run-one", write_file("tiny_plain.yaml", kTinyScene), "-j", "1", "--out", dir + "/runs",
                         "--bed-cache", dir + "/beds"});
  const auto run_id = [](const std::string& out) { return out.substr(out.find("run "), 21); };
  CHECK(run_id(s.out) == run_id(plain.out));
  CHECK_THAT(plain.out, !Contains("energy ledger"));
}
