#include "dem/sleeping.hpp"

#include <algorithm>

namespace dem {

namespace {

// The speed of an awake grain that wakes the sleepers it touches: translation only. Under
// the constant-directional-torque rolling law (PAPER.md eq. 6) the torque flips with the
// spin, so a grain at rest chatters in spin by about mu_r R F_n dt / I every step (a few
// mm/s at the rim in the benchmark bed) while it goes nowhere; counting the spin (as the
// still test once did) kept a third of a settled bed awake.
double grain_speed(const State& st, int i) { return st.velocity[i].norm(); }

// The box around a moving body's active members (those near soil), grown by the wake
// distance. Members become active at a rebuild when a sphere, asleep or not, is within the
// skin of them, so a body approaching the bed wakes it before it touches. The box does not
// wrap across periodic faces.
struct Reach {
  Vec3 lo, hi;
};

}  // namespace

SleepChange update_sleep(const Scene& sc, State& st, const NeighborSearch& nb, double interval) {
  SleepClocks& book = st.sleep;
  std::vector<Motion>& motion = st.motion;
  const Sleeping& cfg = sc.numerics.sleeping;
  const int n = sc.sphere_count;
  book.still_time.resize(n, 0.0);
  if (book.anchor.size() != static_cast<size_t>(n)) book.anchor.assign(st.position.begin(), st.position.begin() + n);
  // a mean speed below still_speed over still_time; by displacement, not by the speed
  // at the check, so a caged grain rattling in place counts as still
  const double still_distance = cfg.still_speed * cfg.still_time;
  std::vector<Reach> reaches;
  for (size_t b = 0; b < sc.bodies.size(); ++b) {
    const BodyState& bs = st.bodies[b];
    const std::vector<int>& active = nb.active_members[b];
    if (active.empty() || bs.velocity.norm() + bs.spin.norm() * sc.bodies[b].reach <= cfg.still_speed) continue;
    Reach r{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (const int m : active) {
      r.lo = r.lo.cwiseMin(st.position[m] - Vec3::Constant(sc.radius[m]));
      r.hi = r.hi.cwiseMax(st.position[m] + Vec3::Constant(sc.radius[m]));
    }
    reaches.push_back(r);
  }
  const auto near_moving_body = [&](int i, double distance) {
    const Vec3 grow = Vec3::Constant(sc.radius[i] + distance);
    for (const Reach& r : reaches)
      if (((st.position[i] + grow).array() > r.lo.array()).all() && ((st.position[i] - grow).array() < r.hi.array()).all())
        return true;
    return false;
  };
  SleepChange change;
  const auto wake = [&](int i) {
    motion[i] = Motion::kFree;
    book.still_time[i] = 0.0;
    book.anchor[i] = st.position[i];
    ++book.tally.woke;
    ++change.woke;
  };

  // 1. sleepers touched by a fast awake neighbour (one that just woke has v = 0 and wakes
  // no one yet: waking spreads one neighbour per check, as far as motion does)
  const PairList& list = nb.sphere_pairs;
  for (int r = 0; r < list.rows(); ++r) {
    const int i = list.row_particle[r];
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) {
      const int j = list.partner[k];
      const Motion fi = motion[i], fj = motion[j];
      if (!((fi == Motion::kAsleep && fj == Motion::kFree) || (fi == Motion::kFree && fj == Motion::kAsleep))) continue;
      const int awake = fi == Motion::kFree ? i : j, sleeper = fi == Motion::kFree ? j : i;
      if (grain_speed(st, awake) <= cfg.wake_speed) continue;
      const Vec3 dx = st.position[i] - st.position[j] + nb.wrap.image_shift[list.image[k]];
      const double reach = sc.radius[i] + sc.radius[j];
      if (dx.squaredNorm() < reach * reach) wake(sleeper);
    }
  }

  // 2. sleepers near a moving body: once one is within wake_distance, all within 1.5 times
  // it wake, so a body advancing slowly wakes a slab every few checks, not a sliver at
  // each (every wake costs a rebuild)
  const double margin = 1.5 * cfg.wake_distance;
  bool body_wakes = false;
  for (int i = 0; i < n && !reaches.empty() && !body_wakes; ++i)
    body_wakes = motion[i] == Motion::kAsleep && near_moving_body(i, cfg.wake_distance);
  for (int i = 0; i < n && body_wakes; ++i)
    if (motion[i] == Motion::kAsleep && near_moving_body(i, margin)) wake(i);

  // 3. awake free spheres still for still_time, and beyond the margin of moving bodies, fall asleep
  int awake = 0, asleep = 0;
  for (int i = 0; i < n; ++i) {
    if (motion[i] == Motion::kFrozen || motion[i] == Motion::kRetired) continue;
    // shortest image: a rebuild wraps a grain that crossed a periodic face
    const bool in_place = nb.wrap.distance_sq(st.position[i], book.anchor[i]) <= still_distance * still_distance;
    const bool still = motion[i] == Motion::kFree && in_place && !near_moving_body(i, margin);
    if (motion[i] == Motion::kFree && !still) {  // the clock starts again, from here
      book.still_time[i] = 0.0;
      book.anchor[i] = st.position[i];
    } else if (still) {
      book.still_time[i] += interval;
    }
    if (still && book.still_time[i] >= cfg.still_time) {
      motion[i] = Motion::kAsleep;
      book.still_time[i] = 0.0;
      st.velocity[i].setZero();
      st.spin[i].setZero();
      ++book.tally.fell_asleep;
      ++change.fell_asleep;
    }
    (motion[i] == Motion::kAsleep ? asleep : awake) += 1;
  }
  ++book.tally.checks;
  book.tally.awake_fraction_sum += awake + asleep > 0 ? static_cast<double>(awake) / (awake + asleep) : 1.0;
  return change;
}

}  // namespace dem
