// Contact law against analytic references: Hertz impact, restitution, Coulomb
// sliding, sjkr cohesion, cdt rolling resistance (PAPER.md §1, eqs. 1-6).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/contact_law.hpp"
#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

namespace {

// Two equal spheres approaching head-on at +-v; returns {contact time, speed ratio}.
struct Impact {
  double contact_time;
  double speed_ratio;
};
Impact head_on_impact(const dem::ContactLaw& law, double radius, double v, double dt) {
  dem::SceneDesc d = fixtures::soil_scene(law, dt);
  d.spheres.push_back({Vec3(-radius - 1e-5, 0, 0), Vec3(v, 0, 0), Vec3::Zero(), radius, 0, false});
  d.spheres.push_back({Vec3(radius + 1e-5, 0, 0), Vec3(-v, 0, 0), Vec3::Zero(), radius, 0, false});
  dem::World world(d, 1);
  int touching_steps = 0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    REQUIRE(world.step().ok());
    const bool now = world.last_contacts().contacts > 0;
    touching_steps += now ? 1 : 0;
    touched |= now;
    if (touched && !now) break;
  }
  const auto& st = world.state();
  const double v_after = st.velocity[1].x() - st.velocity[0].x();  // separation speed
  return {touching_steps * dt, v_after / (2.0 * v)};
}

}  // namespace

TEST_CASE("undamped Hertz impact lasts the analytic contact time and conserves energy",
          "[engine][contact]") {
  const double radius = 2e-3, v = 0.5;
  const dem::ContactLaw law = fixtures::elastic_law();
  // m* x'' = -K x^(3/2), K = kn sqrt(R*): t_c = 2 sqrt(pi) G(7/5)/G(9/10) x_max / v_rel
  const double m_eff = 0.5 * fixtures::sphere_mass(2300.0, radius);
  const double r_eff = 0.5 * radius;
  const double K = law.kn * std::sqrt(r_eff);
  const double v_rel = 2.0 * v;
  const double x_max = std::pow(5.0 * m_eff * v_rel * v_rel / (4.0 * K), 0.4);
  const double t_c = 2.0 * std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9) * x_max / v_rel;
  const double dt = t_c / 2000.0;
  const Impact impact = head_on_impact(law, radius, v, dt);
  // the step count resolves t_c to one step (5e-4 relative)
  CHECK(impact.contact_time == Approx(t_c).epsilon(1.5e-3));
  CHECK(impact.speed_ratio == Approx(1.0).epsilon(1e-5));
}

TEST_CASE("damping from a coefficient of restitution gives that rebound speed ratio",
          "[engine][contact]") {
  for (double e : {0.3, 0.5, 0.8, 0.95}) {
    dem::ContactLaw law = fixtures::elastic_law();
    law.damping = dem::DampingModel::kRestitution;
    law.restitution = e;
    // velocity independence is part of the model: try two impact speeds
    for (double v : {0.05, 1.0}) {
      const Impact impact = head_on_impact(law, 3e-3, v, 2e-7);
      INFO("e = " << e << ", v = " << v);
      CHECK(impact.speed_ratio == Approx(e).epsilon(2e-3));
    }
  }
}

TEST_CASE("restitution solver inverts its own forward model", "[engine][contact]") {
  for (double e : {0.1, 0.5, 0.9}) {
    const double c = dem::restitution_damping_coefficient(e);
    CHECK(dem::restitution_from_damping(c) == Approx(e).epsilon(1e-9));
  }
  CHECK(dem::restitution_damping_coefficient(1.0) == 0.0);
  CHECK_THROWS(dem::restitution_damping_coefficient(0.0));
}

TEST_CASE("a sphere sliding on a plane feels mu_c |F_n| and ends rolling at 5/7 of its speed",
          "[engine][contact]") {
  const double radius = 3e-3, mu = 0.4, v0 = 0.2, g = 9.81;
  dem::ContactLaw law = fixtures::elastic_law(mu);
  law.damping = dem::DampingModel::kRestitution;  // quiets the normal oscillation
  law.restitution = 0.3;
  dem::SceneDesc d = fixtures::soil_scene(law, 5e-7);
  d.gravity = Vec3(0, 0, -g);
  const double m = fixtures::sphere_mass(2300.0, radius);
  // start at the static overlap so the normal force is m g from the first step
  const double d0 = std::pow(m * g / (law.kn * std::sqrt(radius)), 2.0 / 3.0);
  d.spheres.push_back({Vec3(0, 0, radius - d0), Vec3(v0, 0, 0), Vec3::Zero(), radius, 0, false});
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  dem::World world(d, 1);
  // while sliding: tangential force is exactly mu times the normal force
  for (int s = 0; s < 200; ++s) REQUIRE(world.step().ok());
  const Vec3 f = world.state().force[0] - m * d.gravity;  // contact force only
  CHECK(std::abs(f.x()) == Approx(mu * f.z()).epsilon(1e-9));
  CHECK(f.x() < 0);
  // analytic: sliding decelerates at mu g until v = 5/7 v0 (Coulomb + I = 2/5 m R^2)
  const double t_slide = 2.0 * v0 / (7.0 * mu * g);
  world.run(static_cast<std::int64_t>(1.5 * t_slide / d.numerics.dt));
  const auto& st = world.state();
  CHECK(st.velocity[0].x() == Approx(5.0 / 7.0 * v0).epsilon(2e-3));
  CHECK(st.spin[0].y() * radius == Approx(st.velocity[0].x()).epsilon(3e-3));
}

TEST_CASE("a sphere on an incline below the Coulomb and rolling limits stays put",
          "[engine][contact]") {
  // tilt gravity by tan(theta) = 0.3: below mu_c = 0.5, and below mu_r = 0.9 so the
  // cdt torque (mu_r F_n R on a plane) also holds it against rolling
  const double radius = 3e-3, tilt = 0.3;
  dem::ContactLaw law = fixtures::elastic_law(0.5);
  law.mu_r = 0.9;
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.2;
  dem::SceneDesc d = fixtures::soil_scene(law, 5e-7);
  d.gravity = Vec3(9.81 * tilt, 0, -9.81) / std::sqrt(1 + tilt * tilt);
  const double m = fixtures::sphere_mass(2300.0, radius);
  const double d0 = std::pow(m * 9.81 / std::sqrt(1 + tilt * tilt) / (law.kn * std::sqrt(radius)), 2.0 / 3.0);
  d.spheres.push_back({Vec3(0, 0, radius - d0), Vec3::Zero(), Vec3::Zero(), radius, 0, false});
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  dem::World world(d, 1);
  REQUIRE(world.run(20000).ok());  // let the tangential spring take the load
  const Vec3 x1 = world.state().position[0];
  REQUIRE(world.run(100000).ok());  // 0.05 s
  const Vec3 x2 = world.state().position[0];
  // sliding at g (sin - mu cos) would travel ~2 mm in 0.05 s; it must not creep
  CHECK((x2 - x1).norm() < 1e-7);
  const Vec3 f = world.state().force[0] - m * d.gravity;
  // friction balances the pull; the cdt torque flips with the sign of a spin near zero,
  // which keeps a small ringing of the tangential spring, hence 2 %
  CHECK(f.x() == Approx(-m * d.gravity.x()).epsilon(0.02));
  CHECK(std::abs(f.x()) < 0.5 * f.z());  // well inside the Coulomb cone: sticking
}

TEST_CASE("sjkr cohesion pulls with kc times the lens-circle area", "[engine][contact]") {
  // a free sphere overlapping a frozen one, at rest, no gravity: the set-up force is
  // Hertz minus cohesion; compare with the intersection circle from plain geometry
  dem::ContactLaw law = fixtures::elastic_law(0.5);
  law.kc = 5000.0;
  dem::SceneDesc d = fixtures::soil_scene(law);
  const double ri = 3e-3, rj = 2e-3, r = 4.6e-3;  // overlap 0.4 mm
  d.spheres.push_back({Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), rj, 0, true});
  d.spheres.push_back({Vec3(0, 0, r), Vec3::Zero(), Vec3::Zero(), ri, 0, false});
  dem::World world(d, 1);
  REQUIRE(world.scene().effects.cohesion);
  // circle radius a: plane of intersection at x from sphere i's centre
  const double x = (r * r + ri * ri - rj * rj) / (2.0 * r);
  const double area = M_PI * (ri * ri - x * x);
  const double overlap = ri + rj - r;
  const double r_eff = ri * rj / (ri + rj);
  const double hertz = law.kn * std::sqrt(r_eff * overlap) * overlap;
  int free_index = world.state().motion[0] == dem::Motion::kFrozen ? 1 : 0;
  CHECK(world.state().force[free_index].z() == Approx(hertz - law.kc * area).epsilon(1e-12));
  CHECK(dem::law::sjkr_contact_area<dem::law::ScalarLanes>(r, 1.0 / r, ri, rj) == Approx(area).epsilon(1e-12));
  // switched off, the same scene has no cohesion
  d.effects.allow_cohesion = false;
  dem::World without(d, 1);
  CHECK_FALSE(without.scene().effects.cohesion);
  CHECK(without.state().force[free_index].z() == Approx(hertz).epsilon(1e-12));
}

TEST_CASE("cdt rolling resistance stops a rolling sphere at the predicted time",
          "[engine][contact]") {
  // rolling without slip on a plane with torque mu_r F_n R against the spin:
  // a = -(5/7) mu_r g, so a sphere rolling at v0 stops after t = 7 v0 / (5 mu_r g)
  const double radius = 3e-3, v0 = 0.05, g = 9.81, mu_r = 0.3;
  dem::ContactLaw law = fixtures::elastic_law(0.75);
  law.mu_r = mu_r;
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.3;
  dem::SceneDesc d = fixtures::soil_scene(law, 5e-7);
  d.gravity = Vec3(0, 0, -g);
  const double m = fixtures::sphere_mass(2300.0, radius);
  const double d0 = std::pow(m * g / (law.kn * std::sqrt(radius)), 2.0 / 3.0);
  d.spheres.push_back({Vec3(0, 0, radius - d0), Vec3(v0, 0, 0), Vec3(0, v0 / radius, 0), radius, 0, false});
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  dem::World world(d, 1);
  REQUIRE(world.scene().effects.rolling);
  const double t_stop = 7.0 * v0 / (5.0 * mu_r * g);
  double t_seen = -1.0;
  while (world.state().time < 2.0 * t_stop) {
    REQUIRE(world.step().ok());
    if (world.state().velocity[0].x() <= 0.0) {
      t_seen = world.state().time;
      break;
    }
  }
  CHECK(t_seen == Approx(t_stop).epsilon(0.01));
  // distance rolled: v0^2 / (2 a)
  const double a = 5.0 / 7.0 * mu_r * g;
  CHECK(world.state().position[0].x() == Approx(v0 * v0 / (2 * a)).epsilon(0.01));
}

TEST_CASE("the law is similar under scaling: sizes x s give forces x s^2 and torques x s^3",
          "[engine][contact]") {
  // Why a coarse base needs no coarse-graining rule (results/two_resolution_beds.md): with
  // every length x s, Hertz (kn sqrt(R* d) d), sjkr (kc x a lens area) and cdt (mu_r x
  // Hertz x R*) scale as contact forces must for the same stresses in a bed of grains s
  // times larger (so does the tangential spring, kt sqrt(R* d) x a displacement x s, which
  // the set-up evaluation leaves at zero). Damping does not; the paper's is 1e-9 of
  // critical, left out here. Two contacts of one free sphere, in the evaluation before
  // the first step: an oblique one with a frozen sphere and one with a plane wall.
  dem::ContactLaw law = fixtures::elastic_law(0.5);
  law.kc = 5000.0;
  law.mu_r = 0.9;
  struct Result {
    Vec3 force, torque;
  };
  const auto evaluate = [&](double s, bool with_floor = true) {
    dem::SceneDesc d = fixtures::soil_scene(law);
    const Vec3 n = Vec3(1, 2, 2) / 3.0;  // j to i
    const Vec3 xj(0, 0, s * 1e-3), xi = xj + s * 4.6e-3 * n;
    d.spheres.push_back({xj, Vec3::Zero(), Vec3::Zero(), s * 2e-3, 0, true});
    d.spheres.push_back({xi, Vec3::Zero(), Vec3(3, -1, 2), s * 3e-3, 0, false});
    // 0.2 mm into the floor
    if (with_floor)
      d.walls.push_back({"floor", Vec3(0, 0, xi.z() - s * 2.8e-3), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
    dem::World world(d, 1);
    REQUIRE(world.scene().effects.cohesion);
    REQUIRE(world.scene().effects.rolling);
    const int i = world.state().motion[0] == dem::Motion::kFrozen ? 1 : 0;
    return Result{world.state().force[i], world.state().torque[i]};
  };
  const Result one = evaluate(1.0), pair_only = evaluate(1.0, false);
  // both contacts act: the frozen sphere pushes along n (x > 0) and the floor adds an
  // upward push (cohesion pulls back on both)
  REQUIRE(pair_only.force.x() > 0);
  REQUIRE(one.force.z() > pair_only.force.z() + 1e-3 * one.force.norm());
  REQUIRE(one.torque.norm() > 0);
  for (double s : {2.0, 3.0}) {
    INFO("s = " << s);
    const Result big = evaluate(s);
    CHECK((big.force - s * s * one.force).norm() < 1e-12 * s * s * one.force.norm());
    CHECK((big.torque - s * s * s * one.torque).norm() < 1e-12 * s * s * s * one.torque.norm());
  }
}
