// Determinism (same scene and seed, at any thread count: bit-identical state) and the
// long-run stability of a settled bed with the paper's nearly undamped material.
#include <catch2/catch.hpp>

#include <cstring>

#include "dem/forces.hpp"
#include "dem/world.hpp"
#include "pour.hpp"

namespace {

bool same_bits(const std::vector<dem::Vec3>& a, const std::vector<dem::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(dem::Vec3)) == 0;
}

}  // namespace

TEST_CASE("same scene, same seed, any thread count: bit-identical state", "[engine][determinism]") {
  const dem::SceneDesc desc = fixtures::poured_block(/*seed=*/11, /*layers=*/4);
  dem::World reference(desc, 1);
  REQUIRE(reference.run(3000).ok());
  CHECK(reference.neighbors().builds > 1);  // the run crossed list rebuilds
  for (int threads : {1, 2, 3, 4}) {
    dem::World w(desc, threads);
    REQUIRE(w.run(3000).ok());
    INFO("threads = " << threads);
    CHECK(w.state_hash() == reference.state_hash());
  }
  // a different seed really is a different state (the hash sees the difference)
  dem::World c(fixtures::poured_block(12, 4), 1), d(fixtures::poured_block(11, 4), 1);
  REQUIRE(c.run(10).ok());
  REQUIRE(d.run(10).ok());
  CHECK(c.state_hash() != d.state_hash());
}

// With more than one thread the blocks of sphere rows move each step with the threads'
// measured times (forces.cpp, rebalance), so no test run picks them: here they are set,
// lopsided both ways, and every force, torque and history must be the 1-thread one.
TEST_CASE("the forces do not depend on where the threads' blocks of rows lie", "[engine][determinism]") {
  dem::World world(fixtures::poured_block(/*seed=*/11, /*layers=*/12), 1);  // 108 spheres
  const dem::Scene& scene = world.scene();
  const int n = scene.sphere_count;
  const std::vector<std::vector<int>> splits = {
      {0, 1, n}, {0, n - 1, n}, {0, n / 7, n}, {0, 1, 2, n}, {0, n / 2, n - 2, n}, {0, 3, n / 3, n - 5, n}};
  int compared = 0;
  for (int snapshot = 0; snapshot < 20; ++snapshot) {
    REQUIRE(world.run(500).ok());  // pouring, then settling: many pairs across any border
    REQUIRE(world.neighbors().sphere_pairs.rows() == n);  // so the split set below is the one used
    dem::State reference = world.state();
    dem::ForceWorkspace one;
    dem::compute_forces(scene, reference, world.neighbors(), one, true, 1);
    for (const std::vector<int>& split : splits) {
      const int threads = static_cast<int>(split.size()) - 1;
      INFO("step " << (snapshot + 1) * 500 << ", " << threads << " threads, the second block from row " << split[1]
                   << " of " << n);
      dem::State state = world.state();
      dem::ForceWorkspace work;
      work.row_split = split;
      work.row_seconds.assign(threads, 0.0);
      dem::compute_forces(scene, state, world.neighbors(), work, true, threads);
      CHECK(same_bits(state.force, reference.force));
      CHECK(same_bits(state.torque, reference.torque));
      CHECK(same_bits(state.history.sphere_pairs, reference.history.sphere_pairs));
      ++compared;
    }
  }
  CHECK(compared == 120);
}

TEST_CASE("a settled bed of the paper's nearly undamped soil stays quiet over a long run",
          "[engine][stability]") {
  // cn = ct = 0.3 1/(m s) is a damping ratio near 1e-9 (PAPER.md §1b): only sliding
  // and rolling friction dissipate, and elastic ringing never fully dies. What must
  // hold is that the energy stays bounded and small, not that it reaches zero.
  dem::World world(fixtures::poured_block(3, 12), 1);  // 108 spheres, dt = 3e-5 s
  REQUIRE(world.run(33333).ok());                      // 1 s: poured and settled
  double mass = 0.0, diameter = 0.0;
  const int n = world.scene().sphere_count;
  for (int i = 0; i < n; ++i) {
    mass += world.scene().mass[i];
    diameter += 2.0 * world.scene().radius[i] / n;
  }
  // scale: lifting every sphere by one mean diameter
  const double lift_energy = mass * 9.81 * diameter;
  // 3 s more, sampled every 0.01 s. Caged rattlers bounce almost elastically and
  // surface grains shift now and then, so the energy flickers; over six seeds the
  // peak stayed below 6e-4 and the means below 2e-4 of the lift energy.
  double peak = 0.0, first_third = 0.0, last_third = 0.0;
  const int samples = 300;
  for (int k = 0; k < samples; ++k) {
    REQUIRE(world.run(333).ok());
    const double e = world.sphere_kinetic_energy() / lift_energy;
    peak = std::max(peak, e);
    if (k < samples / 3) first_third += e / (samples / 3);
    if (k >= 2 * samples / 3) last_third += e / (samples / 3);
  }
  INFO("KE / lift energy: peak " << peak << ", mean of first third " << first_third
                                 << ", of last third " << last_third);
  CHECK(peak < 1e-3);                       // small: rms speed below ~1 cm/s
  CHECK(last_third < 3.0 * first_third);    // bounded: no growth
}
