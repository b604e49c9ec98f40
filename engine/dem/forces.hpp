#pragma once
// Contact forces for one step: sphere-sphere pairs, member-sphere pairs and
// plane walls. The kernel is a template over the effects a scene uses, picked
// once per call from the compiled Effects, so a disabled effect costs nothing.
#include <memory>
#include <vector>

#include "dem/contact_batch.hpp"
#include "dem/contact_summary.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

// Scratch space reused between steps (per-thread force buffers): nothing in it outlives a
// force evaluation.
struct ForceWorkspace {
  std::vector<std::vector<Vec3>> thread_force, thread_torque;  // threads 1..T-1
  std::vector<std::unique_ptr<PairChunk>> chunks;              // per thread, vectorised evaluator
  std::vector<std::vector<int>> touching;                      // per thread: its touching pairs
};

// Clears forces, adds gravity, evaluates every contact. advance_history is false
// only for the set-up evaluation before the first step (as LIGGGHTS does).
ContactSummary compute_forces(const Scene& scene, State& state, const NeighborSearch& neighbors,
                              ForceWorkspace& work, bool advance_history, int threads);

}  // namespace dem
