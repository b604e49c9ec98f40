#include "dem/sleep_wake_region.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dem {

namespace {

// Under the corner of an a x b rectangle (a, b >= 0), depth z > 0 (Holl 1940).
double corner_stress(double a, double b, double z) {
  if (a <= 0.0 || b <= 0.0) return 0.0;
  const double r = std::sqrt(a * a + b * b + z * z);
  return (std::atan(a * b / (z * r)) + a * b * z / r * (1.0 / (a * a + z * z) + 1.0 / (b * b + z * z))) /
         (2.0 * std::numbers::pi);
}

// The rectangle from the point to (u, v) (signed sides): the corner's value, signed.
double signed_corner_stress(double u, double v, double z) {
  const double sign = (u < 0) != (v < 0) ? -1.0 : 1.0;
  return sign * corner_stress(std::abs(u), std::abs(v), z);
}

// In slab extent a wider isobar: half the trigger's stress fraction (at depth the stress
// of a load falls as 1 / z^2, so this reaches about 1.4 times deeper, like the box's 1.5).
constexpr double kSlabFraction = 0.5;
constexpr double kSlabDistance = 1.5;

}  // namespace

double boussinesq_rectangle_stress(double x0, double x1, double y0, double y1, double x, double y, double z) {
  return signed_corner_stress(x1 - x, y1 - y, z) - signed_corner_stress(x0 - x, y1 - y, z) -
         signed_corner_stress(x1 - x, y0 - y, z) + signed_corner_stress(x0 - x, y0 - y, z);
}

double boussinesq_bulb_depth(double x0, double x1, double y0, double y1, double fraction) {
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  const double size = std::max({x1 - x0, y1 - y0, 1e-12});
  // the stress below the centre falls monotonically with depth, as 1 / z^2 far down:
  // at 100 sizes it is below 1e-4
  double lo = 1e-9 * size, hi = 100.0 * size;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (boussinesq_rectangle_stress(x0, x1, y0, y1, cx, cy, mid) > fraction ? lo : hi) = mid;
  }
  return hi;
}

SleepWakeRegion::SleepWakeRegion(const Scene& sc, const State& st, const NeighborSearch& nb)
    : scene_(sc), state_(st) {
  const Sleeping& cfg = sc.numerics.sleeping;
  load_bulb_ = cfg.wake_region == WakeRegion::kLoadBulb;
  for (size_t b = 0; b < sc.bodies.size(); ++b) {
    const BodyState& bs = st.bodies[b];
    const std::vector<int>& active = nb.active_members[b];
    if (active.empty() || bs.velocity.norm() + bs.spin.norm() * sc.bodies[b].reach <= cfg.still_speed) continue;
    Reach r{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (const int m : active) {
      r.lo = r.lo.cwiseMin(st.position[m] - Vec3::Constant(sc.radius[m]));
      r.hi = r.hi.cwiseMax(st.position[m] + Vec3::Constant(sc.radius[m]));
    }
    r.touching = load_bulb_ && find_contact_patch(nb, static_cast<int>(b), r.patch);
    reaches_.push_back(r);
  }
}

bool SleepWakeRegion::find_contact_patch(const NeighborSearch& nb, int body, Patch& patch) const {
  // the footprint of the soil spheres touching the body's members (a grain carries its
  // contact's load across its width), and the lowest contact point, on a member's surface
  const PairList& list = nb.member_pairs;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, base = 1e300;
  for (int row = 0; row < list.rows(); ++row) {
    const int m = list.row_particle[row];
    if (scene_.body[m] != body) continue;
    for (int k = list.offsets[row]; k < list.offsets[row + 1]; ++k) {
      const int s = list.partner[k];
      const Vec3 dx = state_.position[m] - state_.position[s] + nb.wrap.image_shift[list.image[k]];
      const double reach = scene_.radius[m] + scene_.radius[s], distance_sq = dx.squaredNorm();
      if (distance_sq >= reach * reach || distance_sq == 0.0) continue;
      const Vec3 centre = state_.position[m] - dx;  // the sphere's image next to the member
      x0 = std::min(x0, centre.x() - scene_.radius[s]);
      x1 = std::max(x1, centre.x() + scene_.radius[s]);
      y0 = std::min(y0, centre.y() - scene_.radius[s]);
      y1 = std::max(y1, centre.y() + scene_.radius[s]);
      base = std::min(base, state_.position[m].z() - dx.z() * (scene_.radius[m] / std::sqrt(distance_sq)));
    }
  }
  if (base == 1e300) return false;
  const double fraction = kSlabFraction * scene_.numerics.sleeping.bulb_stress_fraction;
  patch = {x0, x1, y0, y1, base, boussinesq_bulb_depth(x0, x1, y0, y1, fraction)};
  return true;
}

bool SleepWakeRegion::in_box(const Reach& r, int i, double distance) const {
  const Vec3 grow = Vec3::Constant(scene_.radius[i] + distance);
  const Vec3& x = state_.position[i];
  return ((x + grow).array() > r.lo.array()).all() && ((x - grow).array() < r.hi.array()).all();
}

bool SleepWakeRegion::in_bulb(const Patch& p, int i, double fraction) const {
  // a grain's top counts (a grain half inside is inside); the bulb lies within `reach` of
  // the patch sideways and below it: the quick test first
  const Vec3& x = state_.position[i];
  const double top = x.z() + scene_.radius[i];
  if (x.x() < p.x0 - p.reach || x.x() > p.x1 + p.reach || x.y() < p.y0 - p.reach || x.y() > p.y1 + p.reach ||
      top < p.base - p.reach)
    return false;
  const double depth = std::max(p.base - top, 1e-6 * p.reach);  // beside the load, at its level: depth 0
  return boussinesq_rectangle_stress(p.x0, p.x1, p.y0, p.y1, x.x(), x.y(), depth) >= fraction;
}

bool SleepWakeRegion::reaches(int i, WakeExtent extent) const {
  const Sleeping& cfg = scene_.numerics.sleeping;
  const bool slab = extent == WakeExtent::kSlab;
  const double distance = slab ? kSlabDistance * cfg.wake_distance : cfg.wake_distance;
  const double fraction = slab ? kSlabFraction * cfg.bulb_stress_fraction : cfg.bulb_stress_fraction;
  for (const Reach& r : reaches_) {
    if (in_box(r, i, distance)) return true;
    if (r.touching && in_bulb(r.patch, i, fraction)) return true;
  }
  return false;
}

}  // namespace dem
