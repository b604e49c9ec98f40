#pragma once
// Velocity-Verlet for free spheres, as LIGGGHTS nve/sphere: half kick of velocity
// and spin, drift, (forces), half kick. Spin uses I = 0.4 m R^2.
#include <vector>

#include "dem/scene.hpp"

namespace dem {

// What the first half step saw, for the rebuild check and the guards.
struct DriftSummary {
  double max_shift_sq = 0.0;  // largest squared displacement since the reference
  double checksum = 0.0;      // sum of positions and spins: non-finite iff some value is
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);  // position bounds
};

// v += dt/2 f/m, w += dt/2 t/I, x += dt v, for the free ones among `spheres` (the
// neighbour search's active spheres: every sphere that can move is among them).
DriftSummary kick_and_drift_spheres(const Scene& scene, State& state, const std::vector<int>& spheres,
                                    const std::vector<Vec3>& reference, int threads);

// v += dt/2 f/m, w += dt/2 t/I, for the free ones among `spheres`.
void kick_spheres(const Scene& scene, State& state, const std::vector<int>& spheres, int threads);

// Moves servoed and prescribed walls over dt.
void move_walls(const Scene& scene, State& state, double dt);

}  // namespace dem
