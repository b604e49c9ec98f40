// The paper's definitions (PAPER.md §5, eqs. 7-8) against values worked by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "terra/measurements.hpp"
#include "terra/wheel_test.hpp"

TEST_CASE("sinkage is measured against the original profile and goes negative over crests",
          "[terra][measure]") {
  const terra::TerrainProfile flat;
  // centre 0.12 m above a flat surface, r = 0.125 m: 5 mm into the soil
  CHECK(terra::sinkage(flat, 0.3, 0.12, 0.125) == Approx(0.005));
  // A = 19.5 mm, omega_p = 32.2 rad/m; at x = pi/(2 omega_p) the profile is at its crest
  const terra::TerrainProfile rough{0.0195, 32.2, 0.0};
  const double crest = M_PI / (2 * 32.2);
  CHECK(terra::sinkage(rough, crest, 0.0195 + 0.125 - 0.003, 0.125) == Approx(0.003));
  // bulldozing level at z_c - r = 0 over the crest: 19.5 mm above the original profile
  CHECK(terra::sinkage(rough, crest, 0.125, 0.125) == Approx(0.0195));
  // ... and over the trough the same level reads as negative sinkage
  CHECK(terra::sinkage(rough, 3 * crest, 0.125, 0.125) == Approx(-0.0195));
}

TEST_CASE("slip, the spin it needs, and the drawbar pull sign", "[terra][measure]") {
  // r = 0.125 m, v = 0.1 m/s, slip 0.3: w = 0.1 / (0.125 x 0.7) = 1.142857 rad/s
  const double w = terra::spin_for_slip(0.125, 0.3, 0.1);
  CHECK(w == Approx(1.142857142857).epsilon(1e-12));
  CHECK(terra::slip(0.125, w, 0.1) == Approx(0.3).epsilon(1e-12));
  CHECK(terra::slip(0.125, 0.8, 0.1) == Approx(0.0).margin(1e-15));  // pure rolling
  CHECK(terra::slip(0.157, 0.0637, 0.01) == Approx(0.9e-6 / 0.0100009).epsilon(1e-9));  // r w = 0.0100009
  // skid (negative slip, Table 4's -0.025): spin slower than rolling
  CHECK(terra::spin_for_slip(0.157, -0.025, 0.01) < 0.01 / 0.157);
  // the controller pushing forward means the wheel lacks traction: negative pull
  CHECK(terra::drawbar_pull(12.0) == -12.0);
}

TEST_CASE("a rough run averages over whole profile periods, at least two", "[terra][measure]") {
  terra::WheelTestParams p;
  p.experiment = terra::Experiment::kRoughDrive;
  p.forward_speed = 0.1;
  p.rest_time = 0.5;
  p.ramp_time = 0.5;
  p.hold_time = 19.0;
  p.window = 10.0;
  const terra::TerrainProfile profile{0.0195, 32.2, 0.0};  // period 0.195 m = 1.951 s at 0.1 m/s
  const auto [t0, t1] = terra::averaging_window(p, profile);
  const double period_time = 2 * M_PI / 32.2 / 0.1;
  CHECK(t1 == Approx(20.0));
  CHECK((t1 - t0) / period_time == Approx(5.0).epsilon(1e-9));  // floor(10 / 1.951) = 5 periods
  p.window = 3.0;  // one period only
  CHECK_THROWS_AS(terra::averaging_window(p, profile), std::invalid_argument);
  // smooth soil: simply the last `window` seconds
  p.experiment = terra::Experiment::kSlipDrive;
  const auto [s0, s1] = terra::averaging_window(p, terra::TerrainProfile{});
  CHECK(s1 - s0 == Approx(3.0));
}
