#pragma once
// Sleeping soil (Numerics::sleeping; its rules and defaults are in scene_desc.hpp).
// A sleeping sphere is marked scene.frozen[i] == kAsleep: every loop that skips frozen
// spheres (integration, walls, guards, the lists' held-held pairs) skips it too, while
// it keeps its mass, so an awake sphere meets it as it would meet a grain at rest.
#include <vector>

#include "dem/neighbors.hpp"
#include "dem/scene.hpp"
#include "dem/sleep_tally.hpp"

namespace dem {

constexpr unsigned char kFrozen = 1;  // frozen by the scene, or retired after leaving the domain
constexpr unsigned char kAsleep = 2;

// What the decisions carry from one check to the next.
struct SleepBook {
  std::vector<double> still_time;  // per sphere: how long it has been still, s (asleep: 0)
  std::vector<Vec3> anchor;        // per sphere: where it was when its still clock started
  SleepTally tally;
};

struct SleepChange {
  int woke = 0, fell_asleep = 0;
};

// One round of decisions, `interval` seconds after the last: wakes sleepers near a moving
// body or touched by a fast awake neighbour, puts to sleep awake spheres still for
// still_time and away from moving bodies. Still means within still_speed * still_time of
// the anchor: a grain whose mean speed stays below still_speed, however it jitters. O(spheres + listed sphere pairs), made every
// Sleeping::check_interval. A sphere that woke must be listed against its held neighbours
// before the next force evaluation (World rebuilds at once); one that fell asleep may stay
// listed a while (it only costs its pairs).
SleepChange update_sleep(Scene& scene, State& state, const NeighborSearch& neighbors, SleepBook& book, double interval);

}  // namespace dem
