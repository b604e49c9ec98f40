// Sleeping soil (dem::Sleeping): a settled bed falls asleep where it lies, a body
// moving into it wakes what it reaches, sleeping off is the step loop as it was, a
// checkpoint with sleepers resumes bit for bit, still means going nowhere (not a low
// speed at the check), and a settled start sleeps at once.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

namespace {

constexpr double kDt = 2e-5;
constexpr int kSettle = 15000;  // 0.3 s: the bed settles and falls asleep (still_time 0.07 s)

// 53 free grains of 2.95 mm in two layers, each in the hollows of the one below, on a
// frozen floor of 3 mm spheres 6 mm apart; 1.6 mm above them a heavy rigid bar of three
// 4 mm members, held still (no gravity) until a test sets it moving.
dem::SceneDesc bed_scene(bool sleeping) {
  dem::ContactLaw law;  // Table 2 soil, dissipative enough to settle quickly
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.3;
  dem::SceneDesc d = fixtures::soil_scene(law, kDt);
  d.gravity = Vec3(0, 0, -9.81);
  d.domain = {Vec3(-0.01, -0.01, -0.01), Vec3(0.09, 0.035, 0.1)};
  const double lift = std::sqrt(18.0) * 1e-3;  // a 6 mm sphere's rise into a square hollow
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j) d.spheres.push_back({Vec3(0.003 + 0.006 * i, 0.003 + 0.006 * j, 0.003), Vec3::Zero(), Vec3::Zero(), 0.003, 0, true});
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 3; ++j)
      d.spheres.push_back({Vec3(0.006 + 0.006 * i, 0.006 + 0.006 * j, 0.003 + lift), Vec3::Zero(), Vec3::Zero(), 0.00295, 0, false});
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 2; ++j)
      d.spheres.push_back({Vec3(0.009 + 0.006 * i, 0.009 + 0.006 * j, 0.003 + 2 * lift), Vec3::Zero(), Vec3::Zero(), 0.00295, 0, false});
  dem::BodyDesc bar = fixtures::clump_row(3, Vec3(0.014, 0.012, 0.020), 0.004, 0.004, 1.0, Vec3(1e-4, 1e-4, 1e-4));
  bar.gravity = false;
  bar.locks.translation = {true, true, false};
  bar.locks.rotation = {true, true, true};
  d.bodies.push_back(bar);
  d.numerics.sleeping.enabled = sleeping;
  // The bar pressed into the grains pinches them, and at kDt their restitution dashpots
  // pass the dashpot guard's bound (this bed is the stability suite's pushed bar:
  // results/stability.md). These tests are of sleeping and waking, not of dissipation,
  // so the guard is off here; the ledger's test below runs the bed at a quarter of the
  // step with the guard on.
  d.numerics.max_dashpot_rate = std::numeric_limits<double>::infinity();
  return d;
}

int free_count(const dem::World& w) {
  const dem::Scene& sc = w.scene();
  int n = 0;
  for (int i = 0; i < sc.sphere_count; ++i) n += w.state().motion[i] == dem::Motion::kFree || w.state().motion[i] == dem::Motion::kAsleep;
  return n;
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b, int n) {
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

}  // namespace

TEST_CASE("a settled bed falls asleep where it lies and stays there", "[engine][sleeping]") {
  dem::World asleep(bed_scene(true), 1), awake(bed_scene(false), 1);
  REQUIRE(asleep.asleep_count() == 0);
  REQUIRE(asleep.run(kSettle).ok());
  REQUIRE(awake.run(kSettle).ok());
  const int n = asleep.scene().sphere_count, free = free_count(asleep);
  REQUIRE(free == 53);
  CHECK(asleep.asleep_count() >= 50);
  CHECK(asleep.sleep_tally().fell_asleep >= asleep.asleep_count());
  CHECK(asleep.sleep_tally().mean_awake_fraction() < 0.9);
  // where the bed without sleeping settled, to a hundredth of a grain radius
  CHECK(max_distance(asleep.state().position, awake.state().position, n) < 3e-5);

  const std::vector<Vec3> before = asleep.state().position;
  REQUIRE(asleep.run(5000).ok());
  int unmoved = 0;
  for (int i = 0; i < n; ++i)
    unmoved += asleep.state().motion[i] == dem::Motion::kAsleep && asleep.state().position[i] == before[i];
  CHECK(unmoved == asleep.asleep_count());
  CHECK(asleep.asleep_count() >= 50);
}

TEST_CASE("a body moving into a sleeping bed wakes the grains in its reach, and they move",
          "[engine][sleeping]") {
  dem::World world(bed_scene(true), 1);
  REQUIRE(world.run(kSettle).ok());
  const int asleep_before = world.asleep_count();
  REQUIRE(asleep_before >= 50);
  const std::vector<Vec3> before = world.state().position;
  const int woke_before = static_cast<int>(world.sleep_tally().woke);

  world.state().bodies[0].velocity = Vec3(0, 0, -0.3);  // 1 kg: the grains barely slow it
  REQUIRE(world.run(600).ok());                           // 3.6 mm down: 2 mm into the top layer
  const dem::Scene& sc = world.scene();
  const Vec3 centre = world.state().bodies[0].position;
  const double reach = sc.bodies[0].reach + sc.numerics.sleeping.wake_distance;
  int in_reach = 0, in_reach_awake = 0, moved = 0;
  for (int i = 0; i < sc.sphere_count; ++i) {
    if (world.state().motion[i] == dem::Motion::kFrozen) continue;
    if ((world.state().position[i] - centre).norm() < reach + sc.radius[i]) {
      ++in_reach;
      in_reach_awake += world.state().motion[i] == dem::Motion::kFree;
    }
    moved += (world.state().position[i] - before[i]).norm() > 1e-4;
  }
  CHECK(in_reach >= 4);
  CHECK(in_reach_awake == in_reach);
  CHECK(moved >= 2);  // woken grains pushed aside by the bar, a tenth of a millimetre or more
  CHECK(world.sleep_tally().woke > woke_before);
  CHECK(world.asleep_count() < asleep_before);
}

TEST_CASE("sleeping off, or on with nothing ever still, steps exactly as before", "[engine][sleeping]") {
  dem::SceneDesc on = bed_scene(true);
  on.numerics.sleeping.still_speed = 1e-30;  // nothing is ever this still: no one sleeps
  dem::World off_world(bed_scene(false), 1), on_world(on, 1);
  CHECK(off_world.scene().effects.describe().find("sleeping") == std::string::npos);
  CHECK(on_world.scene().effects.describe().find("sleeping") != std::string::npos);
  off_world.state().bodies[0].velocity = on_world.state().bodies[0].velocity = Vec3(0, 0, -0.3);
  REQUIRE(off_world.run(1500).ok());
  REQUIRE(on_world.run(1500).ok());
  CHECK(on_world.sleep_tally().checks > 10);
  CHECK(on_world.asleep_count() == 0);
  CHECK(on_world.neighbors().builds == off_world.neighbors().builds);
  CHECK(on_world.state().position == off_world.state().position);
  CHECK(on_world.state().velocity == off_world.state().velocity);
  CHECK(on_world.state().history.sphere_pairs == off_world.state().history.sphere_pairs);
  CHECK(off_world.sleep_tally().checks == 0);
  CHECK(off_world.save_checkpoint().state.sleep.still_time.empty());
}

TEST_CASE("a checkpoint with sleepers resumes bit for bit", "[engine][sleeping][checkpoint]") {
  const dem::SceneDesc desc = bed_scene(true);
  const int threads = GENERATE(1, 2);  // two: the per-thread force buffers, zeroed by their fold
  dem::World straight(desc, threads);
  REQUIRE(straight.run(kSettle).ok());
  straight.state().bodies[0].velocity = Vec3(0, 0, -0.3);
  REQUIRE(straight.run(200).ok());  // the bar moving, not yet touching
  const dem::Checkpoint c = straight.save_checkpoint();
  const auto asleep_in = [](const dem::Checkpoint& k) {
    return static_cast<int>(std::count(k.state.motion.begin(), k.state.motion.end(), dem::Motion::kAsleep));
  };
  REQUIRE(asleep_in(c) >= 15);
  REQUIRE(straight.run(600).ok());  // it wakes grains after the checkpoint
  CHECK(straight.sleep_tally().woke > c.state.sleep.tally.woke);

  dem::World resumed(desc, threads);
  resumed.load_checkpoint(c);
  CHECK(resumed.asleep_count() == asleep_in(c));
  REQUIRE(resumed.run(600).ok());
  CHECK(resumed.state_hash() == straight.state_hash());
  CHECK(resumed.sleep_tally().woke == straight.sleep_tally().woke);
  CHECK(resumed.sleep_tally().awake_fraction_sum == straight.sleep_tally().awake_fraction_sum);

  SECTION("and a checkpoint that forgot its sleepers does not") {
    dem::Checkpoint forgetful = c;
    for (dem::Motion& m : forgetful.state.motion)
      if (m == dem::Motion::kAsleep) m = dem::Motion::kFree;
    dem::World amnesiac(desc, 1);
    amnesiac.load_checkpoint(forgetful);
    REQUIRE(amnesiac.run(600).ok());
    CHECK(max_distance(amnesiac.state().position, straight.state().position, static_cast<int>(desc.spheres.size())) > 0.0);
  }
  SECTION("a checkpoint putting a frozen sphere to sleep is refused") {
    dem::Checkpoint bad = c;
    bad.state.motion[0] = dem::Motion::kAsleep;  // sphere 0 is the floor's
    dem::World other(desc, 1);
    CHECK_THROWS_AS(other.load_checkpoint(bad), dem::SceneError);
  }
}

namespace {

// Five lone grains in free space (no gravity, nothing touches): still_speed 10 mm/s over
// still_time 10 ms, so still means within 0.1 mm of where the still clock started.
constexpr double kLoneDt = 1e-5;
dem::SceneDesc lone_grains(bool settled_start) {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), kLoneDt);
  for (int k = 0; k < 5; ++k)
    d.spheres.push_back({Vec3(-0.08 + 0.04 * k, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  d.spheres[1].velocity = Vec3(0.02, 0, 0);   // creeps at twice the still speed
  d.spheres[2].velocity = Vec3(0.005, 0, 0);  // creeps at half of it
  d.spheres[3].spin = Vec3(0, 0, 100.0);      // spins in place at 0.2 m/s on its rim
  dem::Sleeping& s = d.numerics.sleeping;
  s.enabled = true;
  s.still_speed = 0.01;
  s.still_time = 0.01;
  s.check_interval = 1e-3;  // 100 steps
  s.settled_start = settled_start;
  return d;
}

}  // namespace

TEST_CASE("a grain sleeps when it goes nowhere, however it jitters or spins, and not when it creeps",
          "[engine][sleeping]") {
  dem::World world(lone_grains(false), 1);
  // grain 0 rattles: +-50 mm/s, five times the still speed, reversing every 1 ms
  for (int block = 0; block < 40; ++block) {
    if (world.state().motion[0] == dem::Motion::kFree) world.state().velocity[0] = Vec3((block % 2 ? -0.05 : 0.05), 0, 0);
    REQUIRE(world.run(100).ok());
  }  // 40 ms: four still times
  const auto& motion = world.state().motion;
  using dem::Motion;
  CHECK(motion[0] == Motion::kAsleep);  // 0.05 mm back and forth: in place
  CHECK(motion[1] == Motion::kFree);    // 0.8 mm in 40 ms
  CHECK(motion[2] == Motion::kAsleep);  // 0.05 mm per still time
  CHECK(motion[3] == Motion::kAsleep);  // spin is not motion
  CHECK(motion[4] == Motion::kAsleep);
  CHECK(world.state().velocity[2] == Vec3::Zero());
  CHECK(world.state().spin[3] == Vec3::Zero());
}

TEST_CASE("a settled start puts the slow grains to sleep at the first check", "[engine][sleeping]") {
  dem::World settled(lone_grains(true), 1), fresh(lone_grains(false), 1);
  REQUIRE(settled.run(1).ok());
  REQUIRE(fresh.run(1).ok());
  // slower than still_speed: grains 0, 2 (5 mm/s), 3 and 4; grain 1 (20 mm/s) is not
  CHECK(settled.asleep_count() == 4);
  CHECK(settled.state().motion[1] == dem::Motion::kFree);
  CHECK(fresh.asleep_count() == 0);
  REQUIRE(fresh.run(1200).ok());  // 12 ms: past still_time, the same four sleep
  CHECK(fresh.asleep_count() == 4);
}

TEST_CASE("with the energy ledger, a bed that falls asleep and wakes still balances", "[engine][sleeping][energy]") {
  // at a quarter of the bed's step: at kDt the restitution dashpots of grains the bar
  // pinches are unstable (they put energy in, and the dashpot guard stops the run;
  // results/stability.md), which is not what this test is about
  dem::SceneDesc d = bed_scene(true);
  d.numerics.dt = kDt / 4;
  d.numerics.max_dashpot_rate = dem::Numerics{}.max_dashpot_rate;
  d.numerics.energy_ledger = true;
  dem::World world(d, 1);
  REQUIRE(world.run(4 * kSettle).ok());
  REQUIRE(world.asleep_count() >= 50);
  // the bar brought to 10 cm/s over 5 ms by an input (a velocity set by hand would be energy
  // from nowhere, and a jump in one step an impulse Verlet's trapezoid does not resolve): it
  // wakes the grains near it and presses 1.4 mm into the top layer
  const double start = 4 * kSettle * (kDt / 4);
  const auto lower = [start](const dem::Scene&, dem::State& st) {
    const double wanted = -0.1 * std::min(1.0, (st.time - start) / 5e-3);
    st.bodies[0].external_force = Vec3(0, 0, 4.0 / kDt * (wanted - st.bodies[0].velocity.z()));
  };
  world.set_controller(lower);
  REQUIRE(world.run(4 * 1500).ok());
  REQUIRE(world.sleep_tally().woke > 0);
  const dem::EnergyReport e = *world.energy();
  INFO("removed " << e.account.removed << " J, unlisted " << e.account.unlisted << " J, body work "
                  << e.account.body_work << " J, residual " << e.residual() << " J of " << e.scale() << " J");
  // what sleeping takes (the sleepers' kinetic energy, their held pairs' stored energy)
  // is its own term: the rest still balances
  CHECK(e.account.body_work > 0.0);
  CHECK(e.account.removed > 0.0);
  CHECK(e.account.unlisted != 0.0);
  CHECK(std::abs(e.residual()) < 1e-3 * e.scale());
  // the trajectory is the one without the ledger
  d.numerics.energy_ledger = false;
  dem::World quiet(d, 1);
  REQUIRE(quiet.run(4 * kSettle).ok());
  quiet.set_controller(lower);
  REQUIRE(quiet.run(4 * 1500).ok());
  CHECK(quiet.state_hash() == world.state_hash());
}
