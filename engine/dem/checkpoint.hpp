#pragma once
// Everything a World changes while stepping, as plain data: what it takes for a
// new World of the same scene to continue bit for bit where this one stopped.
//
//   dem::Checkpoint c = world.save_checkpoint();
//   dem::World resumed(desc, threads);  // same description, any thread count
//   resumed.load_checkpoint(c);         // resumed.step() == world.step(), to the bit
//
// Besides the State it holds the neighbour lists' topology exactly as it was: the
// pairs' order (the State's histories follow it), periodic images and reference
// positions decide how the next steps sum forces and when they rebuild (positions
// wrap into a periodic box only at a rebuild, so the rebuild timing shows in the
// last bits of a periodic run).
// The thread count may differ on both sides: no result depends on it (forces.hpp).
#include <cstdint>
#include <vector>

#include "dem/contact_summary.hpp"
#include "dem/state.hpp"
#include "dem/types.hpp"

namespace dem {

// One neighbour list's topology, a pair per entry, in list order: rows ascending by
// particle, partners ascending within a row (as NeighborSearch builds them). The pairs'
// histories are the State's (ContactHistory), in this order.
struct CheckpointPairs {
  std::vector<int> particle;         // row particle i
  std::vector<int> partner;          // sphere j
  std::vector<std::uint8_t> image;   // periodic image code of j (13: none)

  int size() const { return static_cast<int>(partner.size()); }
};

struct Checkpoint {
  // the scene it came from, checked on load
  int sphere_count = 0;

  // everything stepping changes: particles and what each does, the contact histories,
  // sleeping soil's clocks, bodies, walls (with the servo's filtered force), clock
  State state;

  CheckpointPairs sphere_pairs;  // particle < sphere_count; every sphere has a row
  CheckpointPairs member_pairs;  // particle is an active body member

  // when the lists were built: spheres' positions and bodies' poses then
  std::vector<Vec3> reference_position;
  std::vector<Vec3> body_reference_position;
  std::vector<Quat> body_reference_orientation;
  std::int64_t list_builds = 0;

  ContactSummary contacts;  // of the last force evaluation (World::last_contacts())
};

}  // namespace dem
