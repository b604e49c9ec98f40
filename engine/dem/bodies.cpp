#include "dem/bodies.hpp"

#include <cmath>

namespace dem {

namespace {

void place_member(State& state, const Scene::Body& body, const BodyState& bs,
                  const Mat3& rot, int m) {
  const Vec3 arm = rot * body.member_offsets[m - body.member_begin];
  state.position[m] = bs.position + arm;
  state.velocity[m] = bs.velocity + bs.spin.cross(arm);
  state.spin[m] = bs.spin;
}

// Rotation by the vector angle*axis (exact exponential map).
Quat rotation_from_vector(const Vec3& rv) {
  const double angle = rv.norm();
  if (angle < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, rv / angle));
}

// Spin from angular momentum at an orientation: w = R I^-1 R^T L.
Vec3 spin_from_momentum(const Scene::Body& body, const Quat& q, const Vec3& L) {
  const Mat3 rot = q.toRotationMatrix();
  return rot * (rot.transpose() * L).cwiseQuotient(body.principal_inertia);
}

}  // namespace

Mat3 world_inertia(const Scene::Body& body, const BodyState& state) {
  const Mat3 rot = state.orientation.toRotationMatrix();
  return rot * body.principal_inertia.asDiagonal() * rot.transpose();
}

void sync_members(const Scene& scene, State& state, int b) {
  const Scene::Body& body = scene.bodies[b];
  const BodyState& bs = state.bodies[b];
  const Mat3 rot = bs.orientation.toRotationMatrix();
  for (int m = body.member_begin; m < body.member_end; ++m) place_member(state, body, bs, rot, m);
}

void sync_members(const Scene& scene, State& state, int b, const std::vector<int>& members) {
  const Scene::Body& body = scene.bodies[b];
  const BodyState& bs = state.bodies[b];
  const Mat3 rot = bs.orientation.toRotationMatrix();
  for (int m : members) place_member(state, body, bs, rot, m);
}

void sum_body_forces(const Scene& scene, State& state, int b, const std::vector<int>& members) {
  const Scene::Body& body = scene.bodies[b];
  BodyState& bs = state.bodies[b];
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  for (int m : members) {
    force += state.force[m];
    torque += (state.position[m] - bs.position).cross(state.force[m]) + state.torque[m];
  }
  bs.contact_force = force;
  bs.contact_torque = torque;
  bs.force = force + bs.external_force;
  if (body.gravity) bs.force += body.mass * scene.gravity;
  bs.torque = torque + bs.external_torque;
}

void kick_body(const Scene& scene, BodyState& bs, int b, double half_dt) {
  const Scene::Body& body = scene.bodies[b];
  for (int a = 0; a < 3; ++a)
    if (!body.locks.translation[a]) bs.velocity[a] += half_dt * bs.force[a] / body.mass;
  if (!body.locks.any_rotation()) {
    // free rotation: angular momentum is the integrated quantity (exact when torque-free)
    bs.angular_momentum += half_dt * bs.torque;
    bs.spin = spin_from_momentum(body, bs.orientation, bs.angular_momentum);
    return;
  }
  // constrained rotation: only the free world axes spin, each with its own inertia
  const Mat3 inertia = world_inertia(body, bs);
  for (int a = 0; a < 3; ++a) {
    if (body.locks.rotation[a]) {
      bs.spin[a] = 0.0;
    } else {
      bs.spin[a] += half_dt * bs.torque[a] / inertia(a, a);
    }
  }
  bs.angular_momentum = inertia * bs.spin;
}

void drift_body(const Scene& scene, BodyState& bs, int b, double dt) {
  const Scene::Body& body = scene.bodies[b];
  for (int a = 0; a < 3; ++a)
    if (!body.locks.translation[a]) bs.position[a] += dt * bs.velocity[a];
  if (!body.locks.any_rotation()) {
    // implicit midpoint in the orientation: the spin at the half-rotated pose
    const Quat half = (rotation_from_vector(0.5 * dt * bs.spin) * bs.orientation).normalized();
    const Vec3 mid_spin = spin_from_momentum(body, half, bs.angular_momentum);
    bs.orientation = (rotation_from_vector(dt * mid_spin) * bs.orientation).normalized();
    bs.spin = spin_from_momentum(body, bs.orientation, bs.angular_momentum);
  } else {
    bs.orientation = (rotation_from_vector(dt * bs.spin) * bs.orientation).normalized();
  }
}

}  // namespace dem
