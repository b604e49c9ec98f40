#pragma once
// The engine's front door: a compiled scene, its state, and the step loop.
//
//   dem::World world(desc);            // compiles; throws SceneError on a bad scene
//   dem::StepStatus s = world.run(n);  // stops at the first failed guard
//
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "dem/checkpoint.hpp"
#include "dem/energy_ledger.hpp"
#include "dem/forces.hpp"
#include "dem/guards.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"
#include "dem/sleeping.hpp"

namespace dem {

// Wall seconds spent in each stage of the step loop since construction.
struct StageTimes {
  double integrate = 0, members = 0, neighbors = 0, forces = 0, bodies = 0, guards = 0;
  double energy = 0;  // the energy ledger's passes (Numerics::energy_ledger)
  double total() const { return integrate + members + neighbors + forces + bodies + guards + energy; }
};

class World {
 public:
  // Called every step after the contact forces, before they reach the bodies:
  // controllers set BodyState::external_force / external_torque here.
  using Controller = std::function<void(const Scene&, State&)>;

  explicit World(const SceneDesc& desc, int threads = 0);  // 0: OpenMP's default
  explicit World(CompiledScene compiled, int threads = 0);

  StepStatus step();
  StepStatus run(std::int64_t steps);  // stops early on a failed guard

  const Scene& scene() const { return scene_; }
  const State& state() const { return state_; }
  State& state() { return state_; }
  const NeighborSearch& neighbors() const { return neighbors_; }
  const ContactSummary& last_contacts() const { return contacts_; }
  int threads() const { return threads_; }
  int retired_count() const;  // spheres retired after leaving the domain
  const StageTimes& stage_times() const { return times_; }
  // Sleeping soil (Numerics::sleeping): spheres asleep now, and the run's tally so far.
  int asleep_count() const;
  const SleepTally& sleep_tally() const { return state_.sleep.tally; }

  // Also re-applies the body forces now, so the first half kick already sees it.
  void set_controller(Controller controller);

  // Moves every body member (not only the active ones) to its body's pose.
  void sync_all_members();
  // Translational plus rotational kinetic energy of the free spheres.
  double sphere_kinetic_energy() const;
  // FNV-1a hash of the whole state, contact history included (determinism tests).
  std::uint64_t state_hash() const;
  // The energy ledger now (dem/energy_ledger.hpp); empty unless Numerics::energy_ledger.
  std::optional<EnergyReport> energy() const;

  // Everything stepping changes (dem/checkpoint.hpp). A World of the same scene
  // description (at any thread count) that loads it steps on bit for bit as this one
  // would. Loading replaces the state (what each sphere does included: retired and
  // sleeping spheres come and go with it) and the lists; it neither calls the
  // controller nor recomputes forces. Throws SceneError when the checkpoint is of
  // another scene (particle, sphere, body or wall counts, a frozen sphere that is not
  // frozen in the scene or the other way round, lists out of range).
  Checkpoint save_checkpoint() const;
  void load_checkpoint(const Checkpoint& checkpoint);

 private:
  void setup();
  void apply_body_forces();
  int retire_escaped_spheres();
  void retire(int sphere);  // frozen where it is, massless, never integrated again

  const Scene scene_;
  State state_;
  NeighborSearch neighbors_;
  ForceWorkspace work_;
  ContactSummary contacts_;
  std::vector<double> dashpot_load_;  // scratch of the dashpot guard (restitution damping)
  Controller controller_;
  std::unique_ptr<EnergyLedger> ledger_;  // null unless Numerics::energy_ledger
  int threads_ = 1;
  std::int64_t sleep_every_ = 0;  // steps between sleep/wake decisions; 0: sleeping off
  StageTimes times_;
};

}  // namespace dem
