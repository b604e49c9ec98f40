#pragma once
// Contact forces for one step: sphere-sphere pairs, member-sphere pairs and
// plane walls. The kernel is a template over the effects a scene uses, picked
// once per call from the compiled Effects, so a disabled effect costs nothing.
#include <vector>

#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

// Scratch space reused between steps (per-thread force buffers).
struct ForceWorkspace {
  std::vector<std::vector<Vec3>> thread_force, thread_torque;  // threads 1..T-1
  std::vector<Vec3> wall_shear;  // [wall * sphere_count + i]
};

// What the force evaluation saw; the guards read the worst overlap.
struct ContactSummary {
  int contacts = 0;                 // touching pairs (spheres, members, walls)
  std::vector<int> body_contacts;   // member-sphere contacts per body
  double worst_overlap_ratio = 0.0; // overlap / smaller radius
  int worst_i = -1, worst_j = -1;   // j = -1 - wall for a wall contact
};

// Clears forces, adds gravity, evaluates every contact. advance_history is false
// only for the set-up evaluation before the first step (as LIGGGHTS does).
ContactSummary compute_forces(const Scene& scene, State& state, NeighborSearch& neighbors,
                              ForceWorkspace& work, bool advance_history, int threads);

}  // namespace dem
