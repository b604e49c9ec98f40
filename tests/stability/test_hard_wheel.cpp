// The wheel's hard cases (issue #16) on the terra tests' small bed (8-16 mm grains) and
// coarse MER wheel: dropped 5 cm at the paper's mass, driven at slip 0.9, braked into a
// skid at slip -0.5, the steepest profile at slip 0.55, a 50 kg wheel digging in, grains
// pinched between a grouser and the frozen band; a checkpoint in the middle of an
// impact; outputs on vs off (LAMMPS #1631). studies/stability.yaml runs them at the
// paper's grain size.
#include <catch2/catch.hpp>

#include <tuple>

#include "../terra/temp_paths.hpp"
#include "../terra/wheel_fixtures.hpp"
#include "hard_cases.hpp"

namespace {

// The terra tests' 8-16 mm grains in a block tall enough for an 8 cm bed (the shared
// fixture's 4 cm bed is two grains over its frozen band: a 5 cm drop there reaches the
// overlap guard, see results/stability.md).
const terra::SoilBlock& tall_block() {
  static const terra::SoilBlock b = [] {
    terra::BlockParams p = fixtures::coarse_block();
    p.height = 0.125;
    return terra::build_block(p, 2);
  }();
  return b;
}

terra::SoilBed bed(double depth, const terra::TerrainProfile& profile = {}) {
  terra::BedParams p;
  p.width = 0.2;
  p.length = 0.4;
  p.depth = depth;
  p.profile = profile;
  return terra::tile_and_carve(tall_block(), p, fixtures::coarse_block().material, 2);
}

// 0.1 s at rest, 0.05 s of ramp, 0.1 s held (its last 0.05 s the window)
terra::WheelTestParams short_run(terra::Experiment e, double slip) {
  terra::WheelTestParams p = fixtures::drive(slip);
  p.experiment = e;
  std::tie(p.rest_time, p.ramp_time, p.hold_time, p.window) = std::tuple{0.1, 0.05, 0.1, 0.05};
  p.min_periods = 0;
  return p;
}

void check(const stability::Outcome& o) {
  INFO(stability::markdown_row(o));
  CHECK(o.passed());
}

}  // namespace

TEST_CASE("a wheel dropped 5 cm onto a settled bed", "[stability][wheel]") {
  terra::WheelTestParams p = short_run(terra::Experiment::kSlipDrive, 0.2);
  p.drop_gap = 0.05;
  check(stability::wheel_case("drop 5 cm", bed(0.08), fixtures::coarse_mer(8.155), p, 2,
                              fixtures::temp_path("drop_series.h5")));
}

TEST_CASE("a wheel at slip 0.9 and a braked wheel skidding at slip -0.5", "[stability][wheel]") {
  const terra::SoilBed flat = bed(0.08);
  for (const double slip : {0.9, -0.5}) {
    const terra::WheelTestParams p = short_run(terra::Experiment::kSlipDrive, slip);
    check(stability::wheel_case("slip " + std::to_string(slip), flat, fixtures::coarse_mer(8.155), p, 2,
                                fixtures::temp_path("slip_series.h5")));
  }
}

TEST_CASE("the steepest profile (A 19.5 mm, 64.4 rad/m) at slip 0.55", "[stability][wheel]") {
  terra::WheelTestParams p = short_run(terra::Experiment::kRoughDrive, 0.55);
  check(stability::wheel_case("steepest profile", bed(0.05, {0.0195, 64.4, 0.0}), fixtures::coarse_mer(8.155), p, 2,
                              fixtures::temp_path("steep_series.h5")));
}

TEST_CASE("a 50 kg wheel digging in, and grains pinched between a grouser and the frozen band", "[stability][wheel]") {
  terra::WheelTestParams p = short_run(terra::Experiment::kDigging, 0.0);
  p.spin = 3.0;  // ten times the paper's: it digs in fast
  // Its grousers reach the frozen band, and a grain pinched there under this wheel may
  // rightly pass the overlap guard: Hertz with the paper's G = 24 MPa takes 0.5 of an
  // 8 mm grain's radius against a frozen one at about 180 N, and the wheel weighs 490 N
  // (results/stability.md). Whether one does is a matter of the last bits: it did not
  // (0.40) under the 2-thread rounding before sums followed one order, it does (0.500004,
  // t = 0.22 s) in the one trajectory now. So the guard's stop, with the ledger closed
  // until then, is as right an answer as running through; a NaN, energy out of nowhere or
  // another guard is not.
  check(stability::wheel_case("50 kg digging", bed(0.08), fixtures::coarse_mer(50.0), p, 2,
                              fixtures::temp_path("dig_series.h5"), dem::Check::kExcessiveOverlap));
  // the paper's 11 kg digging wheel on a bed one grain over its 16 mm frozen band: the
  // grousers press grains onto the band at once
  p.spin = 1.0;
  p.ramp_time = 0.1;
  p.hold_time = 0.3;
  check(stability::wheel_case("pinched against the frozen band", bed(0.03), fixtures::coarse_mer(11.0), p, 2,
                              fixtures::temp_path("pinch_series.h5")));
}

TEST_CASE("a checkpoint in the middle of an impact resumes bit for bit", "[stability][wheel][checkpoint]") {
  terra::WheelTestParams p = short_run(terra::Experiment::kSlipDrive, 0.2);
  p.drop_gap = 0.05;
  const std::filesystem::path dir = fixtures::temp_path("mid_impact");
  std::filesystem::create_directories(dir);
  check(stability::checkpoint_mid_impact(bed(0.08), fixtures::coarse_mer(8.155), p, 2, dir));
}

TEST_CASE("outputs on (series, snapshots, the ledger) or off give the same trajectory", "[stability][wheel]") {
  const terra::WheelTestParams p = short_run(terra::Experiment::kSlipDrive, 0.3);
  const std::filesystem::path dir = fixtures::temp_path("outputs");
  std::filesystem::create_directories(dir);
  check(stability::output_invariance(bed(0.08), fixtures::coarse_mer(8.155), p, 2, dir));
}
