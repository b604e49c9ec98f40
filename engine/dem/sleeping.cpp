#include "dem/sleeping.hpp"

#include <algorithm>

namespace dem {

namespace {

double grain_speed(const Scene& sc, const State& st, int i) {
  return std::max(st.velocity[i].norm(), st.spin[i].norm() * sc.radius[i]);
}

// A moving body's bounding sphere grown by the wake distance.
struct Reach {
  Vec3 centre;
  double radius;
};

}  // namespace

bool update_sleep(Scene& sc, State& st, const NeighborSearch& nb, SleepBook& book, double interval) {
  const Sleeping& cfg = sc.numerics.sleeping;
  const int n = sc.sphere_count;
  book.still_time.resize(n, 0.0);
  std::vector<Reach> reaches;
  for (size_t b = 0; b < sc.bodies.size(); ++b) {
    const BodyState& bs = st.bodies[b];
    const double reach = sc.bodies[b].reach;
    if (bs.velocity.norm() + bs.spin.norm() * reach > cfg.still_speed)
      reaches.push_back({bs.position, reach + cfg.wake_distance});
  }
  const auto near_moving_body = [&](int i) {
    for (const Reach& r : reaches) {
      Vec3 dx = st.position[i] - r.centre;
      nb.wrap.minimum_image(dx);
      const double within = r.radius + sc.radius[i];
      if (dx.squaredNorm() < within * within) return true;
    }
    return false;
  };
  bool changed = false;
  const auto wake = [&](int i) {
    sc.frozen[i] = 0;
    book.still_time[i] = 0.0;
    ++book.tally.woke;
    changed = true;
  };

  // 1. sleepers with a fast awake neighbour within the skin (one that just woke has v = 0
  // and wakes no one yet: waking spreads one neighbour per check, as fast as motion does)
  const PairList& list = nb.sphere_pairs;
  const double skin = sc.numerics.skin;
  for (int r = 0; r < list.rows(); ++r) {
    const int i = list.row_particle[r];
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) {
      const int j = list.partner[k];
      const unsigned char fi = sc.frozen[i], fj = sc.frozen[j];
      if (!((fi == kAsleep && fj == 0) || (fi == 0 && fj == kAsleep))) continue;
      const int awake = fi == 0 ? i : j, sleeper = fi == 0 ? j : i;
      if (grain_speed(sc, st, awake) <= cfg.wake_speed) continue;
      const Vec3 dx = st.position[i] - st.position[j] + nb.wrap.image_shift[list.image[k]];
      const double reach = sc.radius[i] + sc.radius[j] + skin;
      if (dx.squaredNorm() < reach * reach) wake(sleeper);
    }
  }

  // 2. every free sphere: near a moving body it is awake; far from one, still long enough, asleep
  int awake = 0, asleep = 0;
  for (int i = 0; i < n; ++i) {
    if (sc.frozen[i] == kFrozen) continue;
    if (sc.frozen[i] == kAsleep) {
      if (near_moving_body(i)) wake(i);
    } else if (grain_speed(sc, st, i) < cfg.still_speed && !near_moving_body(i)) {
      book.still_time[i] += interval;
      if (book.still_time[i] >= cfg.still_time) {
        sc.frozen[i] = kAsleep;
        book.still_time[i] = 0.0;
        st.velocity[i].setZero();
        st.spin[i].setZero();
        ++book.tally.fell_asleep;
        changed = true;
      }
    } else {
      book.still_time[i] = 0.0;
    }
    (sc.frozen[i] == kAsleep ? asleep : awake) += 1;
  }
  ++book.tally.checks;
  book.tally.awake_fraction_sum += awake + asleep > 0 ? static_cast<double>(awake) / (awake + asleep) : 1.0;
  return changed;
}

}  // namespace dem
