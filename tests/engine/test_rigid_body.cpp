// Rigid clumps: torque-free rotation against the analytic symmetric top, locked
// degrees of freedom, member forces summed into the body.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

namespace {

dem::BodyDesc small_clump(const Vec3& centre) {
  dem::BodyDesc b;
  b.name = "clump";
  for (int k = 0; k < 4; ++k) {
    b.member_positions.push_back(centre + Vec3(0.01 * std::cos(k * M_PI / 2), 0.01 * std::sin(k * M_PI / 2), 0));
    b.member_radii.push_back(2e-3);
  }
  b.mass = 0.1;
  b.center_of_mass = centre;
  return b;
}

}  // namespace

TEST_CASE("a torque-free symmetric top precesses about its angular momentum at |L|/I1",
          "[engine][body]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-4);
  dem::BodyDesc top = small_clump(Vec3::Zero());
  const double i1 = 1e-3, i3 = 2e-3;
  top.inertia = Vec3(i1, i1, i3).asDiagonal();
  top.spin = Vec3(3.0, 0.0, 5.0);
  top.gravity = false;
  d.bodies.push_back(top);
  dem::World world(d, 1);
  const Vec3 L0 = top.inertia * top.spin;
  const dem::Quat q0 = world.state().bodies[0].orientation;
  const Vec3 axis_body = q0.conjugate() * Vec3::UnitZ();  // the body-fixed symmetry axis
  const double energy0 = 0.5 * top.spin.dot(L0);
  const int steps = 20000;  // 2 s, several precession periods
  REQUIRE(world.run(steps).ok());
  const dem::BodyState& bs = world.state().bodies[0];
  // angular momentum is the integrated variable: conserved to round-off
  CHECK((bs.angular_momentum - L0).norm() < 1e-14);
  // kinetic energy: the midpoint orientation update keeps it to O(dt^2)
  const Vec3 spin = bs.spin;
  CHECK(0.5 * spin.dot(bs.angular_momentum) == Approx(energy0).epsilon(1e-6));
  // the symmetry axis turned about L by |L| t / I1
  const double t = steps * d.numerics.dt;
  const Vec3 expected = Eigen::AngleAxisd(L0.norm() * t / i1, L0.normalized()) * Vec3::UnitZ();
  const Vec3 actual = bs.orientation * axis_body;
  CHECK(std::acos(std::min(1.0, expected.dot(actual))) < 1e-4);
}

TEST_CASE("locked degrees of freedom stay exactly locked", "[engine][body]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-4);
  d.gravity = Vec3(0, 0, -9.81);
  dem::BodyDesc wheel = small_clump(Vec3(0.01, 0.02, 0.03));
  wheel.inertia = Vec3(2e-3, 3e-3, 2e-3).asDiagonal();
  wheel.locks.translation = {true, false, false};
  wheel.locks.rotation = {true, false, true};
  wheel.velocity = Vec3(1.0, 0.0, 0.0);  // dropped: x is locked
  d.bodies.push_back(wheel);
  dem::World world(d, 1);
  world.set_controller([](const dem::Scene&, dem::State& st) {
    st.bodies[0].external_force = Vec3(5.0, 1.0, 0.0);
    st.bodies[0].external_torque = Vec3(1.0, 0.01, 3.0);
  });
  const double x0 = world.state().bodies[0].position.x();
  const dem::Quat q_start = world.state().bodies[0].orientation;
  const int steps = 1000;
  REQUIRE(world.run(steps).ok());
  const dem::BodyState& bs = world.state().bodies[0];
  CHECK(bs.position.x() == x0);  // bitwise
  CHECK(bs.velocity.x() == 0.0);
  CHECK(bs.spin.x() == 0.0);
  CHECK(bs.spin.z() == 0.0);
  // the free axes move as Newton says: spin_y = T_y t / I_yy, v_y = F_y t / m
  const double t = steps * d.numerics.dt;
  CHECK(bs.spin.y() == Approx(0.01 * t / 3e-3).epsilon(1e-9));
  CHECK(bs.velocity.y() == Approx(1.0 * t / 0.1).epsilon(1e-9));
  CHECK(bs.velocity.z() == Approx(-9.81 * t).epsilon(1e-9));
  // the orientation turned about y only, by the integrated angle (1/2) alpha t^2
  const dem::Quat rel = bs.orientation * q_start.conjugate();
  CHECK(std::abs(rel.x()) < 1e-12);
  CHECK(std::abs(rel.z()) < 1e-12);
  const double angle = 2.0 * std::atan2(std::abs(rel.y()), rel.w());
  CHECK(angle == Approx(0.5 * (0.01 / 3e-3) * t * t).epsilon(1e-3));
}
