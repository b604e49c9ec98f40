// Neighbour search: periodic images, history across rebuilds, members near soil.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "dem/contact_batch.hpp"
#include "dem/world.hpp"
#include "scene_fixtures.hpp"

using dem::Vec3;

TEST_CASE("spheres touch across a periodic boundary and nowhere else", "[engine][neighbors]") {
  dem::ContactLaw law = fixtures::elastic_law();
  dem::SceneDesc d = fixtures::soil_scene(law);
  d.domain = {Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02)};
  const double r = 1e-3;
  // 0.5 mm from either x face: 1 mm apart through the boundary, overlap 1 mm
  d.spheres.push_back({Vec3(0.0005, 0.01, 0.01), Vec3::Zero(), Vec3::Zero(), r, 0, false});
  d.spheres.push_back({Vec3(0.0195, 0.01, 0.01), Vec3::Zero(), Vec3::Zero(), r, 0, false});
  SECTION("periodic in x") {
    d.periodic = {true, false, false};
    dem::World world(d, 1);
    const double overlap = 1e-3, r_eff = 0.5 * r;
    const double hertz = law.kn * std::sqrt(r_eff * overlap) * overlap;
    const int near_lo = world.state().position[0].x() < 0.01 ? 0 : 1;
    CHECK(world.state().force[near_lo].x() == Approx(hertz).epsilon(1e-12));
    CHECK(world.state().force[1 - near_lo].x() == Approx(-hertz).epsilon(1e-12));
    CHECK(world.scene().effects.periodic[0]);
  }
  SECTION("not periodic") {
    dem::World world(d, 1);
    CHECK(world.state().force[0].norm() == 0.0);
    CHECK(world.last_contacts().contacts == 0);
  }
}

TEST_CASE("a sphere crossing a periodic face is wrapped and keeps colliding elastically",
          "[engine][neighbors]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 2e-7);
  d.domain = {Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02)};
  d.periodic = {true, true, false};
  const double r = 1e-3;
  // the fast one leaves through x = 0.02 and meets the slow one from behind x = 0
  d.spheres.push_back({Vec3(0.0195, 0.01, 0.01), Vec3(0.8, 0, 0), Vec3::Zero(), r, 0, false});
  d.spheres.push_back({Vec3(0.0025, 0.01, 0.01), Vec3(-0.2, 0, 0), Vec3::Zero(), r, 0, false});
  dem::World world(d, 1);
  const int fast = world.state().velocity[0].x() > 0 ? 0 : 1;
  const double energy0 = world.sphere_kinetic_energy();
  bool collided = false;
  for (int s = 0; s < 8000; ++s) {
    REQUIRE(world.step().ok());
    collided |= world.last_contacts().contacts > 0;
  }
  CHECK(collided);
  CHECK(world.state().position[fast].x() < 0.01);  // wrapped to the low side
  // equal masses, elastic, head-on: the velocities swap
  CHECK(world.state().velocity[fast].x() == Approx(-0.2).epsilon(1e-4));
  CHECK(world.state().velocity[1 - fast].x() == Approx(0.8).epsilon(1e-4));
  CHECK(world.sphere_kinetic_energy() == Approx(energy0).epsilon(1e-6));
}

namespace {
// A small random heap of paper-material spheres on a floor, with a chosen skin.
dem::SceneDesc heap(double skin) {
  dem::ContactLaw law;  // the paper's soil-soil row
  dem::SceneDesc d = fixtures::soil_scene(law, 2e-5);
  d.gravity = Vec3(0, 0, -9.81);
  d.domain = {Vec3(-0.05, -0.05, -0.01), Vec3(0.05, 0.05, 0.2)};
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> diam(4e-3, 8e-3), jitter(-5e-4, 5e-4);
  for (int k = 0; k < 64; ++k) {
    const Vec3 x(0.0105 * (k % 4) + jitter(rng), 0.0105 * ((k / 4) % 4) + jitter(rng), 0.005 + 0.0105 * (k / 16));
    d.spheres.push_back({x, Vec3::Zero(), Vec3::Zero(), 0.5 * diam(rng), 0, false});
  }
  d.numerics.skin = skin;
  return d;
}
}  // namespace

TEST_CASE("tangential history survives list rebuilds: the skin does not change the result",
          "[engine][neighbors]") {
  // A thin skin rebuilds often, a thick one rarely; if history were lost or a
  // contact missed, trajectories would differ. Touching pairs are summed in the
  // same order either way, so the two runs must agree bit for bit.
  dem::World thin(heap(1e-4), 1), thick(heap(4e-3), 1);
  REQUIRE(thin.run(5000).ok());
  REQUIRE(thick.run(5000).ok());
  CHECK(thin.neighbors().builds > 5 * thick.neighbors().builds);
  double worst = 0.0;
  for (int i = 0; i < thin.scene().sphere_count; ++i)
    worst = std::max(worst, (thin.state().position[i] - thick.state().position[i]).norm());
  CHECK(worst == 0.0);
}

TEST_CASE("only body members near spheres are active", "[engine][neighbors]") {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(0.5), 1e-5);
  d.spheres.push_back({Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 0, true});
  dem::BodyDesc rod;
  rod.name = "rod";
  for (int k = 0; k < 50; ++k) {  // members from z = 4.5 mm upwards, 2 mm apart
    rod.member_positions.push_back(Vec3(0, 0, 4.5e-3 + 2e-3 * k));
    rod.member_radii.push_back(2e-3);
  }
  rod.center_of_mass = Vec3(0, 0, 4.5e-3 + 49e-3);
  rod.mass = 0.05;
  rod.inertia = Vec3(1e-5, 1e-5, 1e-7).asDiagonal();
  rod.gravity = false;
  d.bodies.push_back(rod);
  dem::World world(d, 1);
  const auto& active = world.neighbors().active_members[0];
  // reach = r_sphere + r_member + skin = 4 mm + skin: the lowest member (4.5 mm) is
  // in, members 4 mm further up cannot be
  REQUIRE(!active.empty());
  CHECK(active.size() <= 2);
  CHECK(world.scene().source_index[active.front()] == 0);
}

TEST_CASE("the sphere list holds every pair within reach once, and none of two held spheres",
          "[engine][neighbors]") {
  // held spheres (frozen here, asleep alike) do not search: their pairs come from their
  // awake partners' searches, and must be exactly what a search of their own would give.
  // A periodic box 1 or 2 cells wide (of ~3 mm) has cells that neighbour each other both
  // ways, 3 wide wraps both neighbours; and every SIMD target's candidate filter must
  // find the same pairs as a search of all.
  const double width = GENERATE(0.03, 0.0095, 0.0075, 0.004);
  const char* target = GENERATE("AVX3", "AVX2", "SSE4", "EMU128");
  struct TargetLimit {  // undone however the test ends
    explicit TargetLimit(const char* best) { REQUIRE(dem::limit_simd_target(best)); }
    ~TargetLimit() { dem::allow_every_simd_target(); }
  } limit(target);
  INFO("box " << width << " m wide in x, periodic in x and y, candidate filter on " << dem::simd_target_name()
              << " (at best " << target << ")");
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(), 1e-6);
  d.domain = {Vec3(0, 0, 0), Vec3(width, 0.03, 0.03)};
  d.periodic = {true, true, false};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> along(0.0, width), across(0.0, 0.03), at(0.002, 0.028), size(0.6e-3, 1.2e-3);
  std::bernoulli_distribution held(0.4);
  const int count = static_cast<int>(900 * width / 0.03) + 100;
  for (int k = 0; k < count; ++k)
    d.spheres.push_back({Vec3(along(rng), across(rng), at(rng)), Vec3::Zero(), Vec3::Zero(), size(rng), 0, held(rng)});
  const dem::World world(d, 2);
  const dem::Scene& sc = world.scene();
  const dem::NeighborSearch& nb = world.neighbors();
  const dem::State& st = world.state();
  const int n = sc.sphere_count;
  std::vector<std::pair<int, int>> listed, expected;
  const dem::PairList& list = nb.sphere_pairs;
  REQUIRE(list.rows() == n);
  for (int r = 0; r < list.rows(); ++r)
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) {
      CHECK(list.partner[k] > list.row_particle[r]);
      if (k > list.offsets[r]) CHECK(list.partner[k] > list.partner[k - 1]);
      listed.emplace_back(list.row_particle[r], list.partner[k]);
    }
  std::vector<bool> paired(n, false);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (dem::held(st.motion[i]) && dem::held(st.motion[j])) continue;
      const double reach = sc.radius[i] + sc.numerics.skin + sc.radius[j];
      if (nb.wrap.distance_sq(world.state().position[i], world.state().position[j]) < reach * reach) {
        expected.emplace_back(i, j);
        paired[i] = paired[j] = true;
      }
    }
  REQUIRE(expected.size() > static_cast<size_t>(n) / 2);  // enough pairs, many with a held sphere first
  CHECK(listed == expected);
  // the active spheres: every free one, and the held ones with a pair
  std::vector<int> active;
  for (int i = 0; i < n; ++i)
    if (!dem::held(st.motion[i]) || paired[i]) active.push_back(i);
  CHECK(nb.active_spheres == active);
  CHECK(active.size() < static_cast<size_t>(n));
}

TEST_CASE("a rebuild gives the same lists and carried histories at any thread count", "[engine][neighbors]") {
  // more rows than one chunk of the parallel build (512) in both lists' worth of work,
  // periodic in x and y, a third of the spheres held, a clump lying on them, histories
  // from 300 steps of moving grains
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law(0.5), 1e-6);
  const double spacing = 2.4e-3;
  d.domain = {Vec3(0, 0, -0.02), Vec3(15 * spacing, 15 * spacing, 0.06)};
  d.periodic = {true, true, false};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.2e-3, 0.2e-3), size(0.9e-3, 1.2e-3), speed(-0.2, 0.2);
  std::bernoulli_distribution held(0.3);
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 14; ++k)
        d.spheres.push_back({Vec3((i + 0.5) * spacing + jitter(rng), (j + 0.5) * spacing + jitter(rng),
                                  (k + 0.5) * spacing + jitter(rng)),
                             Vec3(speed(rng), speed(rng), speed(rng)), Vec3::Zero(), size(rng), 0, held(rng)});
  d.bodies.push_back(fixtures::clump_row(12, Vec3(0.004, 0.02, 14 * spacing + 0.8e-3), 2.5e-3, 1.2e-3, 0.01,
                                         Vec3(1e-7, 1e-7, 1e-7)));
  d.bodies.back().gravity = false;
  dem::World world(d, 1);
  for (int s = 0; s < 300; ++s) {
    const dem::StepStatus status = world.step();
    INFO(status.message);
    REQUIRE(status.ok());
  }
  REQUIRE(world.neighbors().builds > 1);
  const auto touching = [](const std::vector<Vec3>& history) {
    return std::count_if(history.begin(), history.end(), [](const Vec3& h) { return h.squaredNorm() > 0.0; });
  };
  REQUIRE(touching(world.state().history.sphere_pairs) > 100);

  // every sphere moved by the same small random shift, so pairs come and go at the rebuild
  dem::State moved = world.state();
  std::uniform_real_distribution<double> nudge(-0.4e-3, 0.4e-3);
  for (int i = 0; i < world.scene().sphere_count; ++i) moved.position[i] += Vec3(nudge(rng), nudge(rng), nudge(rng));
  const auto rebuilt = [&](int threads) {
    std::pair<dem::NeighborSearch, dem::State> out{world.neighbors(), moved};
    out.first.build(world.scene(), out.second, threads);
    return out;
  };
  const auto [ref, ref_state] = rebuilt(1);
  REQUIRE(ref.sphere_pairs.rows() > 2 * 512);
  REQUIRE(ref.member_pairs.rows() > 0);
  const auto kept = touching(ref_state.history.sphere_pairs);
  CHECK(kept > 0);
  CHECK(kept < touching(world.state().history.sphere_pairs) + 50);
  for (const int threads : {2, 3, 5}) {
    INFO(threads << " threads");
    const auto [nb, st] = rebuilt(threads);
    for (const auto& [a, b] : {std::pair{&nb.sphere_pairs, &ref.sphere_pairs}, {&nb.member_pairs, &ref.member_pairs}}) {
      CHECK(a->row_particle == b->row_particle);
      CHECK(a->offsets == b->offsets);
      CHECK(a->partner == b->partner);
      CHECK(a->image == b->image);
    }
    CHECK(st.history.sphere_pairs == ref_state.history.sphere_pairs);
    CHECK(st.history.member_pairs == ref_state.history.member_pairs);
    CHECK(nb.active_spheres == ref.active_spheres);
    CHECK(st.position == ref_state.position);
  }
}
