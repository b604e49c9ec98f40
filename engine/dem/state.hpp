#pragma once
// Everything that changes while stepping (after MuJoCo's mjData): per-particle
// arrays (structure of arrays), rigid bodies, walls, clock. Contact history is
// owned by the neighbour list (it travels with its pair).
#include <cstdint>
#include <vector>

#include "dem/types.hpp"

namespace dem {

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

struct State {
  // one entry per particle: free and frozen spheres first, then body members
  std::vector<Vec3> position, velocity, spin, force, torque;
  std::vector<BodyState> bodies;
  std::vector<WallState> walls;
  double time = 0.0;
  std::int64_t step = 0;

  int particle_count() const { return static_cast<int>(position.size()); }
};

}  // namespace dem
