#pragma once
// Everything a World changes while stepping, as plain data: what it takes for a
// new World of the same scene to continue bit for bit where this one stopped.
//
//   dem::Checkpoint c = world.save_checkpoint();
//   dem::World resumed(desc, threads);  // same description, same thread count
//   resumed.load_checkpoint(c);         // resumed.step() == world.step(), to the bit
//
// Besides the State it holds the neighbour lists exactly as they were: their pairs
// carry the tangential history, and their order, periodic images and reference
// positions decide how the next steps sum forces and when they rebuild (positions
// wrap into a periodic box only at a rebuild, so the rebuild timing shows in the
// last bits of a periodic run). Retired spheres are listed, since retiring one
// changes the scene (it becomes frozen and massless), and so are sleeping ones.
// Bit-identity needs the same thread count on both sides, as any rerun does.
#include <cstdint>
#include <vector>

#include "dem/contact_summary.hpp"
#include "dem/sleep_tally.hpp"
#include "dem/state.hpp"
#include "dem/types.hpp"

namespace dem {

// One neighbour list, a pair per entry, in list order: rows ascending by particle,
// partners ascending within a row (as NeighborSearch builds them).
struct CheckpointPairs {
  std::vector<int> particle;         // row particle i
  std::vector<int> partner;          // sphere j
  std::vector<std::uint8_t> image;   // periodic image code of j (13: none)
  std::vector<Vec3> shear;           // tangential history (PAPER.md eq. 3)

  int size() const { return static_cast<int>(partner.size()); }
};

struct Checkpoint {
  // the scene it came from, checked on load
  int sphere_count = 0;

  State state;  // particles, bodies, walls (with the servo's filtered force), clock

  CheckpointPairs sphere_pairs;  // particle < sphere_count; every sphere has a row
  CheckpointPairs member_pairs;  // particle is an active body member
  std::vector<Vec3> wall_shear;  // [wall * sphere_count + i], empty without walls

  // when the lists were built: spheres' positions and bodies' poses then
  std::vector<Vec3> reference_position;
  std::vector<Vec3> body_reference_position;
  std::vector<Quat> body_reference_orientation;
  std::int64_t list_builds = 0;

  std::vector<int> retired;  // spheres frozen after leaving the domain, in retirement order

  // sleeping soil (Numerics::sleeping): empty and zero when it is off
  std::vector<int> asleep;         // sleeping spheres, ascending
  std::vector<double> still_time;  // per sphere: how long it has been still, s
  std::vector<Vec3> still_anchor;  // per sphere: where its still clock started
  SleepTally sleep;

  ContactSummary contacts;  // of the last force evaluation (World::last_contacts())
};

}  // namespace dem
