// Walls: a servoed lid holds its target pressure on a poured block; a rigid clump
// resting on frozen spheres carries its weight through its members.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/world.hpp"
#include "pour.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

TEST_CASE("a servoed lid compacts a block and holds 5 kPa", "[engine][walls]") {
  dem::SceneDesc d = fixtures::poured_block(5, 6);  // 54 spheres, 25 mm x 25 mm
  const double area = 0.025 * 0.025, pressure = 5000.0;
  dem::PlaneWallDesc lid;
  lid.name = "lid";
  lid.point = Vec3(0, 0, 0.052);  // just above the lattice the block falls from
  lid.normal = -Vec3::UnitZ();
  lid.servo = dem::PressureServo{pressure, area, 0.1, 1.0, 2e-3};
  d.walls.push_back(lid);
  dem::World world(d, 1);
  REQUIRE(world.run(20000).ok());  // 0.6 s: the lid comes down and the block settles
  // then the lid force, averaged over 0.15 s, is the target
  double mean_force = 0.0, max_lid_speed = 0.0;
  const int samples = 5000;
  for (int s = 0; s < samples; ++s) {
    REQUIRE(world.step().ok());
    mean_force += world.state().walls[1].normal_force / samples;
    max_lid_speed = std::max(max_lid_speed, world.state().walls[1].velocity.norm());
  }
  CHECK(mean_force == Approx(pressure * area).epsilon(0.02));
  CHECK(max_lid_speed < 0.01);  // it holds rather than hunts
  CHECK(world.state().walls[1].point.z() < 0.03);  // it moved down onto the block
}

TEST_CASE("a clump resting on frozen spheres carries its weight through its members",
          "[engine][walls][body]") {
  dem::ContactLaw law = fixtures::elastic_law(0.5);
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.3;
  dem::SceneDesc d = fixtures::soil_scene(law, 2e-6);
  d.gravity = Vec3(0, 0, -9.81);
  const double r = 2e-3;
  for (int ix = 0; ix < 8; ++ix)  // a frozen floor of touching spheres
    for (int iy = 0; iy < 8; ++iy)
      d.spheres.push_back({Vec3((ix - 3.5) * 2 * r, (iy - 3.5) * 2 * r, 0), Vec3::Zero(), Vec3::Zero(), r, 0, true});
  dem::BodyDesc clump;  // four members in a square, 1 mm above the floor
  clump.name = "clump";
  const double h = 2 * r + 1e-3;
  for (const auto& [x, y] : {std::pair{-r, -r}, {r, -r}, {-r, r}, {r, r}}) {
    clump.member_positions.push_back(Vec3(x, y, h));
    clump.member_radii.push_back(r);
  }
  clump.center_of_mass = Vec3(0, 0, h);
  clump.mass = 2e-3;
  clump.inertia = Vec3(4e-9, 4e-9, 8e-9).asDiagonal();
  d.bodies.push_back(clump);
  dem::World world(d, 1);
  REQUIRE(world.run(100000).ok());  // 0.2 s: it lands and settles
  const dem::BodyState& b = world.state().bodies[0];
  CHECK(b.velocity.norm() < 1e-4);
  CHECK(b.contact_force.z() == Approx(clump.mass * 9.81).epsilon(0.01));
  CHECK(b.contacts >= 4);
  CHECK(b.position.z() < h);  // it came down onto the floor
}
