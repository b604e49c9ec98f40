#include "dem/world.hpp"

#include <omp.h>

#include <cstring>

#include "dem/bodies.hpp"
#include "dem/integrate.hpp"

namespace dem {

World::World(const SceneDesc& desc, int threads) : World(compile(desc), threads) {}

World::World(CompiledScene compiled, int threads)
    : scene_(std::move(compiled.scene)), state_(std::move(compiled.state)),
      threads_(threads > 0 ? threads : omp_get_max_threads()) {
  setup();
}

void World::setup() {
  // forces before the first step, without advancing the history (LIGGGHTS setup)
  neighbors_.init(scene_);
  neighbors_.build(scene_, state_, threads_);
  contacts_ = compute_forces(scene_, state_, neighbors_, work_, /*advance_history=*/false, threads_);
  apply_body_forces();
}

void World::apply_body_forces() {
  if (controller_) controller_(scene_, state_);
  for (size_t b = 0; b < scene_.bodies.size(); ++b)
    sum_body_forces(scene_, state_, static_cast<int>(b), neighbors_.active_members[b]);
  for (size_t b = 0; b < scene_.bodies.size(); ++b)
    state_.bodies[b].contacts = contacts_.body_contacts[b];
}

void World::set_controller(Controller controller) {
  controller_ = std::move(controller);
  apply_body_forces();
}

StepStatus World::step() {
  const double dt = scene_.numerics.dt;
  const double half_dt = 0.5 * dt;
  double clock = omp_get_wtime();
  auto lap = [&clock](double& stage) {
    const double now = omp_get_wtime();
    stage += now - clock;
    clock = now;
  };

  // 1. first half kick and drift: spheres, bodies, walls
  const DriftSummary drift =
      kick_and_drift_spheres(scene_, state_, neighbors_.reference_position, threads_);
  for (size_t b = 0; b < scene_.bodies.size(); ++b) {
    kick_body(scene_, state_.bodies[b], static_cast<int>(b), half_dt);
    drift_body(scene_, state_.bodies[b], static_cast<int>(b), dt);
  }
  move_walls(scene_, state_, dt);
  lap(times_.integrate);

  // 2. active body members follow their body's new pose
  for (size_t b = 0; b < scene_.bodies.size(); ++b)
    sync_members(scene_, state_, static_cast<int>(b), neighbors_.active_members[b]);
  lap(times_.members);

  // 3. neighbour lists, when something may have crossed half the skin
  if (neighbors_.needs_rebuild(scene_, state_, drift.max_shift_sq))
    neighbors_.build(scene_, state_, threads_);
  lap(times_.neighbors);

  // 4. contact forces (the history advances here, once per step)
  contacts_ = compute_forces(scene_, state_, neighbors_, work_, /*advance_history=*/true, threads_);
  lap(times_.forces);

  // 5. controllers, then member forces summed into their bodies
  apply_body_forces();
  lap(times_.bodies);

  // 6. second half kick
  kick_spheres(scene_, state_, threads_);
  for (size_t b = 0; b < scene_.bodies.size(); ++b)
    kick_body(scene_, state_.bodies[b], static_cast<int>(b), half_dt);
  state_.step += 1;
  state_.time += dt;
  lap(times_.integrate);

  // 7. guards
  StepStatus status;
  if (state_.step % scene_.numerics.check_every == 0) {
    status = check_step(scene_, state_, drift, contacts_);
    if (status.failed == Check::kLeftDomain && scene_.numerics.retire_escaped &&
        retire_escaped_spheres() > 0)
      status = check_step(scene_, state_, drift, contacts_);  // the other checks still apply
  }
  lap(times_.guards);
  return status;
}

StepStatus World::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) {
    StepStatus status = step();
    if (!status.ok()) return status;
  }
  return {};
}

int World::retire_escaped_spheres() {
  // frozen in place: infinitely heavy, not integrated, skipped by the guards; far from
  // everything, so it takes part in no contact
  int retired = 0;
  for (int i = 0; i < scene_.sphere_count; ++i) {
    if (scene_.frozen[i]) continue;
    bool outside = false;
    for (int a = 0; a < 3; ++a)
      outside |= !scene_.effects.periodic[a] &&
                 (state_.position[i][a] < scene_.domain.lo[a] || state_.position[i][a] > scene_.domain.hi[a]);
    if (!outside) continue;
    scene_.frozen[i] = 1;
    scene_.mass[i] = scene_.inv_mass[i] = scene_.inv_inertia[i] = scene_.contact_inv_mass[i] = 0.0;
    state_.velocity[i].setZero();
    state_.spin[i].setZero();
    ++retired;
  }
  retired_ += retired;
  return retired;
}

void World::sync_all_members() {
  for (size_t b = 0; b < scene_.bodies.size(); ++b) sync_members(scene_, state_, static_cast<int>(b));
}

double World::sphere_kinetic_energy() const {
  double e = 0.0;
  for (int i = 0; i < scene_.sphere_count; ++i) {
    if (scene_.frozen[i]) continue;
    const double m = scene_.mass[i];
    const double inertia = 0.4 * m * scene_.radius[i] * scene_.radius[i];
    e += 0.5 * m * state_.velocity[i].squaredNorm() + 0.5 * inertia * state_.spin[i].squaredNorm();
  }
  return e;
}

namespace {
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  }
  void vecs(const std::vector<Vec3>& v) { bytes(v.data(), v.size() * sizeof(Vec3)); }
};
}  // namespace

std::uint64_t World::state_hash() const {
  Fnv1a f;
  f.vecs(state_.position);
  f.vecs(state_.velocity);
  f.vecs(state_.spin);
  for (const BodyState& b : state_.bodies) {
    f.bytes(b.position.data(), sizeof(double) * 3);
    f.bytes(b.velocity.data(), sizeof(double) * 3);
    f.bytes(b.spin.data(), sizeof(double) * 3);
    f.bytes(b.orientation.coeffs().data(), sizeof(double) * 4);
  }
  for (const WallState& w : state_.walls) f.bytes(w.point.data(), sizeof(double) * 3);
  f.vecs(neighbors_.sphere_pairs.shear);
  f.vecs(neighbors_.member_pairs.shear);
  f.vecs(work_.wall_shear);
  f.bytes(&state_.step, sizeof(state_.step));
  return f.h;
}

}  // namespace dem
