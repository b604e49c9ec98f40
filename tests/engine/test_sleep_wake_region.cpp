// The load-bulb wake region (Sleeping::wake_region kLoadBulb, dem/sleep_wake_region.hpp):
// Boussinesq's stress under a loaded rectangle against the published influence factors,
// and sleepers under a pressing plate: those its load reaches wake, those beyond sleep on.
#include <catch2/catch.hpp>

#include <vector>

#include "dem/sleep_wake_region.hpp"
#include "dem/sleeping.hpp"
#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

TEST_CASE("the stress under a loaded rectangle is Boussinesq's (Newmark's influence factors)", "[engine][sleeping]") {
  // under a corner of an a x b rectangle at depth z, Newmark's chart (m = a/z, n = b/z),
  // as tabulated e.g. by Das, Principles of Foundation Engineering, Table 5.3 (4 digits)
  CHECK(dem::boussinesq_rectangle_stress(0, 1, 0, 1, 0, 0, 1.0) == Approx(0.1752).margin(5e-5));
  CHECK(dem::boussinesq_rectangle_stress(0, 1, 0, 2, 0, 0, 1.0) == Approx(0.1999).margin(5e-5));
  CHECK(dem::boussinesq_rectangle_stress(0, 0.5, 0, 0.5, 0, 0, 1.0) == Approx(0.0840).margin(5e-5));
  // below the centre of a square footing B x B: 0.336 at z = B, 0.108 at 2 B (the classical
  // pressure bulb); below a long strip of width B at z = B: 0.55 (Boussinesq's strip, 0.550)
  CHECK(dem::boussinesq_rectangle_stress(-0.5, 0.5, -0.5, 0.5, 0, 0, 1.0) == Approx(0.336).margin(5e-4));
  CHECK(dem::boussinesq_rectangle_stress(-0.5, 0.5, -0.5, 0.5, 0, 0, 2.0) == Approx(0.108).margin(5e-4));
  CHECK(dem::boussinesq_rectangle_stress(-0.5, 0.5, -200, 200, 0, 0, 1.0) == Approx(0.550).margin(5e-4));
  // just below the surface: the full pressure inside, half on an edge, a quarter at a corner, none outside
  CHECK(dem::boussinesq_rectangle_stress(-1, 1, -1, 1, 0.3, -0.2, 1e-7) == Approx(1.0).margin(1e-6));
  CHECK(dem::boussinesq_rectangle_stress(-1, 1, -1, 1, 1.0, 0.0, 1e-7) == Approx(0.5).margin(1e-6));
  CHECK(dem::boussinesq_rectangle_stress(-1, 1, -1, 1, 1.0, 1.0, 1e-7) == Approx(0.25).margin(1e-6));
  CHECK(dem::boussinesq_rectangle_stress(-1, 1, -1, 1, 1.5, 0.0, 1e-7) == Approx(0.0).margin(1e-6));
  // far down, the load P = q A acts as a point load: 3 P / (2 pi z^2)
  CHECK(dem::boussinesq_rectangle_stress(-0.5, 0.5, -0.5, 0.5, 0, 0, 50.0) == Approx(3.0 / (2.0 * 3.14159265358979 * 2500.0)).epsilon(1e-3));
  // the bulb's depth: where the centre's stress falls to the fraction
  CHECK(dem::boussinesq_bulb_depth(-0.5, 0.5, -0.5, 0.5, 0.108) == Approx(2.0).epsilon(5e-3));
  CHECK(dem::boussinesq_bulb_depth(2.0, 3.0, 7.0, 8.0, 0.336) == Approx(1.0).epsilon(5e-3));
}

namespace {

constexpr double kR = 0.002;        // every grain's and member's radius
constexpr double kBase = -kR;       // the plate's underside: the contact points' height
constexpr double kCheck = 1e-3;     // s between sleep checks

// A 5 x 5 plate of members (16 mm square) pressing on a 3 x 3 grid of grains 8 mm apart
// (0.1 mm overlap with the member above each), so the contact patch is their footprint,
// [-10, 10] mm square: B = 20 mm. Lone grains below, in free space (no gravity), their tops
// at the given depths below the plate's underside, at the given horizontal offsets.
struct Probe {
  const char* name;
  double x, depth;
  double stress;  // Boussinesq's, as a fraction of the patch's pressure (for the reader)
};
const std::vector<Probe> kProbes = {
    {"below the centre at 1.5 B", 0.0, 0.030, 0.179},
    {"beyond the patch's edge by 0.3 B, at 0.6 B", 0.016, 0.012, 0.147},
    {"beyond the edge by 0.5 B, at 0.5 B (slab only)", 0.020, 0.010, 0.056},
    {"below the centre at 4 B", 0.0, 0.080, 0.029},
    {"4 B aside at 1.5 B", 0.080, 0.030, 0.001},
};
constexpr int kTopGrains = 9;

dem::SceneDesc pressing_plate(dem::WakeRegion region) {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  d.domain = {Vec3(-0.2, -0.2, -0.2), Vec3(0.2, 0.2, 0.2)};
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      d.spheres.push_back({Vec3(0.008 * i, 0.008 * j, -2 * kR + 1e-4), Vec3::Zero(), Vec3::Zero(), kR, 0, false});
  for (const Probe& p : kProbes)
    d.spheres.push_back({Vec3(p.x, 0.0, kBase - p.depth - kR), Vec3::Zero(), Vec3::Zero(), kR, 0, false});
  dem::BodyDesc plate;
  plate.name = "plate";
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) {
      plate.member_positions.push_back(Vec3(0.004 * i, 0.004 * j, 0.0));
      plate.member_radii.push_back(kR);
    }
  plate.center_of_mass = Vec3::Zero();
  plate.mass = 1.0;
  plate.inertia = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
  plate.gravity = false;
  d.bodies.push_back(plate);
  dem::Sleeping& s = d.numerics.sleeping;
  s.enabled = true;
  s.still_speed = 0.01;
  s.still_time = 0.01;
  s.check_interval = kCheck;
  s.wake_distance = 0.003;  // the box alone reaches 3 (4.5) mm beyond the plate
  s.wake_region = region;
  return d;
}

// The compiled index of probe k (compile orders spheres its own way).
int probe(const dem::World& w, size_t k) {
  const dem::Scene& sc = w.scene();
  for (int i = 0; i < sc.sphere_count; ++i)
    if (sc.source_index[i] == kTopGrains + static_cast<int>(k)) return i;
  FAIL("no probe " << k);
  return -1;
}

// Every lone grain of the plate's world asleep, and the plate moving down.
void press(dem::World& w) {
  for (size_t k = 0; k < kProbes.size(); ++k) w.state().motion[probe(w, k)] = dem::Motion::kAsleep;
  w.state().bodies[0].velocity = Vec3(0, 0, -0.05);
}

}  // namespace

TEST_CASE("a sleeper the plate's load reaches wakes, and one beyond its bulb (aside or deep) sleeps on",
          "[engine][sleeping]") {
  dem::World bulb(pressing_plate(dem::WakeRegion::kLoadBulb), 1);
  press(bulb);
  REQUIRE(bulb.scene().numerics.sleeping.bulb_stress_fraction == 0.1);  // the default
  const dem::SleepWakeRegion region(bulb.scene(), bulb.state(), bulb.neighbors());
  std::vector<bool> trigger, slab;
  for (size_t k = 0; k < kProbes.size(); ++k) {
    trigger.push_back(region.reaches(probe(bulb, k), dem::WakeExtent::kTrigger));
    slab.push_back(region.reaches(probe(bulb, k), dem::WakeExtent::kSlab));
  }
  // the trigger is the isobar of 0.1 of the pressure, the slab that of 0.05
  CHECK(trigger == std::vector<bool>{true, true, false, false, false});
  CHECK(slab == std::vector<bool>{true, true, true, false, false});

  const dem::SleepChange change = dem::update_sleep(bulb.scene(), bulb.state(), bulb.neighbors(), kCheck);
  CHECK(change.woke == 3);
  for (size_t k = 0; k < kProbes.size(); ++k) {
    INFO(kProbes[k].name << ": Boussinesq stress " << kProbes[k].stress << " of the pressure");
    CHECK((bulb.state().motion[probe(bulb, k)] == dem::Motion::kAsleep) == !slab[k]);
  }

  SECTION("the box alone wakes none of them") {
    dem::World box(pressing_plate(dem::WakeRegion::kBox), 1);
    press(box);
    CHECK(dem::update_sleep(box.scene(), box.state(), box.neighbors(), kCheck).woke == 0);
  }
  SECTION("a plate at rest wakes no one") {
    dem::World still(pressing_plate(dem::WakeRegion::kLoadBulb), 1);
    press(still);
    still.state().bodies[0].velocity.setZero();
    CHECK(dem::SleepWakeRegion(still.scene(), still.state(), still.neighbors()).empty());
  }
  SECTION("a smaller fraction reaches deeper") {
    dem::SceneDesc d = pressing_plate(dem::WakeRegion::kLoadBulb);
    d.numerics.sleeping.bulb_stress_fraction = 0.05;
    dem::World w(d, 1);
    press(w);
    const dem::SleepWakeRegion wide(w.scene(), w.state(), w.neighbors());
    CHECK(wide.reaches(probe(w, 2), dem::WakeExtent::kTrigger));  // 0.056 of the pressure
    CHECK(wide.reaches(probe(w, 3), dem::WakeExtent::kSlab));     // 0.029: inside 0.025
    CHECK(!wide.reaches(probe(w, 4), dem::WakeExtent::kSlab));
  }
  SECTION("a fraction outside (0, 1) is refused") {
    dem::SceneDesc d = pressing_plate(dem::WakeRegion::kLoadBulb);
    d.numerics.sleeping.bulb_stress_fraction = 1.0;
    CHECK_THROWS_AS(dem::World(d, 1), dem::SceneError);
  }
}
