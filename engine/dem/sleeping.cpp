#include "dem/sleeping.hpp"

#include <algorithm>

#include "dem/sleep_wake_region.hpp"

namespace dem {

namespace {

// The speed of an awake grain that wakes the sleepers it touches: translation only. Under
// the constant-directional-torque rolling law (PAPER.md eq. 6) the torque flips with the
// spin, so a grain at rest chatters in spin by about mu_r R F_n dt / I every step (a few
// mm/s at the rim in the benchmark bed) while it goes nowhere; counting the spin (as the
// still test once did) kept a third of a settled bed awake.
double grain_speed(const State& st, int i) { return st.velocity[i].norm(); }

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
  const SleepWakeRegion region(sc, st, nb);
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

  // 2. sleepers in a moving body's reach: once one is inside the trigger region, all in
  // the slab wake (sleep_wake_region.hpp)
  bool body_wakes = false;
  for (int i = 0; i < n && !region.empty() && !body_wakes; ++i)
    body_wakes = motion[i] == Motion::kAsleep && region.reaches(i, WakeExtent::kTrigger);
  for (int i = 0; i < n && body_wakes; ++i)
    if (motion[i] == Motion::kAsleep && region.reaches(i, WakeExtent::kSlab)) wake(i);

  // 3. awake free spheres still for still_time, and outside the slab of moving bodies, fall asleep
  int awake = 0, asleep = 0;
  for (int i = 0; i < n; ++i) {
    if (motion[i] == Motion::kFrozen || motion[i] == Motion::kRetired) continue;
    // shortest image: a rebuild wraps a grain that crossed a periodic face
    const bool in_place = nb.wrap.distance_sq(st.position[i], book.anchor[i]) <= still_distance * still_distance;
    const bool still = motion[i] == Motion::kFree && in_place && !region.reaches(i, WakeExtent::kSlab);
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
