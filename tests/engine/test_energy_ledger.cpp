// The energy ledger (dem/energy_ledger.hpp) against analytic energies and its own balance.
//
// The tolerance. Velocity Verlet kicks each particle by F_n dt/2 on both sides of a step,
// so v_{n+1} - v_n = (F_n + F_{n+1}) dt / 2m exactly, and the kinetic energy at whole
// steps changes by the trapezoid rule's work of the forces less a boundary term:
//   KE_N - KE_0 = sum_n (F_n.v_n + F_{n+1}.v_{n+1}) dt/2 - dt^2/(8m) (|F_N|^2 - |F_0|^2).
// The ledger integrates every dissipative and external power by that trapezoid rule, so
// those terms are exact up to the boundary term; the conservative ones (Hertz, the
// tangential spring, cohesion, gravity) it reads as potentials, where the scheme is
// second order and time-reversible, so their error oscillates without drifting. For a
// linear spring of frequency w both parts together are bounded by (w dt)^2/4 of the
// energy in the spring (the boundary term dt^2 F^2/8m is exactly that at its peak). A
// Hertz contact is stiffest at its deepest, k = 3/2 kn sqrt(R* d_max), so the bound is
//   |residual| <= (w_max dt)^2 / 4 * E,   w_max^2 = 3/2 kn sqrt(R* d_max) / m*,
// and the tests allow twice that (the nonlinear spring is not exactly the linear one).
// Halving dt must shrink the residual about fourfold (second order).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "dem/world.hpp"
#include "pour.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

namespace {

const dem::Material kSoil{"soil", 2300.0, 0.024e9, 0.3};

// A Hertz impact of reduced mass m and radius r at relative normal speed v (law kn).
struct HertzImpact {
  double d_max, duration, omega_max, energy;
};
HertzImpact hertz_impact(double kn, double r_eff, double m_eff, double v) {
  const double K = kn * std::sqrt(r_eff);
  HertzImpact h;
  h.energy = 0.5 * m_eff * v * v;
  h.d_max = std::pow(5.0 * m_eff * v * v / (4.0 * K), 0.4);
  h.duration = 2.0 * std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9) * h.d_max / v;
  h.omega_max = std::sqrt(1.5 * K * std::sqrt(h.d_max) / m_eff);
  return h;
}

double tolerance(const HertzImpact& h, double dt) { return 2.0 * 0.25 * std::pow(h.omega_max * dt, 2) * h.energy; }

struct Run {
  double worst_residual = 0.0;  // |residual| over every step, J
  dem::EnergyReport end;
};

// Steps until `steps`, watching the ledger's residual at every step.
Run watch(dem::World& world, std::int64_t steps) {
  Run run;
  for (std::int64_t s = 0; s < steps; ++s) {
    const dem::StepStatus status = world.step();
    if (!status.ok()) FAIL(status.message);
    run.worst_residual = std::max(run.worst_residual, std::abs(world.energy()->residual()));
  }
  run.end = *world.energy();
  return run;
}

// A sphere of radius r thrown at a plane wall at `angle` from its normal with speed v.
dem::SceneDesc wall_impact(const dem::ContactLaw& law, double r, double v, double angle_deg, double dt,
                           const Vec3& spin = Vec3::Zero()) {
  dem::SceneDesc d = fixtures::soil_scene(law, dt);
  const double a = angle_deg * M_PI / 180.0;
  d.spheres.push_back({Vec3(0, 0, r + 1e-6), Vec3(v * std::sin(a), 0, -v * std::cos(a)), spin, r, 0, false});
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  d.numerics.energy_ledger = true;
  return d;
}

}  // namespace

TEST_CASE("an elastic head-on impact: the ledger closes within Verlet's bound at every step",
          "[engine][energy]") {
  const double r = 2e-3, v = 0.5;
  const dem::ContactLaw law = fixtures::elastic_law();
  const double m = fixtures::sphere_mass(kSoil.density, r);
  const HertzImpact h = hertz_impact(law.kn, 0.5 * r, 0.5 * m, 2 * v);
  for (const double steps_per_contact : {25.0, 100.0}) {
    const double dt = h.duration / steps_per_contact;
    dem::SceneDesc d = fixtures::soil_scene(law, dt);
    d.spheres.push_back({Vec3(-r - 1e-6, 0, 0), Vec3(v, 0, 0), Vec3::Zero(), r, 0, false});
    d.spheres.push_back({Vec3(r + 1e-6, 0, 0), Vec3(-v, 0, 0), Vec3::Zero(), r, 0, false});
    d.numerics.energy_ledger = true;
    dem::World world(d, 1);
    const double e0 = world.energy()->kinetic();
    CHECK(e0 == Approx(h.energy).epsilon(1e-12));
    // at the deepest point the kinetic energy is in the Hertz spring: 2/5 K d_max^{5/2}
    double most_stored = 0.0;
    Run run;
    for (int s = 0; s < 2 * steps_per_contact; ++s) {
      const Run one = watch(world, 1);
      run.worst_residual = std::max(run.worst_residual, one.worst_residual);
      most_stored = std::max(most_stored, one.end.normal_elastic);
      run.end = one.end;
    }
    INFO(steps_per_contact << " steps per contact: worst residual " << run.worst_residual << " J of " << e0);
    CHECK(run.worst_residual <= tolerance(h, dt));
    CHECK(most_stored == Approx(h.energy).epsilon(std::pow(M_PI / steps_per_contact, 2)));
    CHECK(run.end.stored() == 0.0);  // apart again
    CHECK(run.end.kinetic() == Approx(e0).epsilon(tolerance(h, dt) / e0));
    CHECK(run.end.dissipated() == 0.0);
  }
}

TEST_CASE("restitution damping dissipates 1 - e^2 of a head-on impact's energy", "[engine][energy]") {
  for (const double e : {0.3, 0.8}) {
    dem::ContactLaw law = fixtures::elastic_law();
    law.damping = dem::DampingModel::kRestitution;
    law.restitution = e;
    const double r = 3e-3, v = 0.4, m = fixtures::sphere_mass(kSoil.density, r);
    const HertzImpact h = hertz_impact(law.kn, r, m, v);
    const double dt = h.duration / 200;
    dem::SceneDesc d = wall_impact(law, r, v, 0.0, dt);
    dem::World world(d, 1);
    const Run run = watch(world, 400);
    INFO("e = " << e << ": residual " << run.end.residual() << " J, worst " << run.worst_residual);
    // the restitution model is solved for e (dem::restitution_damping_coefficient)
    CHECK(run.end.account.normal_damping == Approx((1 - e * e) * h.energy).epsilon(4e-3));
    CHECK(run.worst_residual <= tolerance(h, dt));
  }
}

TEST_CASE("grazing impacts with friction: sliding takes what the sphere loses, the ledger closes at second order",
          "[engine][energy]") {
  const double r = 3e-3, v = 0.5;
  for (const double mu : {0.1, 0.5}) {
    for (const double angle : {45.0, 80.0}) {
      dem::ContactLaw law = fixtures::elastic_law(mu);
      const double m = fixtures::sphere_mass(kSoil.density, r);
      const HertzImpact h = hertz_impact(law.kn, r, m, v * std::cos(angle * M_PI / 180.0));
      double worst[2];
      for (int refine = 0; refine < 2; ++refine) {
        const double dt = h.duration / (40.0 * (1 << refine));
        dem::World world(wall_impact(law, r, v, angle, dt), 1);
        const Run run = watch(world, static_cast<std::int64_t>(3 * h.duration / dt));
        INFO("mu " << mu << ", " << angle << " degrees, dt = t_c/" << 40 * (1 << refine) << ": " << run.end.account.sliding
                   << " J slid, residual " << run.end.residual() << " J, worst " << run.worst_residual << " J");
        CHECK(run.end.account.sliding > 0.0);
        CHECK(run.end.stored() == 0.0);
        CHECK(run.worst_residual <= tolerance(h, dt));
        // no energy from nowhere: what it has left is at most what it came with
        CHECK(run.end.kinetic() <= 0.5 * m * v * v);
        worst[refine] = run.worst_residual;
      }
      INFO("mu " << mu << ", " << angle << " degrees: halving dt shrinks the worst residual " << worst[0] / worst[1]
                 << " times");
      CHECK(worst[0] / worst[1] > 3.0);
    }
  }
}

namespace {

// A sphere on a plane at its resting overlap, starting at v0 without spin (sliding) or
// rolling at v0 (v0 = R w): what the ledger's terms must be, analytically.
dem::World on_a_plane(const dem::ContactLaw& law, double r, double v0, double spin) {
  dem::SceneDesc d = fixtures::soil_scene(law, 5e-7);
  d.gravity = Vec3(0, 0, -9.81);
  const double m = fixtures::sphere_mass(kSoil.density, r);
  const double d0 = std::pow(m * 9.81 / (law.kn * std::sqrt(r)), 2.0 / 3.0);
  d.spheres.push_back({Vec3(0, 0, r - d0), Vec3(v0, 0, 0), Vec3(0, spin, 0), r, 0, false});
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  d.numerics.energy_ledger = true;
  return dem::World(d, 1);
}

dem::ContactLaw quiet_law(double mu, double mu_r) {
  dem::ContactLaw law = fixtures::elastic_law(mu);
  law.damping = dem::DampingModel::kRestitution;  // quiets the normal oscillation
  law.restitution = 0.3;
  law.mu_r = mu_r;
  return law;
}

}  // namespace

TEST_CASE("a sphere sliding into rolling: Coulomb sliding takes 2/7 of its energy", "[engine][energy]") {
  // friction mu m g slows it and spins it up until v = R w = 5/7 v0 (t = 2 v0 / (7 mu g)):
  // kinetic energy 5/7 of the start's is left, 2/7 went into sliding
  const double r = 3e-3, v0 = 0.2, mu = 0.4, m = fixtures::sphere_mass(kSoil.density, r);
  dem::World world = on_a_plane(quiet_law(mu, 0.0), r, v0, 0.0);
  const double e0 = 0.5 * m * v0 * v0;
  const Run run = watch(world, static_cast<std::int64_t>(1.5 * 2.0 * v0 / (7.0 * mu * 9.81) / 5e-7));
  INFO(run.end.account.sliding << " J slid of " << e0 << " J; damping " << run.end.account.tangential_damping
                               << " J; residual " << run.end.residual());
  // the contact sticks and slips by turns at its start (the dashpots' share)
  CHECK(run.end.dissipated() == Approx(2.0 / 7.0 * e0).epsilon(2e-3));
  CHECK(run.end.account.sliding > 0.9 * run.end.dissipated());
  CHECK(run.end.kinetic() == Approx(5.0 / 7.0 * e0).epsilon(5e-3));
  CHECK(run.worst_residual < 1e-5 * e0);
}

TEST_CASE("a sphere rolling to rest: rolling resistance takes all its energy", "[engine][energy]") {
  // rolling without slip on a plane against eq. 6's torque mu_r m g R, it stops after
  // t = 7 v0 / (5 mu_r g): all of its 7/10 m v0^2 went into rolling resistance
  const double r = 3e-3, v0 = 0.05, mu_r = 0.3, m = fixtures::sphere_mass(kSoil.density, r);
  dem::World world = on_a_plane(quiet_law(0.75, mu_r), r, v0, v0 / r);
  const double e0 = 0.7 * m * v0 * v0;
  const Run run = watch(world, static_cast<std::int64_t>(1.1 * 7.0 * v0 / (5.0 * mu_r * 9.81) / 5e-7));
  INFO(run.end.account.rolling << " J rolled away of " << e0 << " J, " << run.end.account.sliding
                               << " J slid; residual " << run.end.residual());
  CHECK(run.end.kinetic() < 1e-4 * e0);
  CHECK(run.end.account.rolling == Approx(e0).epsilon(0.01));
  CHECK(run.worst_residual < 1e-5 * e0);
}

TEST_CASE("a cohesive impact stores negative energy in the contact and gives back all it took", "[engine][energy]") {
  dem::ContactLaw law = fixtures::elastic_law();
  law.kc = 5e4;
  const double r = 3e-3, v = 0.3, m = fixtures::sphere_mass(kSoil.density, r);
  const HertzImpact h = hertz_impact(law.kn, r, m, v);
  const double dt = h.duration / 200;
  dem::World world(wall_impact(law, r, v, 0.0, dt), 1);
  REQUIRE(world.scene().effects.cohesion);
  double least_cohesive = 0.0;
  double worst = 0.0;
  for (int s = 0; s < 600; ++s) {
    const Run one = watch(world, 1);
    least_cohesive = std::min(least_cohesive, one.end.cohesive);
    worst = std::max(worst, one.worst_residual);
  }
  INFO("cohesion held " << least_cohesive << " J at most; worst residual " << worst << " J");
  CHECK(least_cohesive < -1e-3 * h.energy);
  CHECK(worst <= tolerance(h, dt));
  const dem::EnergyReport end = *world.energy();
  CHECK(end.stored() == 0.0);  // it came free (kc here is too weak to hold it)
  CHECK(end.kinetic() <= h.energy + tolerance(h, dt));  // cohesion is conservative: no energy from it
}

TEST_CASE("a wall moving into a sphere does the work the sphere and the contact take", "[engine][energy]") {
  dem::ContactLaw law = fixtures::elastic_law(0.3);
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.6;
  const double r = 3e-3, m = fixtures::sphere_mass(kSoil.density, r);
  const HertzImpact h = hertz_impact(law.kn, r, m, 0.2);
  const double dt = h.duration / 200;
  dem::SceneDesc d = fixtures::soil_scene(law, dt);
  d.spheres.push_back({Vec3(0, 0, r + 1e-5), Vec3(0.05, 0, 0), Vec3::Zero(), r, 0, false});
  // a floor coming up at 0.2 m/s while sliding sideways at 0.1 m/s
  d.walls.push_back({"piston", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3(0.1, 0, 0.2), std::nullopt});
  d.numerics.energy_ledger = true;
  dem::World world(d, 1);
  const Run run = watch(world, 1000);
  INFO("wall work " << run.end.account.wall_work << " J, kinetic " << run.end.kinetic() << " J, dissipated "
                    << run.end.dissipated() << " J, residual " << run.end.residual());
  CHECK(run.end.account.wall_work > run.end.kinetic() - 0.5 * m * 0.05 * 0.05);
  CHECK(run.worst_residual <= tolerance(h, dt));
}

TEST_CASE("a body's external torque does the work its rotation takes", "[engine][energy][body]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-4);
  dem::BodyDesc bar = fixtures::clump_row(3, Vec3(0, 0, 0), 0.01, 0.004, 0.05, Vec3(1e-6, 2e-6, 2e-6));
  bar.locks.rotation = {true, false, true};
  d.bodies.push_back(bar);
  d.numerics.energy_ledger = true;
  dem::World world(d, 1);
  world.set_controller([](const dem::Scene&, dem::State& st) {
    st.bodies[0].external_torque = Vec3(0, 1e-4, 0);
    st.bodies[0].external_force = Vec3(1e-3, 0, 0);
  });
  const Run run = watch(world, 1000);
  // constant inputs for 0.1 s: w = T t / I, v = F t / m, so the work is (T t)^2/2I + (F t)^2/2m
  const double t = 0.1;
  CHECK(run.end.account.body_work == Approx(std::pow(1e-4 * t, 2) / 4e-6 + std::pow(1e-3 * t, 2) / 0.1).epsilon(1e-9));
  CHECK(std::abs(run.end.residual()) < 1e-12 * run.end.kinetic());
}

TEST_CASE("the ledger changes no bit of a trajectory, with either evaluator and threads", "[engine][energy]") {
  // the paper's soil poured with cohesion and rolling onto a floor, a clump landing on it
  for (const dem::ContactKernel kernel : {dem::ContactKernel::kVector, dem::ContactKernel::kScalar}) {
    for (const int threads : {1, 2}) {
      dem::SceneDesc d = fixtures::poured_block(3, 10);
      d.numerics.contact_kernel = kernel;
      double top = 0.0;
      for (const auto& s : d.spheres) top = std::max(top, s.position.z());
      d.bodies.push_back(
          fixtures::clump_row(3, Vec3(0.006, 0.0125, top + 0.012), 0.005, 0.004, 0.02, Vec3(2e-6, 5e-6, 5e-6)));
      dem::World off(d, threads);
      d.numerics.energy_ledger = true;
      dem::World on(d, threads);
      const dem::StepStatus a = off.run(1500), b = on.run(1500);
      INFO(a.message);
      REQUIRE(a.ok());
      REQUIRE(b.ok());
      INFO("threads " << threads);
      CHECK(on.state_hash() == off.state_hash());
      CHECK_FALSE(off.energy());
      REQUIRE(on.energy());
      const dem::EnergyReport e = *on.energy();
      INFO("poured block: residual " << e.residual() << " J of " << e.scale() << " J exchanged");
      CHECK(std::abs(e.residual()) < 1e-3 * e.scale());
    }
  }
}

TEST_CASE("a checkpoint carries the ledger: a resumed one goes on as if uninterrupted", "[engine][energy]") {
  dem::SceneDesc d = fixtures::poured_block(4, 8);
  d.numerics.energy_ledger = true;
  dem::World whole(d, 1);
  REQUIRE(whole.run(800).ok());
  const dem::Checkpoint c = whole.save_checkpoint();
  REQUIRE(whole.run(700).ok());
  dem::World resumed(d, 1);
  resumed.load_checkpoint(c);
  REQUIRE(resumed.run(700).ok());
  CHECK(resumed.state_hash() == whole.state_hash());
  const auto a = whole.energy()->lines(), b = resumed.energy()->lines();
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].first);
    CHECK(a[k].second == b[k].second);
  }
}
