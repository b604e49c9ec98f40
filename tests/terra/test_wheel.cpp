// The paper's wheels as sphere clumps (PAPER.md §4, Table 3): member counts against the
// paper's, radii, grouser layout, neighbour spacing, mass properties, locks, resolution knob.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "dem/world.hpp"
#include "terra/paper_material.hpp"
#include "terra/wheel.hpp"

using dem::Vec3;
using terra::WheelGeometry;
using terra::WheelParams;
using terra::WheelPart;

namespace {

double axis_distance(const Vec3& p) { return std::hypot(p.x(), p.z()); }

// Nearest other member of member i, through a uniform hash grid (no O(N^2)).
class NearestMember {
 public:
  explicit NearestMember(const WheelGeometry& g, double cell) : g_(g), cell_(cell) {
    for (int i = 0; i < static_cast<int>(g.size()); ++i) cells_[key(g.positions[i], 0, 0, 0)].push_back(i);
  }
  // {distance, index}; searches the 27 cells around i (distances up to one cell are exact)
  std::pair<double, int> operator()(int i) const {
    double best = 1e300;
    int best_j = -1;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) {
          auto it = cells_.find(key(g_.positions[i], a, b, c));
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            if (j == i) continue;
            const double d = (g_.positions[j] - g_.positions[i]).norm();
            if (d < best) best = d, best_j = j;
          }
        }
    return {best, best_j};
  }

 private:
  long long key(const Vec3& p, int a, int b, int c) const {
    const auto q = [&](double x, int o) { return static_cast<long long>(std::floor(x / cell_)) + o + 100000; };
    return (q(p.x(), a) * 200000 + q(p.y(), b)) * 200000 + q(p.z(), c);
  }
  const WheelGeometry& g_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

// Depth of the MER tread's trough at mid-width: the sphere-centre arc (radius 0.219 m + R_t)
// through the edge rings at |y| = W/2 - R_t, radius r - R_t.
double concave_centre_sag(const WheelParams& p) {
  const double rt = 0.5 * p.tread_diameter, a = p.tread_radius + rt, ye = 0.5 * p.width - rt;
  return a - std::sqrt(a * a - ye * ye);
}

}  // namespace

TEST_CASE("wheel member counts are stable and within 5 % of the paper's", "[terra][wheel]") {
  const WheelGeometry ding = terra::build_wheel(WheelParams::ding());
  const WheelGeometry mer = terra::build_wheel(WheelParams::mer());
  // regression values of the default packing (hex tread, ring discs, 2-column grousers)
  CHECK(ding.counts.tread == 12495);
  CHECK(ding.counts.sides == 10188);
  CHECK(ding.counts.grousers == 65400);  // 30 grousers x 2 columns x 5 rows x 218
  CHECK(ding.counts.sidewall == 0);
  CHECK(ding.counts.total() == 88083);
  CHECK(mer.counts.tread == 8592);
  CHECK(mer.counts.sides == 3118);
  CHECK(mer.counts.grousers == 77760);  // 30 x 2 x 6 x 216
  CHECK(mer.counts.sidewall == 2871);
  CHECK(mer.counts.total() == 92341);
  CHECK(static_cast<int>(ding.size()) == ding.counts.total());
  CHECK(static_cast<int>(mer.size()) == mer.counts.total());
  // against the paper: 92,055 and 93,557 (its exact packing is not given)
  CHECK(std::abs(ding.counts.total() / 92055.0 - 1.0) < 0.05);
  CHECK(std::abs(mer.counts.total() / 93557.0 - 1.0) < 0.05);
  // the same parameters build the same wheel, bit for bit
  const WheelGeometry again = terra::build_wheel(WheelParams::mer());
  CHECK(again.positions == mer.positions);
  CHECK(again.radii == mer.radii);
}

TEST_CASE("building the paper's wheel is fast", "[terra][wheel]") {
  const auto t0 = std::chrono::steady_clock::now();
  const WheelGeometry g = terra::build_wheel(WheelParams::mer());
  const dem::BodyDesc b = terra::wheel_body(g, WheelParams::mer(), Vec3::Zero(), 1);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(b.member_positions.size() == g.size());
  CHECK(seconds < 0.5);  // ~5 ms when built optimised; generous for a loaded machine
}

TEST_CASE("wheel members lie within the expected radii and width", "[terra][wheel]") {
  const double eps = 1e-9;
  for (const WheelParams& p : {WheelParams::ding(), WheelParams::mer()}) {
    INFO(p.name);
    const WheelGeometry g = terra::build_wheel(p);
    const double rt = 0.5 * p.tread_diameter, rg = 0.5 * p.grouser_diameter;
    const double sag = p.profile == terra::TreadProfile::concave ? concave_centre_sag(p) : 0.0;
    const double face = 0.5 * p.width - rt;  // plane of the discs and the lip
    double max_outer = 0, max_tread = 0, max_tip = 0, mid_tip = 0, max_y = 0, min_lip = 1e9;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double rho = axis_distance(g.positions[i]), y = g.positions[i].y(), r = g.radii[i];
      max_outer = std::max(max_outer, rho + r);
      max_y = std::max(max_y, std::abs(y) + r);
      switch (g.parts[i]) {
        case WheelPart::tread:
          REQUIRE(r == rt);
          // centres at r - R_t (Ding), down to r - R_t - sag at mid-width (MER)
          REQUIRE(rho <= p.radius - rt + eps);
          REQUIRE(rho >= p.radius - rt - sag - eps);
          max_tread = std::max(max_tread, rho + r);
          break;
        case WheelPart::grouser:
          REQUIRE(r == rg);
          REQUIRE(rho + r <= p.radius + p.grouser_height + eps);
          // base rows on the tread surface (at most one spacing into it)
          REQUIRE(rho - r >= p.radius - sag - 0.75 * rg - eps);
          break;
        case WheelPart::side:
          REQUIRE(r == rt);
          REQUIRE(rho <= p.radius - rt + eps);
          REQUIRE(std::abs(std::abs(y) - face) < eps);
          break;
        case WheelPart::sidewall:
          REQUIRE(r == rg);
          REQUIRE(std::abs(y - face) < eps);  // the open face is +y
          min_lip = std::min(min_lip, rho - r);
          break;
      }
    }
    // grouser tips: the outermost row of every grouser column
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.parts[i] != WheelPart::grouser) continue;
      const double rho = axis_distance(g.positions[i]);
      max_tip = std::max(max_tip, rho + rg);
      if (std::abs(g.positions[i].y()) < 1e-3) mid_tip = std::max(mid_tip, rho + rg);
    }
    CHECK(max_tread == Approx(p.radius).margin(1e-9));  // r is the largest tread radius
    CHECK(max_tip == Approx(p.radius + p.grouser_height).margin(1e-9));
    CHECK(max_outer == Approx(terra::outer_radius(p)).margin(1e-9));
    CHECK(max_y == Approx(0.5 * p.width).margin(1e-9));
    // mid-width grouser tips stand h above the tread surface there
    const double mid_surface = p.radius - sag;
    CHECK(mid_tip == Approx(mid_surface + p.grouser_height).margin(1e-6));
    if (p.sidewall_height > 0) {
      // the lip reaches sidewall_height below the tread's inner surface, r - 2 R_t
      CHECK(min_lip == Approx(p.radius - 2 * rt - p.sidewall_height).margin(1e-9));
    } else {
      CHECK(g.counts.sidewall == 0);
    }
  }
  // the MER trough: mid-width tread surface 12.9 mm below the edges
  CHECK(concave_centre_sag(WheelParams::mer()) == Approx(0.01293).margin(2e-5));
}

TEST_CASE("30 grousers, evenly spaced, the first pointing straight down", "[terra][wheel]") {
  for (const WheelParams& p : {WheelParams::ding(), WheelParams::mer()}) {
    INFO(p.name);
    const WheelGeometry g = terra::build_wheel(p);
    REQUIRE(g.grouser_angles.size() == 30);
    std::vector<Vec3> direction(30, Vec3::Zero());
    std::vector<int> members(30, 0);
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int k = g.grouser_index[i];
      REQUIRE((k >= 0) == (g.parts[i] == WheelPart::grouser));
      if (k < 0) continue;
      direction[k] += Vec3(g.positions[i].x(), 0, g.positions[i].z());
      ++members[k];
    }
    for (int k = 0; k < 30; ++k) {
      CHECK(members[k] == members[0]);
      const double angle = std::atan2(direction[k].z(), direction[k].x());
      const double expected = -0.5 * dem::kPi + 2.0 * dem::kPi * k / 30.0;
      CHECK(std::remainder(angle - expected, 2.0 * dem::kPi) == Approx(0.0).margin(1e-9));
      CHECK(std::remainder(g.grouser_angles[k] - expected, 2.0 * dem::kPi) == Approx(0.0).margin(1e-12));
    }
    CHECK(members[0] * 30 == g.counts.grousers);
  }
}

TEST_CASE("neighbouring members sit 0.75 x the smaller radius apart", "[terra][wheel]") {
  // Tolerance +-5 %: each ring's member count is an integer (round(2 pi rho / s)), so the
  // pitch in the smallest disc rings (6 and 13 members) is off by up to 4.7 %; the MER hex
  // tread keeps the mid-width ring's count all across, so its edge rings are up to 3 % wider.
  for (const WheelParams& p : {WheelParams::ding(), WheelParams::mer()}) {
    INFO(p.name);
    const WheelGeometry g = terra::build_wheel(p);
    const NearestMember nearest(g, 0.004);  // > the largest spacing (3.75 mm)
    double lo = 1e9, hi = 0;
    int sampled = 0;
    for (int i = 0; i < static_cast<int>(g.size()); i += 7) {
      const auto [d, j] = nearest(i);
      REQUIRE(j >= 0);
      const double ratio = d / (p.spacing_fraction * std::min(g.radii[i], g.radii[j]));
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
      ++sampled;
    }
    INFO("nearest / (0.75 x smaller radius) in [" << lo << ", " << hi << "] over " << sampled);
    CHECK(lo > 0.95);
    CHECK(hi < 1.05);
  }
}

TEST_CASE("Ding wheel: mass and inertia against a shell + discs + plates estimate", "[terra][wheel]") {
  const WheelParams p = WheelParams::ding();
  const WheelGeometry g = terra::build_wheel(p);
  const dem::BodyDesc b = terra::wheel_body(g, p, Vec3(0.1, 0.15, 0.3), 1);
  CHECK(b.mass == p.mass);
  CHECK(b.mass == 8.155);
  // symmetric both ways: centre of mass at the wheel centre
  CHECK((g.centroid).norm() < 1e-12);
  const dem::Mat3& inertia = b.inertia;
  CHECK((inertia - inertia.transpose()).norm() == 0.0);
  Eigen::SelfAdjointEigenSolver<dem::Mat3> eig(inertia);
  CHECK(eig.eigenvalues().minCoeff() > 0.0);
  // axisymmetric: I_xx = I_zz, no products
  CHECK(inertia(0, 0) == Approx(inertia(2, 2)).epsilon(1e-9));
  CHECK(std::abs(inertia(0, 1)) + std::abs(inertia(0, 2)) + std::abs(inertia(1, 2)) < 1e-9 * inertia(1, 1));

  // Independent estimate from Table 3 and the packing densities, not the member list:
  // mass per member proportional to radius^3, member numbers from areas and spacings.
  const double rt = 0.005, s = 0.75 * rt, rg = 0.001, sg = 0.75 * rg, r = p.radius, w = p.width;
  const double rho_t = r - rt;                                   // tread shell radius
  const double width_t = (w - 2 * rt) + std::sqrt(3.0) / 2 * s;  // rings x ring pitch
  const double n_t = 2 * dem::kPi * rho_t * width_t * 2 / (std::sqrt(3.0) * s * s);  // hex sheet
  const double rho_d = rho_t - 0.5 * s;                          // disc inside the edge ring
  const double n_d = 2 * dem::kPi * rho_d * rho_d / (s * s);      // two square-ish discs
  const double n_g = 30.0 * 2 * 5 * ((w - 2 * rg) / sg + 1);      // 2 x 5 per column
  const double m_t = n_t * rt * rt * rt, m_d = n_d * rt * rt * rt, m_g = n_g * rg * rg * rg;
  const double unit = p.mass / (m_t + m_d + m_g);
  const double rows2 = std::pow(r + 0.5 * p.grouser_height, 2) + std::pow(p.grouser_height - 2 * rg, 2) / 12;
  const double i_yy = unit * (m_t * rho_t * rho_t + m_d * 0.5 * rho_d * rho_d + m_g * rows2) +
                      0.4 * unit * (m_t + m_d) * rt * rt;
  const double y_face = 0.5 * w - rt;
  const double i_xx = unit * (m_t * (0.5 * rho_t * rho_t + std::pow(w - 2 * rt, 2) / 12) +
                              m_d * (0.25 * rho_d * rho_d + y_face * y_face) +
                              m_g * (0.5 * rows2 + std::pow(w - 2 * rg, 2) / 12));
  INFO("I_yy " << inertia(1, 1) << " estimate " << i_yy << "; I_xx " << inertia(0, 0) << " estimate " << i_xx);
  // within 1 % (it agrees to 0.1 % and 0.4 %): the estimate replaces sums over rings by
  // integrals, and the rings' integer member counts (the disc's innermost rings most) and
  // the ring-pitch edge allowances are good to a fraction of a per cent
  CHECK(inertia(1, 1) == Approx(i_yy).epsilon(0.01));
  CHECK(inertia(0, 0) == Approx(i_xx).epsilon(0.01));
  // and the crude bound: between a thin disc's MR^2/2 and a thin ring's MR^2
  CHECK(inertia(1, 1) > 0.5 * p.mass * rho_t * rho_t);
  CHECK(inertia(1, 1) < p.mass * r * r);
}

TEST_CASE("MER wheel: centre of mass towards the closed face, inertia", "[terra][wheel]") {
  const WheelParams p = WheelParams::mer();
  const WheelGeometry g = terra::build_wheel(p);
  // the closed face is -y: the centre of mass moves that way, staying on the axle
  CHECK(g.centroid.y() < -0.015);
  CHECK(g.centroid.y() > -0.025);
  CHECK(std::hypot(g.centroid.x(), g.centroid.z()) < 1e-12);
  const dem::Mat3 inertia = terra::wheel_inertia(g, p.mass);
  Eigen::SelfAdjointEigenSolver<dem::Mat3> eig(inertia);
  CHECK(eig.eigenvalues().minCoeff() > 0.0);
  CHECK(inertia(0, 0) == Approx(inertia(2, 2)).epsilon(1e-9));
  CHECK(inertia(1, 1) > inertia(0, 0));
  // estimate: the tread as a shell at the concave arc's rms radius, one disc, grousers
  const double rt = 0.005, s = 0.75 * rt, rg = 0.001, sg = 0.75 * rg, r = p.radius, w = p.width;
  const double a = p.tread_radius + rt, ye = 0.5 * w - rt, phi_e = std::asin(ye / a);
  const double rho0 = r - rt + a * std::cos(phi_e);
  double mean_rho2 = 0, rho_min = r;
  const int k = 1000;
  for (int i = 0; i <= k; ++i) {  // rings equally spaced along the arc
    const double rho = rho0 - a * std::cos(-phi_e + 2 * phi_e * i / k);
    mean_rho2 += rho * rho / (k + 1);
    rho_min = std::min(rho_min, rho);
  }
  const double n_t = 2 * dem::kPi * rho_min / s * (2 * a * phi_e / (std::sqrt(3.0) / 2 * s) + 1);
  const double rho_d = r - rt - 0.5 * s;
  const double n_d = dem::kPi * rho_d * rho_d / (s * s);
  const double n_g = 30.0 * 2 * 6 * ((w - 2 * rg) / sg + 1);
  const double m_t = n_t * rt * rt * rt, m_d = n_d * rt * rt * rt, m_g = n_g * rg * rg * rg;
  const double rho_g = r - concave_centre_sag(p) / 2 + 0.5 * p.grouser_height;  // mean base + h/2
  const double unit = p.mass / (m_t + m_d + m_g);
  const double i_yy = unit * (m_t * mean_rho2 + m_d * 0.5 * rho_d * rho_d + m_g * rho_g * rho_g);
  INFO("I_yy " << inertia(1, 1) << " estimate " << i_yy);
  // cruder (the lip left out, grousers at the mean base radius): 1.5 %; it agrees to 0.2 %
  CHECK(inertia(1, 1) == Approx(i_yy).epsilon(0.015));
  // the 11 kg digging wheel: same shape, inertia scales with the mass
  const dem::Mat3 heavy = terra::wheel_inertia(g, 11.0);
  CHECK(heavy(1, 1) == Approx(inertia(1, 1) * 11.0 / 8.155).epsilon(1e-12));
  CHECK(WheelParams::mer(11.0).mass == 11.0);
}

TEST_CASE("wheel body: world positions, centre of mass and locks", "[terra][wheel]") {
  const WheelParams p = WheelParams::mer(11.0);
  const WheelGeometry g = terra::build_wheel(p);
  const Vec3 centre(0.3, 0.15, 0.28);
  for (const bool lock_x : {false, true}) {
    const dem::BodyDesc b = terra::wheel_body(g, p, centre, 2, lock_x);
    REQUIRE(b.member_positions.size() == g.size());
    CHECK(b.member_radii == g.radii);
    CHECK((b.member_positions[123] - (centre + g.positions[123])).norm() < 1e-15);
    CHECK(b.material == 2);
    CHECK(b.mass == 11.0);
    CHECK((b.center_of_mass - (centre + g.centroid)).norm() < 1e-15);
    CHECK((terra::wheel_centre(b.center_of_mass, g) - centre).norm() < 1e-15);
    CHECK(b.locks.translation[0] == lock_x);
    CHECK(b.locks.translation[1]);
    CHECK_FALSE(b.locks.translation[2]);
    CHECK(b.locks.rotation[0]);
    CHECK_FALSE(b.locks.rotation[1]);
    CHECK(b.locks.rotation[2]);
    CHECK(b.gravity);
  }
}

TEST_CASE("member_scale 2 gives about a quarter of the members", "[terra][wheel]") {
  for (WheelParams p : {WheelParams::ding(), WheelParams::mer()}) {
    INFO(p.name);
    const WheelGeometry full = terra::build_wheel(p);
    p.member_scale = 2.0;
    const WheelGeometry half = terra::build_wheel(p);
    const double ratio = static_cast<double>(half.counts.total()) / full.counts.total();
    INFO("total ratio " << ratio);
    CHECK(ratio > 0.18);  // grousers lose rows faster than 1/4 (a 5 mm plate of 4 mm spheres)
    CHECK(ratio < 0.30);
    CHECK(static_cast<double>(half.counts.tread + half.counts.sides) /
              (full.counts.tread + full.counts.sides) == Approx(0.25).epsilon(0.12));
    // the envelope is kept
    double outer = 0, tread = 0;
    for (std::size_t i = 0; i < half.size(); ++i) {
      const double rho = axis_distance(half.positions[i]) + half.radii[i];
      outer = std::max(outer, rho);
      if (half.parts[i] == WheelPart::tread) tread = std::max(tread, rho);
    }
    CHECK(outer == Approx(terra::outer_radius(p)).margin(1e-9));
    CHECK(tread == Approx(p.radius).margin(1e-9));
    CHECK(half.grouser_angles.size() == 30);
  }
}

TEST_CASE("a reduced wheel compiles into a world and turns only about its axle", "[terra][wheel]") {
  WheelParams p = WheelParams::mer();
  p.member_scale = 3.0;  // ~5.6k members: cheap
  const WheelGeometry g = terra::build_wheel(p);
  dem::SceneDesc d;
  d.add_material(terra::paper_soil());
  d.set_pair_law(0, 0, terra::paper_wheel_soil_law());
  d.domain = {Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)};
  d.gravity = Vec3::Zero();
  d.numerics.dt = 2e-5;  // under half the Rayleigh time of the 3 mm members
  const Vec3 centre(0.0, 0.0, 0.0);
  dem::BodyDesc b = terra::wheel_body(g, p, centre, 0, /*lock_x=*/true);
  b.spin = Vec3(0.3, 0.5, -0.2);  // only the y part survives the locks
  d.bodies.push_back(b);
  dem::World world(d, 1);
  const int steps = 200;
  REQUIRE(world.run(steps).ok());
  world.sync_all_members();  // the step loop moves only the members that may touch soil
  const dem::BodyState& bs = world.state().bodies[0];
  CHECK(bs.spin.x() == 0.0);
  CHECK(bs.spin.z() == 0.0);
  CHECK(bs.spin.y() == Approx(0.5));
  CHECK((terra::wheel_centre(bs.position, g) - centre).norm() < 1e-12);
  // a grouser tip turned about +y by 0.5 rad/s x t (positive spin: bottom moves to -x)
  const int m0 = world.scene().bodies[0].member_begin;
  int tip = -1;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.grouser_index[i] == 0) tip = static_cast<int>(i);
  REQUIRE(tip >= 0);
  const double angle = 0.5 * steps * d.numerics.dt;
  const Vec3 expected = centre + Eigen::AngleAxisd(angle, Vec3::UnitY()) * g.positions[tip];
  CHECK((world.state().position[m0 + tip] - expected).norm() < 1e-9);
}
