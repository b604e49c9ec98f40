// Compiling a scene decides its effects from what can actually meet; a scene can
// switch effects off; the compiled scene reports them.
#include <catch2/catch.hpp>

#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;
using Catch::Matchers::Contains;

namespace {
dem::BodyDesc one_member_body(int material) {
  dem::BodyDesc b;
  b.name = "wheel";
  b.member_positions = {Vec3(0, 0, 0.05)};
  b.member_radii = {5e-3};
  b.material = material;
  b.center_of_mass = Vec3(0, 0, 0.05);
  return b;
}
}  // namespace

TEST_CASE("the paper soil needs cohesion and rolling, and switched off they are gone",
          "[engine][effects]") {
  dem::SceneDesc d = fixtures::soil_scene(dem::ContactLaw{}, 1e-5);  // Table 2 soil-soil
  d.spheres.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  {
    dem::World w(d, 1);
    CHECK(w.scene().effects.cohesion);
    CHECK(w.scene().effects.rolling);
    CHECK_FALSE(w.scene().effects.restitution_damping);
    CHECK_THAT(w.scene().effects.describe(), Contains("cohesion_sjkr") && Contains("rolling_cdt"));
  }
  d.effects.allow_rolling = false;
  d.effects.allow_cohesion = false;
  dem::World w(d, 1);
  CHECK_FALSE(w.scene().effects.cohesion);
  CHECK_FALSE(w.scene().effects.rolling);
  CHECK(w.scene().pair(0, 0).kc == 0.0);  // the kernel could not apply it even if asked
  CHECK(w.scene().pair(0, 0).mu_r == 0.0);
}

TEST_CASE("an effect only pairs that never meet would need stays off", "[engine][effects]") {
  // soil without cohesion; the wheel material is cohesive with itself only, and
  // members of a body never touch each other, so no contact can be cohesive
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(0.75), 1e-5);
  const int wheel = d.add_material({"wheel", 7800.0, 0.024e9, 0.3});
  dem::ContactLaw sticky = fixtures::elastic_law(0.1);
  sticky.kc = 5000.0;
  d.set_pair_law(wheel, wheel, sticky);
  d.set_pair_law(0, wheel, fixtures::elastic_law(0.1));
  d.spheres.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  d.bodies.push_back(one_member_body(wheel));
  dem::World w(d, 1);
  CHECK_FALSE(w.scene().effects.cohesion);
  CHECK_FALSE(w.scene().effects.rolling);
  CHECK(w.scene().effects.bodies);
  // the wheel-soil row turning cohesive turns the effect on
  d.set_pair_law(0, wheel, sticky);
  CHECK(dem::World(d, 1).scene().effects.cohesion);
}

TEST_CASE("periodic axes, walls, frozen particles and gravity are reported", "[engine][effects]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  d.periodic = {true, true, false};
  d.gravity = Vec3(0, 0, -9.81);
  d.spheres.push_back({Vec3(0, 0, 0.01), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(0, 0, 0.0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, true});
  d.walls.push_back({"floor", Vec3(0, 0, -0.05), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  const dem::Effects fx = dem::World(d, 1).scene().effects;
  CHECK(fx.periodic[0]);
  CHECK(fx.periodic[1]);
  CHECK_FALSE(fx.periodic[2]);
  CHECK(fx.walls);
  CHECK(fx.frozen);
  CHECK(fx.gravity);
  CHECK_FALSE(fx.bodies);
  CHECK_THAT(fx.describe(), Contains("periodic_xy") && Contains("walls") && Contains("frozen") &&
                                Contains("gravity") && !Contains("cohesion"));
}

TEST_CASE("a scene mixing both damping forms is refused", "[engine][effects]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  const int other = d.add_material({"other", 2300.0, 0.024e9, 0.3});
  dem::ContactLaw bouncy = fixtures::elastic_law();
  bouncy.damping = dem::DampingModel::kRestitution;
  bouncy.restitution = 0.5;
  d.set_pair_law(0, other, bouncy);
  d.spheres.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(0.02, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, other, false});
  CHECK_THROWS_WITH(dem::World(d, 1), Contains("one damping form"));
}
