#pragma once
// Contact forces for one step: sphere-sphere pairs, member-sphere pairs and
// plane walls. The kernel is a template over the effects a scene uses, picked
// once per call from the compiled Effects, so a disabled effect costs nothing.
#include <cstdint>
#include <memory>
#include <vector>

#include "dem/contact_batch.hpp"
#include "dem/contact_summary.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

// Where threads that share a step put what a pair gives a partner another thread also
// adds to: per pair (the list's order), gathered per sphere once all pairs are done, so
// every force is summed in the order one thread sums it and no result depends on the
// thread count. A partner only its own thread adds to takes its share straight on.
struct PartnerShares {
  // [pair]: the partner takes -force and +torque. Left uninitialised: only the pairs of a
  // partner that gathers are written and read, so most pages are never touched.
  std::unique_ptr<Vec3[]> force, torque;
  std::size_t capacity = 0;
  std::vector<std::uint8_t> touching;  // [pair]: 1 when the pair touched this step
  void fit(std::size_t pairs) {
    touching.resize(pairs);
    if (pairs <= capacity) return;
    capacity = pairs + pairs / 4;  // room to grow between rebuilds
    force.reset(new Vec3[capacity]);
    torque.reset(new Vec3[capacity]);
  }
};

// Scratch space reused between steps: nothing in it outlives a force evaluation.
struct ForceWorkspace {
  PartnerShares sphere_shares, member_shares;        // more than one thread
  std::vector<std::uint8_t> gathered;                // [sphere]: 1 when its pairs' shares are gathered
  std::vector<Vec3> row_force, row_torque;           // [sphere]: a gathered one's row sum, else zero
  std::vector<std::unique_ptr<PairChunk>> chunks;    // per thread, vectorised evaluator
  std::vector<std::vector<int>> touching;            // per thread: its touching pairs
  std::vector<std::vector<double>> wall_push;        // per thread: its spheres' push, in order
  // More than one thread: where each thread's block of sphere rows begins ([threads + 1],
  // the last = rows), moved each step toward equal times from each block's measured time
  // (row_seconds). The blocks may lie anywhere: the sums do not depend on them.
  std::vector<int> row_split;
  std::vector<double> row_seconds;
  std::vector<double> row_speed;  // [threads]: rows per second, rebalance's scratch
};

// Clears forces, adds gravity, evaluates every contact. advance_history is false
// only for the set-up evaluation before the first step (as LIGGGHTS does).
ContactSummary compute_forces(const Scene& scene, State& state, const NeighborSearch& neighbors,
                              ForceWorkspace& work, bool advance_history, int threads);

}  // namespace dem
