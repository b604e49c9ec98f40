// Sleeping soil under a driven wheel, with the load-bulb wake region (dem::WakeRegion):
// the bulb keeps awake soil the box leaves asleep, and the drive stays deterministic.
#include <catch2/catch.hpp>

#include "wheel_fixtures.hpp"

namespace {

// The fixtures' short slip drive (0.25 s) on their 40 mm bed of 8-16 mm grains, with a wake
// distance of 0.1 mm, so that the box alone keeps awake little more than the grains within
// the skin of the wheel, and the free layer below them sleeps unless the bulb wakes it.
terra::WheelTestParams sleeping_drive(dem::WakeRegion region) {
  terra::WheelTestParams p = fixtures::drive(0.3);
  p.rest_time = 0.05;
  p.ramp_time = 0.05;
  p.hold_time = 0.15;
  p.window = 0.1;
  p.sleeping.enabled = true;
  p.sleeping.settled_start = true;
  p.sleeping.wake_distance = 1e-4;
  p.sleeping.wake_region = region;
  return p;
}

terra::WheelTestResult drive(const terra::WheelTestParams& p, int threads) {
  static const terra::SoilBed bed = fixtures::bed();
  terra::WheelTestResult r = terra::run_wheel_test(bed, fixtures::coarse_mer(8.155), p, threads);
  INFO(r.status.message);
  REQUIRE(r.completed);
  return r;
}

}  // namespace

TEST_CASE("under a driven wheel the load bulb keeps awake soil the box leaves asleep, deterministically",
          "[terra][sleeping]") {
  const terra::WheelTestResult box = drive(sleeping_drive(dem::WakeRegion::kBox), 1);
  const terra::WheelTestResult bulb = drive(sleeping_drive(dem::WakeRegion::kLoadBulb), 1);
  INFO("awake fraction: box " << box.sleep.mean_awake_fraction() << ", load bulb " << bulb.sleep.mean_awake_fraction());
  CHECK(box.sleep.fell_asleep > 0);
  CHECK(bulb.sleep.fell_asleep > 0);  // the bed beyond the bulb still sleeps
  CHECK(bulb.sleep.mean_awake_fraction() > box.sleep.mean_awake_fraction() + 0.02);
  CHECK(bulb.sleep.mean_awake_fraction() < 0.95);
  CHECK(bulb.state_hash != box.state_hash);
  // the same scene and thread count give the same bits, on one thread and on two
  CHECK(drive(sleeping_drive(dem::WakeRegion::kLoadBulb), 1).state_hash == bulb.state_hash);
  const terra::WheelTestResult two = drive(sleeping_drive(dem::WakeRegion::kLoadBulb), 2);
  CHECK(drive(sleeping_drive(dem::WakeRegion::kLoadBulb), 2).state_hash == two.state_hash);
}
