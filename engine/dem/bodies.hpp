#pragma once
// Rigid clumps: members follow their body's pose; member forces sum into the
// body; bodies integrate with velocity Verlet, honouring locked degrees of freedom.
#include <vector>

#include "dem/scene.hpp"

namespace dem {

// Places every member of body b at the body's pose, with the body's velocity field.
void sync_members(const Scene& scene, State& state, int b);
// The same for a chosen list of members (the active ones, every step).
void sync_members(const Scene& scene, State& state, int b, const std::vector<int>& members);

// Sums member contact forces into the body (force and torque about the centre of mass),
// then adds gravity and the external inputs.
void sum_body_forces(const Scene& scene, State& state, int b, const std::vector<int>& members);

// Half kick of the body's velocity and spin with its current force and torque.
void kick_body(const Scene& scene, BodyState& body, int b, double half_dt);
// Moves the body's centre and orientation over dt.
void drift_body(const Scene& scene, BodyState& body, int b, double dt);

// World-frame inertia tensor at the body's current orientation.
Mat3 world_inertia(const Scene::Body& body, const BodyState& state);

}  // namespace dem
