// Stability guards, each triggered on purpose: the time-step limit at compile
// time, and non-finite values, excessive overlap and leaving the domain while stepping.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;
using Catch::Matchers::Contains;

TEST_CASE("a time step above the allowed fraction of the Rayleigh time is refused",
          "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(dem::ContactLaw{}, 5e-5);
  d.spheres.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  // T_R(R = 2 mm) = 6.6e-5 s (PAPER.md §1): 5e-5 s is 0.76 of it, above 0.5
  const double t_r = dem::rayleigh_time(d.materials[0], 2e-3);
  CHECK(t_r == Approx(6.6e-5).epsilon(0.01));
  CHECK_THROWS_WITH(dem::World(d, 1), Contains("5e-05") && Contains("Rayleigh time") &&
                                          Contains("6.6") && Contains("0.5"));
  d.numerics.max_rayleigh_fraction = 0.8;  // a study may allow more, knowingly
  CHECK_NOTHROW(dem::World(d, 1));
  d.numerics.dt = 3e-5;  // the paper's 45 %
  d.numerics.max_rayleigh_fraction = 0.5;
  CHECK_NOTHROW(dem::World(d, 1));
}

TEST_CASE("a non-finite value stops the run and names the particle", "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law());
  d.spheres.push_back({Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(-0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  dem::World world(d, 1);
  REQUIRE(world.run(10).ok());
  world.state().velocity[1].y() = std::numeric_limits<double>::quiet_NaN();
  const dem::StepStatus s = world.step();
  CHECK(s.failed == dem::Check::kNonFinite);
  CHECK(s.particle == 1);
  CHECK(s.step == 11);
  CHECK_THAT(s.message, Contains("non-finite") && Contains("step 11") && Contains("particle 1"));
}

TEST_CASE("an overlap beyond half the smaller radius stops the run", "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law());
  // 3 mm and 2 mm spheres whose centres are 3.9 mm apart: overlap 1.1 mm = 0.55 of 2 mm
  d.spheres.push_back({Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), 3e-3, 0, false});
  d.spheres.push_back({Vec3(3.9e-3, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  dem::World world(d, 1);
  const dem::StepStatus s = world.step();
  CHECK(s.failed == dem::Check::kExcessiveOverlap);
  CHECK(s.value == Approx(0.55).epsilon(1e-3));
  CHECK(s.limit == 0.5);
  CHECK(((s.particle == 0 && s.other == 1) || (s.particle == 1 && s.other == 0)));
  CHECK_THAT(s.message, Contains("overlap with particle") && Contains("0.549"));
}

TEST_CASE("a particle leaving the domain stops the run at the step it left", "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  d.domain = {Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.1)};
  // 0.995 mm from the +x face at 1 m/s: out during step 100 (99.5 steps of 1e-5 m)
  d.spheres.push_back({Vec3(0.099005, 0, 0), Vec3(1.0, 0, 0), Vec3::Zero(), 2e-3, 0, false});
  dem::World world(d, 1);
  const dem::StepStatus s = world.run(1000);
  CHECK(s.failed == dem::Check::kLeftDomain);
  CHECK(s.step == 100);
  CHECK(s.position.x() > 0.1);
  CHECK(s.velocity.x() == Approx(1.0));
  CHECK_THAT(s.message, Contains("x = ") && Contains("outside the domain"));
}

TEST_CASE("with retire_escaped, a sphere leaving the domain is frozen and the run goes on",
          "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  d.numerics.retire_escaped = true;
  d.spheres.push_back({Vec3(0.099005, 0, 0), Vec3(1.0, 0, 0), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(0, 0, 0), Vec3(0, 0.1, 0), Vec3::Zero(), 2e-3, 0, false});
  dem::World world(d, 1);
  const int runaway = world.state().position[0].x() > 0.05 ? 0 : 1;
  REQUIRE(world.run(1000).ok());
  CHECK(world.retired_count() == 1);
  CHECK(world.state().motion[runaway] == dem::Motion::kRetired);
  CHECK(world.state().velocity[runaway].norm() == 0.0);
  const double x_retired = world.state().position[runaway].x();
  CHECK(x_retired > 0.1);
  CHECK(x_retired < 0.1 + 2e-5);  // frozen where it crossed, not flying on
  // the other one kept moving
  CHECK(world.state().position[1 - runaway].y() == Approx(0.1 * 1000 * 1e-5));
}

TEST_CASE("a description that cannot be simulated is a SceneError naming the item",
          "[engine][guards]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law());
  d.spheres.push_back({Vec3(0.5, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  CHECK_THROWS_AS(dem::World(d, 1), dem::SceneError);
  CHECK_THROWS_WITH(dem::World(d, 1), Contains("sphere 0") && Contains("outside the domain"));
  d.spheres[0] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), -1.0, 0, false};
  CHECK_THROWS_WITH(dem::World(d, 1), Contains("sphere 0 has radius"));
  d.spheres[0].radius = 1e-3;
  d.spheres[0].material = 3;
  CHECK_THROWS_WITH(dem::World(d, 1), Contains("material 3"));
}

namespace {
bool all_finite(const dem::World& world) {
  const auto finite = [](const Vec3& v) { return v.allFinite(); };
  const dem::State& st = world.state();
  for (int i = 0; i < world.scene().sphere_count; ++i)
    if (!finite(st.position[i]) || !finite(st.velocity[i]) || !finite(st.spin[i]) ||
        !finite(st.force[i]) || !finite(st.torque[i]))
      return false;
  return true;
}
}  // namespace

// A sphere retired while it still touches another infinitely heavy sphere (a frozen
// one, or one retired with it) stays in the neighbour list until the next rebuild:
// that pair has 1/m_i + 1/m_j = 0, and its contact must contribute nothing, not
// NaN (which the retired sphere's velocity then carried into every free sphere
// landing on it: a wheel run stopped on a grain falling onto the retired pile).
TEST_CASE("a sphere retired while touching a frozen or retired sphere stays finite",
          "[engine][guards]") {
  const bool with_frozen = GENERATE(true, false);
  CAPTURE(with_frozen);
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-5);
  d.numerics.retire_escaped = true;
  const double x0 = 0.1 - 5e-6;  // 5 um inside the +x face: out in the first step at 1 m/s
  // the runaway, and beside it (0.1 mm overlap) a frozen sphere or a second runaway
  d.spheres.push_back({Vec3(x0, 0, 0), Vec3(1.0, 0, 0), Vec3::Zero(), 2e-3, 0, false});
  d.spheres.push_back({Vec3(x0, -3.9e-3, 0), with_frozen ? Vec3::Zero() : Vec3(1.0, 0, 0),
                       Vec3::Zero(), 2e-3, 0, with_frozen});
  // a free sphere inside the domain touching the runaway (0.14 mm overlap), at rest
  d.spheres.push_back({Vec3(x0 - 2e-3, 3.3e-3, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, false});
  dem::World world(d, 1);
  int witness = -1;
  for (int i = 0; i < 3; ++i)
    if (world.state().position[i].x() < 0.099) witness = i;
  REQUIRE(witness >= 0);

  const dem::StepStatus first = world.step();
  REQUIRE(first.ok());
  REQUIRE(world.retired_count() == (with_frozen ? 1 : 2));
  const dem::StepStatus s = world.run(20);
  CHECK(s.message == "");
  REQUIRE(s.ok());
  CHECK(all_finite(world));
  for (int i = 0; i < 3; ++i) {
    if (i == witness) continue;
    const bool frozen = world.scene().frozen_in_description(i);
    CHECK(world.state().motion[i] == (frozen ? dem::Motion::kFrozen : dem::Motion::kRetired));
    CHECK(world.state().velocity[i].norm() == 0.0);  // frozen: neither NaN nor moving
    CHECK(world.state().spin[i].norm() == 0.0);
  }
  // the free sphere still feels the retired one: pushed away from it along -x, +y
  CHECK(world.state().velocity[witness].x() < 0.0);
  CHECK(world.state().velocity[witness].y() > 0.0);
}

namespace {

// gamma_t of the restitution form (eqs. 1 and 3): c(e) sqrt(m* kt sqrt(R* d))
double restitution_gamma_t(const dem::ContactLaw& law, double m_eff, double r_eff, double d) {
  return dem::restitution_damping_coefficient(law.restitution) * std::sqrt(m_eff * law.kt * std::sqrt(r_eff * d));
}

}  // namespace

TEST_CASE("the dashpot guard's bound, summed by hand, and the stop it makes", "[engine][guards]") {
  dem::ContactLaw law;
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = 0.3;
  dem::SceneDesc d = fixtures::soil_scene(law, 1e-6);
  const double r = 2e-3;
  // 0: free, touching 1 (frozen, 0.1 mm), 2 (free, 0.05 mm) and the floor (0.05 mm), which 2
  // touches too
  d.spheres.push_back({Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), r, 0, false});
  d.spheres.push_back({Vec3(2 * r - 1e-4, 0, 0), Vec3::Zero(), Vec3::Zero(), r, 0, true});
  d.spheres.push_back({Vec3(-(2 * r - 5e-5), 0, 0), Vec3::Zero(), Vec3::Zero(), r, 0, false});
  d.walls.push_back({"floor", Vec3(0, 0, -(r - 5e-5)), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  dem::World world(d, 1);
  // the State's order is the scene's own (frozen spheres apart): find each by its source
  int a = -1, frozen = -1, b = -1;
  for (int k = 0; k < world.scene().sphere_count; ++k)
    (world.scene().source_index[k] == 0 ? a : world.scene().source_index[k] == 1 ? frozen : b) = k;
  const double m = 2300.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double g_frozen = restitution_gamma_t(law, m, r / 2, 1e-4), g_wall = restitution_gamma_t(law, m, r, 5e-5),
               g_free = restitution_gamma_t(law, m / 2, r / 2, 5e-5);
  const double share = 3.5 * 1e-6 / m;  // 1/m + R^2/I of a solid sphere, times dt
  const double load_0 = share * (g_frozen + g_wall + g_free), load_2 = share * (g_free + g_wall);
  std::vector<double> load;

  // the worst contact is 0-2, where both spheres move: the frozen one and the wall add nothing
  dem::DashpotRate rate = dem::worst_dashpot_rate(world.scene(), world.state(), world.neighbors(), load);
  CHECK(rate.rate == Approx(load_0 + load_2).epsilon(1e-12));
  CHECK(rate.i == a);  // the more loaded side first
  CHECK(rate.j == b);
  CHECK(load[frozen] == 0.0);

  // asleep, sphere 2 keeps its mass in m* but moves nothing
  world.state().motion[b] = dem::Motion::kAsleep;
  rate = dem::worst_dashpot_rate(world.scene(), world.state(), world.neighbors(), load);
  CHECK(rate.rate == Approx(load_0).epsilon(1e-12));
  CHECK(rate.i == a);
  CHECK(load[b] == 0.0);

  // with a bound below that, the next step stops, naming both and the rate
  dem::SceneDesc strict = d;
  strict.numerics.max_dashpot_rate = 0.5 * (load_0 + load_2);
  dem::World stopped(strict, 1);
  const dem::StepStatus s = stopped.step();
  CHECK(s.failed == dem::Check::kDashpotOvershoot);
  CHECK(s.particle == a);
  CHECK(s.other == b);
  CHECK(s.value == Approx(load_0 + load_2).epsilon(1e-3));  // after one step of 1e-6 s
  CHECK_THAT(s.message, Contains("step 1") && Contains("particle " + std::to_string(a)) &&
                            Contains("particle " + std::to_string(b)) &&
                            Contains("Numerics::max_dashpot_rate"));
  // the paper's damping form never runs the check
  d.set_pair_law(0, 0, dem::ContactLaw{});
  d.numerics.max_dashpot_rate = 0.0;
  dem::World paper_form(d, 1);
  CHECK(paper_form.step().ok());
}
