#include "terra/wheel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace terra {

WheelParams WheelParams::ding() {
  WheelParams p;
  p.name = "ding";
  p.radius = 0.157;
  p.width = 0.165;
  p.profile = TreadProfile::flat;
  p.tread_radius = 0.0;
  p.grouser_count = 30;
  p.grouser_height = 0.005;
  p.grouser_width = 0.002;
  p.closed_sides = 2;
  p.sidewall_height = 0.0;
  p.mass = 8.155;
  return p;
}

WheelParams WheelParams::mer(double mass) {
  WheelParams p;
  p.name = "mer";
  p.radius = 0.125;
  p.width = 0.16;
  p.profile = TreadProfile::concave;
  p.tread_radius = 0.219;
  p.grouser_count = 30;
  p.grouser_height = 0.00555;
  p.grouser_width = 0.0021;
  p.closed_sides = 1;
  p.sidewall_height = 0.0025;
  p.mass = mass;
  return p;
}

namespace {

using dem::kPi;
using dem::Vec3;

int rounded_count(double x, int at_least) {
  return std::max(at_least, static_cast<int>(std::lround(x)));
}

// Rows `pitch` apart needed to cover `span` (>= 1; the last may overshoot by < a pitch).
int rows_to_cover(double span, double pitch) {
  if (span <= 0.0) return 1;
  return 1 + static_cast<int>(std::ceil(span / pitch - 1e-9));
}

// The tread's cross-section (y, distance from the axle rho), from the edge ring
// (y_e = W/2 - R_t, rho_e = r - R_t) inwards.
struct Profile {
  double r = 0, rt = 0, y_e = 0, rho_e = 0;
  bool concave = false;
  double arc = 0;     // radius of the sphere-centre arc (tread_radius + R_t)
  double arc_r = 0;   // the surface arc's radius (tread_radius)
  double rho0 = 0;    // the arcs' common centre, at y = 0
  double phi_e = 0;   // half-angle of the centre arc
  double y_s = 0;     // |y| up to which the surface is the arc (beyond: the edge sphere)

  double centre_length() const { return concave ? 2.0 * arc * phi_e : 2.0 * y_e; }
  // sphere-centre curve at arc length u in [-L/2, L/2]: {y, rho}
  std::array<double, 2> centre(double u) const {
    if (!concave) return {u, rho_e};
    const double phi = u / arc;
    return {arc * std::sin(phi), rho0 - arc * std::cos(phi)};
  }
  // outer envelope of the tread at y (grouser bases rest on it); beyond the edge ring's
  // top (|y| > y_e) it stays at r, so grousers run straight out to the wheel's faces
  double surface(double y) const {
    const double a = std::abs(y);
    if (a <= y_s) return concave ? rho0 - std::sqrt(arc_r * arc_r - a * a) : r;
    if (a <= y_e) return rho_e + std::sqrt(std::max(0.0, rt * rt - (a - y_e) * (a - y_e)));
    return r;
  }
};

Profile make_profile(const WheelParams& p, double rt) {
  Profile f;
  f.r = p.radius;
  f.rt = rt;
  f.y_e = 0.5 * p.width - rt;
  f.rho_e = p.radius - rt;
  f.concave = p.profile == TreadProfile::concave;
  f.y_s = f.y_e;
  if (f.concave) {
    f.arc_r = p.tread_radius;
    f.arc = p.tread_radius + rt;
    f.phi_e = std::asin(f.y_e / f.arc);
    f.rho0 = f.rho_e + f.arc * std::cos(f.phi_e);
    f.y_s = f.arc_r * std::sin(f.phi_e);
  }
  return f;
}

void validate(const WheelParams& p) {
  auto fail = [&](const char* what) {
    throw std::invalid_argument("wheel '" + p.name + "': " + what);
  };
  if (!(p.member_scale > 0)) fail("member_scale must be positive");
  const double dt = p.tread_diameter * p.member_scale, dg = p.grouser_diameter * p.member_scale;
  if (!(p.radius > 0) || !(p.width > 0)) fail("radius and width must be positive");
  if (!(dt > 0) || !(dg > 0)) fail("sphere diameters must be positive");
  if (p.width < dt || p.width < dg) fail("width is smaller than a member sphere");
  if (p.radius < dt) fail("radius is smaller than a tread sphere");
  if (!(p.spacing_fraction > 0)) fail("spacing_fraction must be positive");
  if (!(p.mass > 0)) fail("mass must be positive");
  if (p.grouser_count < 0 || p.grouser_layers < 1) fail("bad grouser count or layers");
  if (p.grouser_count > 0 && !(p.grouser_height > 0)) fail("grouser_height must be positive");
  if (p.closed_sides < 0 || p.closed_sides > 2) fail("closed_sides must be 0, 1 or 2");
  if (p.sidewall_height < 0) fail("sidewall_height must not be negative");
  if (p.profile == TreadProfile::concave && !(p.tread_radius > 0.5 * p.width))
    fail("a concave tread needs tread_radius > width/2");
}

struct Builder {
  WheelGeometry g;
  // a member at angle theta in the x-z plane (x = rho cos, z = rho sin), distance rho from the axle
  void add(double theta, double rho, double y, double radius, WheelPart part, int grouser) {
    g.positions.emplace_back(rho * std::cos(theta), y, rho * std::sin(theta));
    g.radii.push_back(radius);
    g.parts.push_back(part);
    g.grouser_index.push_back(grouser);
  }
  // n members evenly round a circle of radius rho in the plane y, the first at `phase`
  void ring(double rho, double y, int n, double phase, double radius, WheelPart part) {
    if (rho <= 0.0 || n <= 1) {
      add(0.0, 0.0, y, radius, part, -1);
      return;
    }
    for (int i = 0; i < n; ++i) add(phase + 2.0 * kPi * i / n, rho, y, radius, part, -1);
  }
};

}  // namespace

WheelGeometry build_wheel(const WheelParams& p) {
  validate(p);
  const double rt = 0.5 * p.tread_diameter * p.member_scale;    // tread sphere radius
  const double rg = 0.5 * p.grouser_diameter * p.member_scale;  // grouser sphere radius
  const double st = p.spacing_fraction * rt, sg = p.spacing_fraction * rg;  // spacings
  const Profile f = make_profile(p, rt);
  Builder b;
  b.g.positions.reserve(100000);
  b.g.radii.reserve(100000);
  b.g.parts.reserve(100000);
  b.g.grouser_index.reserve(100000);

  // tread: rings across the width at equal arc length along the sphere-centre curve
  {
    const bool hex = p.tread_packing == TreadPacking::hex;
    const double L = f.centre_length();
    const double pitch = hex ? st * std::sqrt(3.0) / 2.0 : st;
    const int rings = 1 + rounded_count(L / pitch, 0);
    auto ring_u = [&](int j) { return rings > 1 ? -0.5 * L + L * j / (rings - 1) : 0.0; };
    // hex: every ring has the member count of the smallest ring (mid-width for the concave
    // tread), so the half-pitch offsets line up all round and no neighbour comes closer than
    // the spacing; the concave tread's edge rings are then up to 12 % sparser
    double rho_min = f.rho_e;
    for (int j = 0; j < rings; ++j) rho_min = std::min(rho_min, f.centre(ring_u(j))[1]);
    for (int j = 0; j < rings; ++j) {
      const auto [y, rho] = f.centre(ring_u(j));
      const int n = rounded_count(2.0 * kPi * (hex ? rho_min : rho) / st, 3);
      const double phase = (hex && j % 2 == 1) ? kPi / n : 0.0;
      b.ring(rho, y, n, phase, rt, WheelPart::tread);
    }
    b.g.counts.tread = static_cast<int>(b.g.size());
  }

  // faces: a closed face is a disc of concentric rings inside the edge ring, one sphere on
  // the axis; an open face gets the sidewall lip (if any)
  const bool closed_minus = p.closed_sides >= 1, closed_plus = p.closed_sides == 2;
  for (const double side : {-1.0, 1.0}) {
    const double y = side * f.y_e;
    const bool closed = side < 0 ? closed_minus : closed_plus;
    const std::size_t before = b.g.size();
    if (closed) {
      const int k_max = rounded_count(f.rho_e / st, 1);  // rings from the edge ring to the axis
      const double pitch = f.rho_e / k_max;
      for (int k = 1; k <= k_max; ++k) {
        const double rho = k == k_max ? 0.0 : f.rho_e - k * pitch;
        b.ring(rho, y, rounded_count(2.0 * kPi * rho / st, 1), 0.0, rt, WheelPart::side);
      }
      b.g.counts.sides += static_cast<int>(b.g.size() - before);
    } else if (p.sidewall_height > 0.0) {
      // lip: fine spheres whose envelope reaches sidewall_height below the tread's inner
      // surface (r - 2 R_t at the edge ring); rows one spacing apart from the lip's free
      // edge up, the top row on that surface or up to one spacing past it (inside the tread)
      const double inner = p.radius - 2.0 * rt;
      const double lo = inner - p.sidewall_height + rg;
      const int rows = rows_to_cover(inner - lo, sg);
      for (int k = 0; k < rows; ++k) {
        const double rho = lo + k * sg;
        b.ring(rho, y, rounded_count(2.0 * kPi * rho / sg, 1), 0.0, rg, WheelPart::sidewall);
      }
      b.g.counts.sidewall += static_cast<int>(b.g.size() - before);
    }
  }

  // grousers: plates across the whole width on the tread surface, height h above it
  if (p.grouser_count > 0) {
    // columns at equal arc length along the base curve y -> surface(y), |y| <= W/2 - R_g
    const double y_max = 0.5 * p.width - rg;
    constexpr int kSamples = 4096;
    std::vector<double> ys(kSamples + 1), arc(kSamples + 1, 0.0);
    for (int i = 0; i <= kSamples; ++i) {
      ys[i] = -y_max + 2.0 * y_max * i / kSamples;
      if (i > 0)
        arc[i] = arc[i - 1] + std::hypot(ys[i] - ys[i - 1], f.surface(ys[i]) - f.surface(ys[i - 1]));
    }
    const double length = arc.back();
    const int columns = 1 + rounded_count(length / sg, 0);
    std::vector<double> col_y(columns);
    for (int c = 0, i = 0; c < columns; ++c) {
      const double target = columns > 1 ? length * c / (columns - 1) : 0.5 * length;
      while (i < kSamples - 1 && arc[i + 1] < target) ++i;
      const double w = arc[i + 1] > arc[i] ? (target - arc[i]) / (arc[i + 1] - arc[i]) : 0.0;
      col_y[c] = ys[i] + std::clamp(w, 0.0, 1.0) * (ys[i + 1] - ys[i]);
    }
    // rows one spacing apart from the tip (envelope at surface + h) down to the base row,
    // whose envelope reaches the tread surface or up to one spacing into the tread
    const int rows = rows_to_cover(p.grouser_height - 2.0 * rg, sg);
    const int layers = p.grouser_layers;
    b.g.grouser_angles.resize(p.grouser_count);
    const std::size_t before = b.g.size();
    for (int k = 0; k < p.grouser_count; ++k) {
      const double theta = -0.5 * kPi + p.grouser_phase + 2.0 * kPi * k / p.grouser_count;
      b.g.grouser_angles[k] = theta;
      for (int c = 0; c < columns; ++c) {
        const double tip = f.surface(col_y[c]) + p.grouser_height - rg;
        for (int row = 0; row < rows; ++row) {
          const double rho = tip - row * sg;
          // layers fanned about the grouser's radial plane, neighbours one spacing apart
          // (chord) at the same distance from the axle, so no tip pokes past r + h
          const double step = 2.0 * std::asin(std::min(1.0, 0.5 * sg / rho));
          for (int l = 0; l < layers; ++l)
            b.add(theta + (l - 0.5 * (layers - 1)) * step, rho, col_y[c], rg, WheelPart::grouser, k);
        }
      }
    }
    b.g.counts.grousers = static_cast<int>(b.g.size() - before);
  }

  // centroid with mass proportional to member volume
  double wsum = 0.0;
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < b.g.size(); ++i) {
    const double w = b.g.radii[i] * b.g.radii[i] * b.g.radii[i];
    wsum += w;
    c += w * b.g.positions[i];
  }
  b.g.centroid = c / wsum;
  return b.g;
}

dem::Mat3 wheel_inertia(const WheelGeometry& g, double mass) {
  double wsum = 0.0;
  for (double r : g.radii) wsum += r * r * r;
  dem::Mat3 inertia = dem::Mat3::Zero();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = g.radii[i];
    const double m = mass * r * r * r / wsum;
    const Vec3 d = g.positions[i] - g.centroid;
    inertia += m * ((d.squaredNorm() + 0.4 * r * r) * dem::Mat3::Identity() - d * d.transpose());
  }
  return 0.5 * (inertia + inertia.transpose());
}

dem::BodyDesc wheel_body(const WheelGeometry& g, const WheelParams& p, const dem::Vec3& centre,
                         int material, bool lock_x) {
  dem::BodyDesc body;
  body.name = p.name;
  body.member_positions.reserve(g.size());
  for (const Vec3& x : g.positions) body.member_positions.push_back(centre + x);
  body.member_radii = g.radii;
  body.material = material;
  body.mass = p.mass;
  body.center_of_mass = centre + g.centroid;
  body.inertia = wheel_inertia(g, p.mass);
  body.locks.translation = {lock_x, true, false};
  body.locks.rotation = {true, false, true};
  return body;
}

}  // namespace terra
