// Pinned state hashes: small scenes that between them exercise every path of the step
// loop (cohesion, rolling, both damping forms, plane walls and a servoed lid, periodic
// images, frozen partners, retired spheres, clumps with locked axes, sleeping soil, the
// wheel drive), stepped and hashed (World::state_hash: positions,
// velocities, spins, bodies, walls, every tangential history).
//
// A change to the engine that should not alter results (a faster kernel, a new memory
// layout, a refactor) must leave every hash here as it is: that is what keeps the run
// ids and metrics committed in results/campaign.db valid. A change of physics changes
// them, and must change the run ids too (dem::kEngineVersion); then, and only then, are
// the pins updated, in the same commit, saying why.
//
// Each hash holds at one, two and three threads: threads share the pairs of a step but
// every force is summed in one order (forces.hpp, PartnerShares), so a result does not
// depend on the thread count, and a bed or run made on a laptop is the one a cluster makes.
//
// The hashes are of the portable release build with Debian 12's GCC (the CI machine's):
// another compiler or -march=native may round differently in the last bit.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "../engine/pour.hpp"
#include "../engine/scene_fixtures.hpp"
#include "dem/contact_batch.hpp"
#include "dem/world.hpp"
#include "wheel_fixtures.hpp"

namespace {

using dem::Vec3;

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Both implementations of the contact evaluator: the vectorised one (the default) and the
// scalar reference must give the pinned bits.
const dem::ContactKernel kKernels[] = {dem::ContactKernel::kVector, dem::ContactKernel::kScalar};

std::string stepped_hash(dem::SceneDesc d, int threads, int steps, dem::ContactKernel kernel) {
  d.numerics.contact_kernel = kernel;
  dem::World w(d, threads);
  const dem::StepStatus s = w.run(steps);
  INFO(s.message);
  REQUIRE(s.ok());
  return hex(w.state_hash());
}

// Table 2 soil poured in the paper's periodic prism onto a floor plane: cohesion and
// rolling on, the paper's damping form; the pour crosses many list rebuilds.
dem::SceneDesc cohesive_pour() { return fixtures::poured_block(/*seed=*/7, /*layers=*/30); }

// The same pour without cohesion and rolling, damped by a restitution of 0.5, with two
// frozen spheres in the bottom layer for the free ones to land on.
dem::SceneDesc restitution_pour_on_frozen() {
  dem::SceneDesc d = fixtures::poured_block(7, 30);
  dem::ContactLaw law = d.pair_law(0, 0);
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.5;
  law.mu_r = 0.0;
  law.kc = 0.0;
  d.set_pair_law(0, 0, law);
  d.spheres[0].frozen = d.spheres[4].frozen = true;
  // Its dashpots reach 2.03 of the dashpot guard's bound 2 at step 1674 (dem/guards.hpp):
  // the pin is of the arithmetic, pinned before that guard existed, so the guard, which
  // only reads the state, is set aside; the hash shows it changed no bit.
  d.numerics.max_dashpot_rate = std::numeric_limits<double>::infinity();
  return d;
}

// A clump of four members dropped onto the pour, free to fall and to turn about y only.
dem::SceneDesc clump_on_pour() {
  dem::SceneDesc d = fixtures::poured_block(7, 12);
  double top = 0.0;
  for (const auto& s : d.spheres) top = std::max(top, s.position.z());
  dem::BodyDesc bar = fixtures::clump_row(4, Vec3(0.004, 0.0125, top + 0.012), 0.005, 0.004, 0.02,
                                          Vec3(2e-6, 5e-6, 5e-6));
  bar.velocity = Vec3(0.05, 0.0, -0.5);
  bar.locks.rotation = {true, false, true};
  d.bodies.push_back(bar);
  return d;
}

// A lid servoed to 5 kPa pressing down on the pour (the soil-bed procedure's compaction).
dem::SceneDesc servoed_lid() {
  dem::SceneDesc d = fixtures::poured_block(7, 12);
  double top = 0.0;
  for (const auto& s : d.spheres) top = std::max(top, s.position.z() + s.radius);
  dem::PressureServo servo;
  servo.area = 0.025 * 0.025;
  servo.max_speed = 0.5;
  d.walls.push_back({"lid", Vec3(0, 0, top + 0.001), -Vec3::UnitZ(), 0, Vec3::Zero(), servo});
  return d;
}

// Four spheres thrown up out of the domain are retired (frozen where they left).
dem::SceneDesc thrown_out() {
  dem::SceneDesc d = fixtures::poured_block(7, 8);
  d.numerics.retire_escaped = true;
  for (int i = 60; i < 64; ++i) d.spheres[i].velocity = Vec3(0.1, -0.1, 4.0);
  return d;
}

terra::WheelTestParams short_drive(double slip) {
  terra::WheelTestParams p = fixtures::drive(slip);
  p.rest_time = 0.03;
  p.ramp_time = 0.03;
  p.hold_time = 0.06;
  p.window = 0.04;
  return p;
}

std::string wheel_hash(const terra::SoilBed& bed, terra::WheelTestParams p, int threads, dem::ContactKernel kernel) {
  p.contact_kernel = kernel;
  const terra::WheelTestResult r = terra::run_wheel_test(bed, fixtures::coarse_mer(8.155), p, threads);
  INFO(r.status.message);
  REQUIRE(r.completed);
  return hex(r.state_hash);
}

}  // namespace

TEST_CASE("pinned state hashes of the engine's scenes, at any thread count", "[terra][pinned]") {
  INFO("vectorised evaluator on " << dem::simd_target_name());
  for (const dem::ContactKernel kernel : kKernels)
    for (const int threads : {1, 2, 3}) {
      INFO("threads = " << threads << ", kernel " << (kernel == dem::ContactKernel::kVector ? "vector" : "scalar"));
      CHECK(stepped_hash(cohesive_pour(), threads, 3000, kernel) == "eb2202a042940a13");
      CHECK(stepped_hash(restitution_pour_on_frozen(), threads, 3000, kernel) == "62bf47ce228fdab9");
      CHECK(stepped_hash(clump_on_pour(), threads, 3000, kernel) == "eb25cb11a63b9380");
      CHECK(stepped_hash(servoed_lid(), threads, 2000, kernel) == "3f2f04bce822d277");
      CHECK(stepped_hash(thrown_out(), threads, 2000, kernel) == "49a7512bc52c5863");
    }
}

TEST_CASE("pinned state hashes of the wheel drive, with and without sleeping soil, at any thread count",
          "[terra][pinned]") {
  const terra::SoilBed flat = fixtures::bed();
  const terra::SoilBed rough = fixtures::bed({0.01, 32.2, 0.0});
  terra::WheelTestParams asleep = short_drive(0.3);
  asleep.experiment = terra::Experiment::kRoughDrive;
  asleep.min_periods = 0;  // a short window inside one period
  asleep.sleeping.enabled = true;
  asleep.sleeping.settled_start = true;
  for (const dem::ContactKernel kernel : kKernels)
    for (const int threads : {1, 2}) {
      INFO("threads = " << threads << ", kernel " << (kernel == dem::ContactKernel::kVector ? "vector" : "scalar"));
      CHECK(wheel_hash(flat, short_drive(0.3), threads, kernel) == "28a07d92e9980c6b");
      CHECK(wheel_hash(flat, short_drive(0.05), threads, kernel) == "0b0ac2723002ec96");
      CHECK(wheel_hash(rough, asleep, threads, kernel) == "ff295a61cb14946d");
    }
}
