// Tiny runs of the three experiments (PAPER.md §6) that assert what a reviewer
// would check: the controllers hold slip and speed, torque and drawbar pull rise
// with slip, a digging wheel sinks, and a rough run averages over whole periods.
// Grains are 8-16 mm and the MER wheel has a third of its member resolution, so
// each run takes a few seconds. One thread: ctest runs two test processes at once,
// and OpenMP's spinning barriers crawl when threads outnumber cores.
#include <catch2/catch.hpp>
#include <cmath>

#include "terra/soil_bed.hpp"
#include "terra/wheel.hpp"
#include "terra/wheel_test.hpp"
#include "terra/wheel_test_series.hpp"
#include "wheel_fixtures.hpp"

namespace {

using fixtures::bed;
using fixtures::coarse_mer;
using fixtures::drive;

// Digging moves grains out from under the wheel: on grains much larger than its
// 5.5 mm grousers it can as well climb them, so the digging run uses the paper's 4-8 mm.
terra::SoilBed fine_bed() {
  terra::BlockParams b;
  b.height = 0.05;
  static const terra::SoilBlock fine = terra::build_block(b, 1);
  terra::BedParams p;
  p.width = 0.2;
  p.length = 0.2;
  p.depth = 0.03;
  return terra::tile_and_carve(fine, p, b.material, 1);
}

terra::WheelTestParams dig() {
  terra::WheelTestParams p = drive(0.0);
  p.experiment = terra::Experiment::kDigging;
  p.spin = 0.6;  // rad/s, twice the paper's 0.3 so a short run digs visibly
  p.report_times = {0.15, 0.75};
  p.dt = 3e-5;
  return p;
}

}  // namespace

TEST_CASE("the series columns are where their names say", "[terra][experiment]") {
  // the series file, checkpoints and statistics are keyed by these names; code reads the
  // columns through Column, so the two must agree entry by entry
  using terra::Column;
  const std::vector<std::pair<Column, std::string>> expected = {
      {Column::kTime, "time"},       {Column::kDrawbarPull, "drawbar_pull"},
      {Column::kTorque, "torque"},   {Column::kSinkage, "sinkage"},
      {Column::kSlip, "slip"},       {Column::kX, "x"},
      {Column::kZ, "z"},             {Column::kVx, "vx"},
      {Column::kSpin, "spin"},       {Column::kContacts, "contacts"},
      {Column::kSoilKineticEnergy, "soil_kinetic_energy"}, {Column::kWallPerSimSecond, "wall_per_sim_second"}};
  REQUIRE(terra::wheel_test_columns().size() == terra::kColumnCount);
  REQUIRE(expected.size() == terra::kColumnCount);
  for (const auto& [column, name] : expected) CHECK(terra::column_name(column) == name);
}

TEST_CASE("slip drive: the controllers hold slip and speed, and torque and pull rise with slip",
          "[terra][experiment]") {
  const terra::SoilBed flat = bed();
  const terra::WheelSpec wheel = coarse_mer(8.155);
  const terra::WheelTestResult low = terra::run_wheel_test(flat, wheel, drive(0.1), 1);
  const terra::WheelTestResult high = terra::run_wheel_test(flat, wheel, drive(0.5), 1);
  INFO(low.status.message);
  REQUIRE(low.completed);
  INFO(high.status.message);
  REQUIRE(high.completed);
  INFO(low.tracking_message << " | " << high.tracking_message);
  CHECK(low.tracking_ok);
  CHECK(high.tracking_ok);
  CHECK(low.stats.at("slip").mean == Approx(0.1).margin(0.01));
  CHECK(high.stats.at("slip").mean == Approx(0.5).margin(0.01));
  // more slip: more traction (drawbar pull) and more driving torque, each by more
  // than three standard errors of the difference
  auto clearly_above = [](const terra::WindowStats& a, const terra::WindowStats& b) {
    return a.mean - b.mean > 3.0 * std::hypot(a.std_error, b.std_error);
  };
  CHECK(clearly_above(high.stats.at("torque"), low.stats.at("torque")));
  CHECK(clearly_above(high.stats.at("drawbar_pull"), low.stats.at("drawbar_pull")));
  CHECK(low.stats.at("contacts").mean > 3);
}

TEST_CASE("digging: with x locked and the wheel spinning in place, it sinks", "[terra][experiment]") {
  const terra::WheelTestResult r = terra::run_wheel_test(fine_bed(), coarse_mer(11.0), dig(), 1);
  INFO(r.status.message);
  REQUIRE(r.completed);
  INFO(r.tracking_message);
  CHECK(r.tracking_ok);
  const auto& sinkage = r.at_times.at("sinkage");
  CHECK(sinkage[1] > sinkage[0] + 1e-3);  // at least a millimetre deeper after digging
  CHECK(r.stats.at("x").min == r.stats.at("x").max);  // x locked exactly
  CHECK(r.stats.at("vx").max == 0.0);
  CHECK(r.stats.at("torque").mean > 0.0);  // it takes torque to dig
}

TEST_CASE("rough drive: a whole number of periods in the window, the profile felt",
          "[terra][experiment]") {
  // 6 mm amplitude, 25 mm period: 0.5 s per period at 0.05 m/s
  const terra::TerrainProfile profile{0.006, 2 * M_PI / 0.025, 0.0};
  terra::WheelTestParams p = drive(0.2);
  p.experiment = terra::Experiment::kRoughDrive;
  p.hold_time = 1.1;
  p.window = 1.05;  // two periods
  const terra::WheelTestResult r = terra::run_wheel_test(bed(profile), coarse_mer(8.155), p, 1);
  INFO(r.status.message);
  REQUIRE(r.completed);
  CHECK((r.window_end - r.window_start) == Approx(1.0).epsilon(1e-9));  // exactly 2 periods
  CHECK(r.stats.at("sinkage").stddev > 0.0);
  CHECK(r.stats.at("z").max - r.stats.at("z").min > 1e-3);  // it rides the bumps
}
