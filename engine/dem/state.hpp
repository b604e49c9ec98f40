#pragma once
// Everything that changes while stepping (after MuJoCo's mjData): per-particle arrays
// (structure of arrays: one array per field, the field's shape beside it), what each
// sphere is doing, the contact histories, the sleeping soil's clocks, rigid bodies,
// walls, clock. The Scene beside it stays constant; a checkpoint is this State plus the
// neighbour lists' topology (dem/checkpoint.hpp).
#include <cstdint>
#include <vector>

#include "dem/energy_account.hpp"
#include "dem/sleep_tally.hpp"
#include "dem/types.hpp"

namespace dem {

// What a particle does while stepping. Body members are always kFree (their body moves them).
enum class Motion : std::uint8_t {
  kFree = 0,     // integrated
  kFrozen = 1,   // frozen by the description: never moves, infinitely heavy (m* is the partner's mass)
  kAsleep = 2,   // sleeping soil: held where it lies; towards awake spheres it keeps its mass
  kRetired = 3,  // left the domain: frozen where it left and massless (Numerics::retire_escaped)
};
inline bool held(Motion m) { return m != Motion::kFree; }

struct BodyState {
  Vec3 position = Vec3::Zero();  // centre of mass
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();              // world frame
  Vec3 angular_momentum = Vec3::Zero();  // world frame, about the centre of mass
  Quat orientation = Quat::Identity();   // body frame -> world frame
  Vec3 force = Vec3::Zero();             // last total force (contacts + gravity + external)
  Vec3 torque = Vec3::Zero();            // last total torque about the centre of mass
  Vec3 contact_force = Vec3::Zero();     // contacts only
  Vec3 contact_torque = Vec3::Zero();
  Vec3 external_force = Vec3::Zero();    // input: controllers act here
  Vec3 external_torque = Vec3::Zero();
  int contacts = 0;                      // member contacts in the last force evaluation
};

struct WallState {
  Vec3 point = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double normal_force = 0.0;  // total force the particles push the wall with, along -normal
  double filtered_force = 0.0;  // what a pressure servo acts on
};

// The tangential displacement of every contact (PAPER.md eq. 3, delta s_t). Pair
// histories are in the order of the neighbour lists' pairs (NeighborSearch), which
// carry them over at every rebuild.
struct ContactHistory {
  std::vector<Vec3> sphere_pairs;  // [pair of NeighborSearch::sphere_pairs]
  std::vector<Vec3> member_pairs;  // [pair of NeighborSearch::member_pairs]
  std::vector<Vec3> walls;         // [wall * sphere_count + sphere]; empty without walls
};

// Sleeping soil's clocks (Numerics::sleeping; empty when it is off).
struct SleepClocks {
  std::vector<double> still_time;  // [sphere]: how long it has been still, s (asleep: 0)
  std::vector<Vec3> anchor;        // [sphere]: where it was when its still clock started
  SleepTally tally;
};

struct State {
  // [particle]: free and frozen spheres first, then body members
  std::vector<Vec3> position, velocity, spin, force, torque;
  std::vector<Motion> motion;
  // 1/m for the effective mass m* (PAPER.md §1b): a sphere's own, a member's body's, 0
  // for a frozen or retired sphere. It follows from the Scene and `motion`; kept here
  // because retiring changes it and the contact kernel reads it per pair.
  std::vector<double> contact_inv_mass;
  ContactHistory history;
  SleepClocks sleep;
  std::vector<BodyState> bodies;
  std::vector<WallState> walls;
  EnergyAccount energy;  // the energy ledger's sums (Numerics::energy_ledger; zero when off)
  double time = 0.0;
  std::int64_t step = 0;

  int particle_count() const { return static_cast<int>(position.size()); }
};

}  // namespace dem
