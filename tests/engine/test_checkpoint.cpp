// Checkpoints: a World that loads one steps on bit for bit as the World that
// saved it, and a checkpoint that lost its contact history would not.
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

namespace {

// Everything a checkpoint has to carry at once: free spheres crossing a periodic x
// face onto a floor of frozen ones, cohesion and rolling resistance (the paper's
// soil law), a controlled rigid clump dropped on them, a servoed side wall facing a
// fixed one, and two spheres thrown out of the top, one retired before the
// checkpoint and one after.
dem::SceneDesc busy_scene() {
  // Table 2 soil: kc > 0, mu_r > 0, but dissipative enough to settle (at 0.3 the dashpots
  // of its smaller grains would pass the dashpot guard's bound at this step)
  dem::ContactLaw law;
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.6;
  dem::SceneDesc d = fixtures::soil_scene(law, 2e-5);
  d.gravity = Vec3(0, 0, -9.81);
  d.domain = {Vec3(0, -0.03, 0), Vec3(0.048, 0.03, 0.1)};
  d.periodic = {true, false, false};
  d.numerics.retire_escaped = true;
  for (int ix = 0; ix < 8; ++ix)  // the floor
    for (int iy = 0; iy < 7; ++iy)
      d.spheres.push_back({Vec3(0.003 + 0.006 * ix, -0.018 + 0.006 * iy, 0.003), Vec3::Zero(),
                           Vec3::Zero(), 0.003, 0, true});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(1.8e-3, 2.4e-3), jitter(-4e-4, 4e-4), speed(-0.05, 0.05);
  for (int k = 0; k < 96; ++k) {
    const Vec3 x(0.003 + 0.006 * (k % 8) + jitter(rng), -0.015 + 0.006 * ((k / 8) % 6) + jitter(rng),
                 0.009 + 0.006 * (k / 48) + jitter(rng));
    // drifting along +x: some cross the periodic face during the run
    d.spheres.push_back({x, Vec3(0.2 + speed(rng), speed(rng), speed(rng)), Vec3::Zero(), radius(rng), 0, false});
  }
  d.spheres.push_back({Vec3(0.01, 0.0, 0.09), Vec3(0, 0, 5.0), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(0.04, 0.012, 0.03), Vec3(0, 0, 1.2), Vec3::Zero(), 2e-3, 0, false});
  d.bodies.push_back(fixtures::clump_row(5, Vec3(0.016, 0.0, 0.0215), 0.004, 2.5e-3, 0.02,
                                         Vec3(2e-7, 2e-6, 2e-6)));
  d.bodies[0].locks.rotation = {true, false, true};
  d.bodies[0].velocity = Vec3(0, 0, -0.2);
  dem::PressureServo servo;
  servo.target_pressure = 20.0;
  servo.area = 0.048 * 0.02;
  servo.max_speed = 0.05;
  d.walls.push_back({"side", Vec3(0, 0.019, 0), -Vec3::UnitY(), 0, Vec3::Zero(), servo});
  d.walls.push_back({"back", Vec3(0, -0.0176, 0), Vec3::UnitY(), 0, Vec3::Zero(), std::nullopt});
  return d;
}

// A World of the scene (on one thread unless told), with controllers on the clump's
// sinking and its spin about y (functions of the state only).
dem::World controlled(const dem::SceneDesc& d, int threads = 1) {
  dem::World world(d, threads);
  world.set_controller([](const dem::Scene&, dem::State& st) {
    dem::BodyState& b = st.bodies[0];
    b.external_force = Vec3(0, 0, -0.2 - 2.0 * b.velocity.z());  // pressed in, not bouncing
    b.external_torque = Vec3(0, 2e-5 * (3.0 - b.spin.y()), 0);
  });
  return world;
}

constexpr int kSteps = 8000;  // 0.16 s

}  // namespace

TEST_CASE("a World that loads a checkpoint ends bit-identical to one that never stopped",
          "[engine][checkpoint]") {
  const dem::SceneDesc desc = busy_scene();
  dem::World straight = controlled(desc);
  REQUIRE(straight.run(kSteps / 2).ok());
  const dem::Checkpoint half = straight.save_checkpoint();
  REQUIRE(straight.run(kSteps / 2).ok());
  const std::uint64_t expected = straight.state_hash();

  // what the run went through, so the test means what it says
  CHECK(straight.retired_count() == 2);
  CHECK(std::count(half.state.motion.begin(), half.state.motion.end(), dem::Motion::kRetired) == 1);
  CHECK(straight.neighbors().builds > half.list_builds);  // rebuilt after the checkpoint
  CHECK(straight.state().walls[0].filtered_force > 0.0);  // the servo felt the spheres
  CHECK(straight.state().bodies[0].contacts > 0);
  CHECK(std::count_if(half.sphere_pairs.image.begin(), half.sphere_pairs.image.end(),
                      [](std::uint8_t code) { return code != 13; }) > 0);  // pairs across x

  dem::World resumed = controlled(desc);
  resumed.load_checkpoint(half);
  CHECK(resumed.state().step == kSteps / 2);
  CHECK(resumed.retired_count() == 1);
  REQUIRE(resumed.run(kSteps / 2).ok());
  CHECK(resumed.retired_count() == 2);
  CHECK(resumed.state_hash() == expected);
  CHECK(resumed.state().walls[0].filtered_force == straight.state().walls[0].filtered_force);
  CHECK(resumed.state().bodies[0].force == straight.state().bodies[0].force);

  // on another thread count (a cluster node's): the same bits
  dem::World two = controlled(desc, 2);
  two.load_checkpoint(half);
  REQUIRE(two.run(kSteps / 2).ok());
  CHECK(two.state_hash() == expected);

  SECTION("a World that ran past the checkpoint goes back to it, retired spheres revived") {
    straight.load_checkpoint(half);
    CHECK(straight.retired_count() == 1);
    REQUIRE(straight.run(kSteps / 2).ok());
    CHECK(straight.state_hash() == expected);
  }
}

TEST_CASE("a checkpoint carries the contact history, and the result depends on it",
          "[engine][checkpoint]") {
  const dem::SceneDesc desc = busy_scene();
  dem::World world = controlled(desc);
  REQUIRE(world.run(kSteps / 2).ok());
  const dem::Checkpoint c = world.save_checkpoint();
  auto nonzero = [](const std::vector<Vec3>& shear) {
    int count = 0;
    for (const Vec3& s : shear) count += s.squaredNorm() > 0.0;
    return count;
  };
  CHECK(nonzero(c.state.history.sphere_pairs) > 10);
  CHECK(nonzero(c.state.history.member_pairs) > 0);
  CHECK(nonzero(c.state.history.walls) > 0);
  REQUIRE(world.run(200).ok());

  dem::Checkpoint forgetful = c;
  dem::ContactHistory& h = forgetful.state.history;
  for (auto* shear : {&h.sphere_pairs, &h.member_pairs, &h.walls})
    for (Vec3& s : *shear) s.setZero();
  dem::World exact = controlled(desc), amnesiac = controlled(desc);
  exact.load_checkpoint(c);
  amnesiac.load_checkpoint(forgetful);
  REQUIRE(exact.run(200).ok());
  REQUIRE(amnesiac.run(200).ok());
  CHECK(exact.state_hash() == world.state_hash());
  double moved = 0.0;
  for (int i = 0; i < world.scene().sphere_count; ++i)
    moved = std::max(moved, (amnesiac.state().position[i] - world.state().position[i]).norm());
  CHECK(moved > 0.0);
}

TEST_CASE("a checkpoint of another scene is refused", "[engine][checkpoint]") {
  dem::World world(busy_scene(), 1);
  const dem::Checkpoint c = world.save_checkpoint();
  dem::SceneDesc other = busy_scene();
  other.spheres.pop_back();
  dem::World smaller(other, 1);
  CHECK_THROWS_AS(smaller.load_checkpoint(c), dem::SceneError);
  other = busy_scene();
  other.walls.pop_back();
  dem::World fewer_walls(other, 1);
  CHECK_THROWS_AS(fewer_walls.load_checkpoint(c), dem::SceneError);
  dem::Checkpoint scrambled = c;
  REQUIRE(scrambled.sphere_pairs.size() > 1);
  std::swap(scrambled.sphere_pairs.particle.front(), scrambled.sphere_pairs.particle.back());
  CHECK_THROWS_AS(world.load_checkpoint(scrambled), dem::SceneError);
  scrambled = c;
  int floor = 0;
  while (!world.scene().frozen_in_description(floor)) ++floor;
  scrambled.state.motion[floor] = dem::Motion::kRetired;  // frozen from the start: it cannot retire
  CHECK_THROWS_AS(world.load_checkpoint(scrambled), dem::SceneError);
  scrambled = c;
  int free_sphere = 0;
  while (world.scene().frozen_in_description(free_sphere)) ++free_sphere;
  scrambled.state.motion[free_sphere] = dem::Motion::kFrozen;  // only the description freezes
  CHECK_THROWS_AS(world.load_checkpoint(scrambled), dem::SceneError);
  world.load_checkpoint(c);  // a refused load changed nothing
  CHECK(world.state_hash() == dem::World(busy_scene(), 1).state_hash());
}
