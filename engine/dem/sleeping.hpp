#pragma once
// Sleeping soil (Numerics::sleeping; its rules and defaults are in scene_desc.hpp).
// A sleeping sphere has State::motion kAsleep: every loop that skips held spheres
// (integration, walls, guards, the lists' held-held pairs) skips it, while it keeps its
// mass, so an awake sphere meets it as it would meet a grain at rest.
#include <vector>

#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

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
// The clocks it carries from one check to the next are State::sleep.
SleepChange update_sleep(const Scene& scene, State& state, const NeighborSearch& neighbors, double interval);

}  // namespace dem
