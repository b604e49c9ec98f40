// Resuming a wheel run from its checkpoint: stopped on request or killed between
// checkpoints, the run ends with exactly the statistics, series and snapshots of a
// run that was never interrupted. One thread, as in test_wheel_experiments.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "temp_paths.hpp"
#include "terra/checkpoint_file.hpp"
#include "terra/time_series.hpp"
#include "terra/wheel_test.hpp"
#include "wheel_fixtures.hpp"

namespace {

terra::WheelTestOutputs outputs(const std::string& name) {
  terra::WheelTestOutputs out;
  out.series = fixtures::temp_path(name + "_series.h5");
  out.snapshot_dir = fixtures::temp_path(name + "_snapshots");
  out.snapshot_interval = 0.1;
  return out;
}

const terra::WheelTestParams& params() {
  static const terra::WheelTestParams p = fixtures::drive(0.3);  // 25,000 steps, 33 per sample
  return p;
}

struct Run {
  terra::WheelTestResult result;
  terra::WheelTestOutputs out;
};

Run run(const terra::WheelTestOutputs& out) {
  static const terra::SoilBed bed = fixtures::bed();
  static const terra::WheelSpec wheel = fixtures::coarse_mer(8.155);
  return {terra::run_wheel_test(bed, wheel, params(), 1, out), out};
}

// Under a name of this test case's own: ctest runs the two resume tests side by side,
// and each would remove and rewrite the other's files while it read them.
const Run& uninterrupted() {
  const std::string test = Catch::getResultCapture().getCurrentTestName();
  static const Run r = run(outputs("straight_" + std::to_string(std::hash<std::string>{}(test))));
  return r;
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
// equal value for value, NaN where the other has NaN (slip is 0/0 while the wheel rests)
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) { return same(x, y); });
}

// Every statistic of the paper's four quantities, exactly; then the series files
// (all but the wall-clock column) and the last snapshot's positions.
void check_same_as_uninterrupted(const Run& resumed) {
  const Run& straight = uninterrupted();
  REQUIRE(straight.result.completed);
  for (const char* name : {"drawbar_pull", "torque", "sinkage", "slip"}) {
    INFO(name);
    const terra::WindowStats& a = straight.result.stats.at(name);
    const terra::WindowStats& b = resumed.result.stats.at(name);
    CHECK(b.samples == a.samples);
    CHECK(b.samples > 200);
    CHECK(same(b.mean, a.mean));
    CHECK(same(b.std_error, a.std_error));
    CHECK(same(b.stddev, a.stddev));
    CHECK(same(b.min, a.min));
    CHECK(same(b.max, a.max));
    for (auto q : {&terra::WindowStats::p05, &terra::WindowStats::p25, &terra::WindowStats::p50,
                   &terra::WindowStats::p75, &terra::WindowStats::p95})
      CHECK(same(b.*q, a.*q));
  }
  CHECK(resumed.result.worst_slip_error == straight.result.worst_slip_error);
  CHECK(resumed.result.escaped_grains == straight.result.escaped_grains);
  const terra::TimeSeries a = terra::read_time_series(*straight.out.series);
  const terra::TimeSeries b = terra::read_time_series(*resumed.out.series);
  REQUIRE(b.rows() == a.rows());
  for (const auto& column : a.columns) {
    if (column.name == "wall_per_sim_second") continue;
    INFO(column.name);
    CHECK(same(b.column(column.name), a.column(column.name)));
  }
  CHECK(b.column("drawbar_pull") == a.column("drawbar_pull"));  // no NaN there: exactly ==
  const auto last = [](const terra::WheelTestOutputs& out) {
    return dem::io::Hdf5File::open_read(*out.snapshot_dir / "snapshot_000006.h5")
        .read_matrix<double>("/particles/position")
        .data;
  };
  CHECK(last(resumed.out) == last(straight.out));
  CHECK_FALSE(std::filesystem::exists(*resumed.out.snapshot_dir / "snapshot_000007.h5"));
}

}  // namespace

TEST_CASE("a wheel run stopped on request and resumed ends exactly as an uninterrupted one",
          "[terra][checkpoint]") {
  terra::WheelTestOutputs out = outputs("stopped");
  out.checkpoint = fixtures::temp_path("stopped_checkpoint.h5");
  out.checkpoint_fingerprint = "slip 0.3 on the coarse bed";
  int samples = 0;
  out.stop_requested = [&samples] { return ++samples == 300; };
  const Run first = run(out);
  CHECK(first.result.interrupted);
  CHECK_FALSE(first.result.completed);
  CHECK(first.result.stats.empty());
  CHECK(first.result.checkpoints_written == 1);
  REQUIRE(std::filesystem::exists(*out.checkpoint));

  const Run second = run(out);
  CHECK(second.result.resumed_from_step == 300 * 33);
  CHECK_FALSE(second.result.interrupted);
  REQUIRE(second.result.completed);
  CHECK(samples > 700);  // asked at every sample of both runs
  CHECK_FALSE(std::filesystem::exists(*out.checkpoint));  // done: removed
  check_same_as_uninterrupted(second);

  SECTION("a checkpoint is refused by another run") {
    out.stop_requested = [] { return true; };
    REQUIRE(run(out).result.interrupted);
    out.checkpoint_fingerprint = "slip 0.4 on the coarse bed";
    CHECK_THROWS_AS(run(out), terra::CheckpointError);
  }
}

TEST_CASE("a wheel run killed between checkpoints resumes from the last one, mid-sample",
          "[terra][checkpoint]") {
  terra::WheelTestOutputs out = outputs("killed");
  out.checkpoint = fixtures::temp_path("killed_checkpoint.h5");
  out.checkpoint_fingerprint = "slip 0.3 on the coarse bed";
  out.checkpoint_every_steps = 4000;  // at 4000, 8000, 12000: none ends a sample of 33 steps
  out.checkpoint_interval_wall = 1e9;
  int samples = 0;
  out.stop_requested = [&samples]() -> bool {
    if (++samples == 400) throw std::runtime_error("killed");  // at step 13,200, unwinding
    return false;
  };
  CHECK_THROWS_WITH(run(out), "killed");
  REQUIRE(std::filesystem::exists(*out.checkpoint));

  out.stop_requested = nullptr;
  const Run resumed = run(out);
  CHECK(resumed.result.resumed_from_step == 12000);
  REQUIRE(resumed.result.completed);
  CHECK(resumed.result.checkpoints_written == 3);  // 16000, 20000, 24000
  check_same_as_uninterrupted(resumed);
}
