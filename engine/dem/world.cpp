#include "dem/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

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
  const Sleeping& sleeping = scene_.numerics.sleeping;
  if (sleeping.enabled)
    sleep_every_ = std::max<std::int64_t>(1, std::llround(sleeping.check_interval / scene_.numerics.dt));
  if (sleeping.enabled) {
    // a settled start: every free sphere slower than still_speed has been still for still_time
    SleepClocks& clocks = state_.sleep;
    clocks.still_time.assign(scene_.sphere_count, 0.0);
    clocks.anchor.assign(state_.position.begin(), state_.position.begin() + scene_.sphere_count);
    for (int i = 0; i < scene_.sphere_count && sleeping.settled_start; ++i)
      if (state_.motion[i] == Motion::kFree && state_.velocity[i].norm() < sleeping.still_speed)
        clocks.still_time[i] = sleeping.still_time;
  }
  // forces before the first step, without advancing the history (LIGGGHTS setup)
  neighbors_.init(scene_);
  neighbors_.build(scene_, state_, threads_);
  contacts_ = compute_forces(scene_, state_, neighbors_, work_, /*advance_history=*/false, threads_);
  apply_body_forces();
  if (scene_.numerics.energy_ledger) {
    ledger_ = std::make_unique<EnergyLedger>();
    ledger_->restart(scene_, state_, neighbors_);
  }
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
  if (ledger_) ledger_->inputs_changed(scene_, state_);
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
      kick_and_drift_spheres(scene_, state_, neighbors_.active_spheres, neighbors_.reference_position, threads_);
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

  // 3. sleep/wake decisions every few steps (sleeping soil), then the neighbour lists,
  // when something may have crossed half the skin or a sphere woke; new sleepers are
  // unlisted at the next rebuild, or at every 8th check at the latest (rebuilds cost O(N))
  bool relist = false;
  if (sleep_every_ > 0 && state_.step % sleep_every_ == 0) {
    const double kinetic = ledger_ ? sphere_kinetic_energy() : 0.0;
    const SleepChange c = update_sleep(scene_, state_, neighbors_, static_cast<double>(sleep_every_) * dt);
    relist = c.woke > 0 || (c.fell_asleep > 0 && state_.sleep.tally.checks % 8 == 0);
    if (ledger_) ledger_->removed(state_, kinetic - sphere_kinetic_energy());  // sleepers stop
  }
  if (relist || neighbors_.needs_rebuild(scene_, state_, drift.max_shift_sq))
    neighbors_.build(scene_, state_, threads_);
  lap(times_.neighbors);

  // 4. contact forces (the history advances here, once per step)
  if (ledger_) {
    lap(times_.neighbors);
    ledger_->before_forces(scene_, state_, neighbors_);
    lap(times_.energy);
  }
  contacts_ = compute_forces(scene_, state_, neighbors_, work_, /*advance_history=*/true, threads_);
  lap(times_.forces);

  // 5. controllers, then member forces summed into their bodies
  apply_body_forces();
  lap(times_.bodies);

  // 6. second half kick
  kick_spheres(scene_, state_, neighbors_.active_spheres, threads_);
  for (size_t b = 0; b < scene_.bodies.size(); ++b)
    kick_body(scene_, state_.bodies[b], static_cast<int>(b), half_dt);
  state_.step += 1;
  state_.time += dt;
  lap(times_.integrate);
  if (ledger_) {
    ledger_->after_step(scene_, state_);
    lap(times_.energy);
  }

  // 7. guards
  StepStatus status;
  if (state_.step % scene_.numerics.check_every == 0) {
    DashpotRate dashpots;
    if (scene_.effects.restitution_damping)
      dashpots = worst_dashpot_rate(scene_, state_, neighbors_, dashpot_load_, scene_.numerics.max_dashpot_rate);
    status = check_step(scene_, state_, drift, contacts_, dashpots);
    if (status.failed == Check::kLeftDomain && scene_.numerics.retire_escaped &&
        retire_escaped_spheres() > 0)
      status = check_step(scene_, state_, drift, contacts_, dashpots);  // the other checks still apply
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
  // frozen in place: infinitely heavy, not integrated, skipped by the guards. It stays
  // where it left, on the domain's face, so free spheres falling after it can land on it
  // (like on a frozen grain); with other frozen or retired spheres it exerts nothing
  // (forces.cpp), though it may stay listed against them until the next rebuild.
  int retired = 0;
  for (int i = 0; i < scene_.sphere_count; ++i) {
    if (held(state_.motion[i])) continue;
    bool outside = false;
    for (int a = 0; a < 3; ++a)
      outside |= !scene_.effects.periodic[a] &&
                 (state_.position[i][a] < scene_.domain.lo[a] || state_.position[i][a] > scene_.domain.hi[a]);
    if (!outside) continue;
    retire(i);
    ++retired;
  }
  return retired;
}

void World::retire(int i) {
  if (ledger_) ledger_->removed(state_, EnergyLedger::sphere_kinetic(scene_, state_, i));
  state_.motion[i] = Motion::kRetired;
  state_.contact_inv_mass[i] = 0.0;
  state_.velocity[i].setZero();
  state_.spin[i].setZero();
}

int World::retired_count() const {
  return static_cast<int>(std::count(state_.motion.begin(), state_.motion.end(), Motion::kRetired));
}

int World::asleep_count() const {
  return static_cast<int>(std::count(state_.motion.begin(), state_.motion.end(), Motion::kAsleep));
}

Checkpoint World::save_checkpoint() const {
  Checkpoint c;
  c.sphere_count = scene_.sphere_count;
  c.state = state_;
  neighbors_.save(c);
  c.contacts = contacts_;
  return c;
}

namespace {

std::string count(size_t k) { return std::to_string(k); }

// What each particle of a checkpoint does must fit the scene: frozen exactly where the
// description freezes, members free.
void check_motion(const Scene& sc, const std::vector<Motion>& motion) {
  for (int i = 0; i < sc.particle_count(); ++i) {
    const Motion m = motion[i];
    const bool fits = sc.frozen_in_description(i) ? m == Motion::kFrozen
                      : i >= sc.sphere_count      ? m == Motion::kFree
                                                  : m != Motion::kFrozen && m <= Motion::kRetired;
    if (!fits)
      throw SceneError("checkpoint gives particle " + std::to_string(i) + " motion " +
                       std::to_string(static_cast<int>(m)) + ", which does not fit the scene (frozen there: " +
                       (sc.frozen_in_description(i) ? "yes" : "no") + ", body member: " +
                       (i >= sc.sphere_count ? "yes" : "no") + ")");
  }
}

}  // namespace

void World::load_checkpoint(const Checkpoint& c) {
  const State& st = c.state;
  const size_t particles = static_cast<size_t>(scene_.particle_count());
  const size_t n = static_cast<size_t>(scene_.sphere_count);
  if (static_cast<size_t>(c.sphere_count) != n || st.position.size() != particles ||
      st.velocity.size() != particles || st.spin.size() != particles || st.force.size() != particles ||
      st.torque.size() != particles || st.motion.size() != particles || st.bodies.size() != scene_.bodies.size() ||
      st.walls.size() != scene_.walls.size())
    throw SceneError("checkpoint of another scene: " + count(static_cast<size_t>(c.sphere_count)) + " spheres, " +
                     count(st.position.size()) + " particles, " + count(st.bodies.size()) + " bodies and " +
                     count(st.walls.size()) + " walls, the scene has " + count(n) + ", " + count(particles) + ", " +
                     count(scene_.bodies.size()) + " and " + count(scene_.walls.size()));
  const size_t wall_history = scene_.walls.size() * n;
  if (st.history.walls.size() != wall_history || c.contacts.body_contacts.size() != scene_.bodies.size())
    throw SceneError("checkpoint does not fit the scene: " + count(st.history.walls.size()) +
                     " wall histories and " + count(c.contacts.body_contacts.size()) + " body contact counts for " +
                     count(wall_history) + " and " + count(scene_.bodies.size()));
  const SleepClocks& clocks = st.sleep;
  if ((!clocks.still_time.empty() && clocks.still_time.size() != n) || clocks.anchor.size() != clocks.still_time.size())
    throw SceneError("checkpoint has " + count(clocks.still_time.size()) + " still times and " +
                     count(clocks.anchor.size()) + " still anchors for " + count(n) + " spheres");
  check_motion(scene_, st.motion);
  neighbors_.restore(scene_, c);  // validates the lists before anything changes
  state_ = st;
  // the effective masses follow from the scene and what each sphere does
  for (size_t i = 0; i < particles; ++i)
    state_.contact_inv_mass[i] =
        state_.motion[i] == Motion::kRetired ? 0.0 : scene_.compiled_contact_inv_mass(static_cast<int>(i));
  neighbors_.collect_active_spheres(scene_, state_);  // of the checkpoint's frozen and sleeping
  contacts_ = c.contacts;
  if (ledger_) ledger_->restart(scene_, state_, neighbors_);
}

void World::sync_all_members() {
  for (size_t b = 0; b < scene_.bodies.size(); ++b) sync_members(scene_, state_, static_cast<int>(b));
}

double World::sphere_kinetic_energy() const {
  double e = 0.0;
  for (int i = 0; i < scene_.sphere_count; ++i) {
    if (held(state_.motion[i])) continue;
    const double m = scene_.mass[i];
    const double inertia = 0.4 * m * scene_.radius[i] * scene_.radius[i];
    e += 0.5 * m * state_.velocity[i].squaredNorm() + 0.5 * inertia * state_.spin[i].squaredNorm();
  }
  return e;
}

std::optional<EnergyReport> World::energy() const {
  if (!ledger_) return std::nullopt;
  return ledger_->report(scene_, state_);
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
  f.vecs(state_.history.sphere_pairs);
  f.vecs(state_.history.member_pairs);
  f.vecs(state_.history.walls);
  if (sleep_every_ > 0) {  // only then, so that hashes without sleeping stay as they were
    f.bytes(state_.motion.data(), state_.motion.size());
    f.bytes(state_.sleep.still_time.data(), state_.sleep.still_time.size() * sizeof(double));
    f.vecs(state_.sleep.anchor);
  }
  f.bytes(&state_.step, sizeof(state_.step));
  return f.h;
}

}  // namespace dem
