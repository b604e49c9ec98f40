#pragma once
// The energy ledger (Numerics::energy_ledger; off by default, and then the step loop is
// the one without it: World holds no ledger and calls none of this). When on, it follows
// every step with two read-only passes over the contacts through the scalar evaluator
// (dem/contact_law-inl.hpp, with a probe reading its intermediate values), so the
// trajectory is the same to the bit with it on or off:
//
//   before the forces (x_{n+1}, v_{n+1/2}, histories s_n): what each contact stores at
//     x_{n+1} and what the history update does to it;
//   after the second half kick (v_{n+1}): the power of every dissipative force and of
//     the walls and bodies' external inputs, summed over the step by the trapezoid rule.
//
// The balance it keeps (EnergyReport::residual):
//   E(t) - E(0) = W_walls + W_bodies - D + M,
//   E = kinetic (translation, rotation) + gravitational + stored (normal, tangential, cohesive),
//   D = normal and tangential damping + Coulomb sliding + rolling resistance,
//   M = the model's history terms (tangential stiffness change - projection - separation
//       - unlisted - removed),
// each term defined in energy_ledger.cpp. With kinetic energy at whole steps and every
// power integrated by the trapezoid rule, velocity Verlet makes the residual
// second order in dt: see tests/engine/test_energy_ledger.cpp for the bound.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dem/energy_account.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

// The ledger at one moment: the energies now, and the account since the start.
struct EnergyReport {
  double time = 0.0;
  std::int64_t step = 0;
  double translational_kinetic = 0.0, rotational_kinetic = 0.0;  // free spheres and bodies
  double gravitational = 0.0;  // -m g.x of every sphere with mass, and of bodies with gravity
  double normal_elastic = 0.0, tangential_elastic = 0.0, cohesive = 0.0;  // stored in contacts
  EnergyAccount account;

  double kinetic() const { return translational_kinetic + rotational_kinetic; }
  double stored() const { return normal_elastic + tangential_elastic + cohesive; }
  double mechanical() const { return kinetic() + gravitational + stored(); }
  double work_in() const { return account.wall_work + account.body_work; }
  double dissipated() const {
    return account.normal_damping + account.tangential_damping + account.sliding + account.rolling;
  }
  double model_change() const {
    const EnergyAccount& a = account;
    return a.stiffness_change - a.projection - a.separation - a.unlisted - a.removed;
  }
  // (E - E0) - (W - D + M): what the ledger cannot explain (integration error), J
  double residual() const { return mechanical() - account.initial - work_in() + dissipated() - model_change(); }
  // what the residual is measured against: the largest energy that changed hands, J
  double scale() const;
  // every term by name, in a fixed order (a series' columns, the run-one table)
  std::vector<std::pair<std::string, double>> lines() const;
};

class EnergyLedger {
 public:
  // At the start, or after a checkpoint was loaded: the stored energies and the contacts'
  // stiffnesses at the state as it is, advancing nothing; an account not yet started
  // starts here (its initial energy and the powers of the first trapezoid).
  void restart(const Scene& scene, State& state, const NeighborSearch& neighbors);
  // Step 4, just before the force evaluation.
  void before_forces(const Scene& scene, State& state, const NeighborSearch& neighbors);
  // After the second half kick.
  void after_step(const Scene& scene, State& state);
  // The bodies' external inputs changed outside a step (World::set_controller).
  void inputs_changed(const Scene& scene, State& state);
  // Kinetic energy that leaves with spheres retired or put to sleep (their velocity zeroed).
  static double sphere_kinetic(const Scene& scene, const State& state, int sphere);
  void removed(State& state, double energy) const { state.energy.removed += energy; }
  EnergyReport report(const Scene& scene, const State& state) const;

 private:
  // what the last evaluation of a contact left: its spring stiffness kt sqrt(R* d) and energy
  struct Carried {
    double stiffness = 0.0, stored = 0.0;
    bool touching = false;
    bool fresh = false;  // a pair the lists did not hold before their last rebuild
  };
  // a touching contact's dissipative forces at x_{n+1}, for their power at v_{n+1}
  struct Dissipative {
    int kind, i, j;  // kind: 0 sphere pair (i, j), 1 member pair (member i, sphere j), 2 wall j
    Vec3 n;
    double lever_i, lever_j, f_damping_n;
    Vec3 f_damping_t, t_roll;
  };
  struct Stored {
    double normal = 0.0, tangential = 0.0, cohesive = 0.0;
  };
  template <bool kCohesion, bool kRolling, bool kRestitution, bool kPeriodic>
  void pair_pass(const Scene& scene, State& state, const NeighborSearch& neighbors, int list, bool advance);
  template <bool kCohesion, bool kRolling, bool kRestitution>
  void wall_pass(const Scene& scene, State& state, bool advance);
  void contacts(const Scene& scene, State& state, const NeighborSearch& neighbors, bool advance);
  void carry_over(const Scene& scene, State& state, const NeighborSearch& neighbors);
  void powers(const Scene& scene, const State& state, double& normal, double& tangential, double& rolling,
              double& body) const;

  std::vector<std::uint64_t> keys_[2];  // [sphere list, member list]: (row particle, partner) per pair
  std::vector<Carried> carried_[2];     // in the lists' pair order
  std::vector<Carried> wall_carried_;   // [wall * sphere_count + sphere]
  std::int64_t builds_seen_ = -1;
  std::vector<Dissipative> dissipative_;
  std::vector<Vec3> wall_force_;  // [wall]: this step's force of the wall on the spheres
  Stored stored_;
};

}  // namespace dem
