#pragma once
// What the energy ledger (dem/energy_ledger.hpp, Numerics::energy_ledger) has summed since
// the scene started: the work done on it, the energy it dissipated, what the contact
// model's discrete history added or removed, and the last step's powers for the
// trapezoid rule. Part of the State (a checkpoint carries it, so a resumed ledger goes on
// where it stopped); all zero while the ledger is off.
#include <vector>

#include "dem/types.hpp"

namespace dem {

struct EnergyAccount {
  bool started = false;
  double initial = 0.0;                // kinetic + gravitational + stored at the start, J
  double initial_gravitational = 0.0;  // its gravitational part (whose zero is arbitrary)

  // work done on the particles since the start, J
  double wall_work = 0.0;  // by walls that move (prescribed or servoed)
  double body_work = 0.0;  // by bodies' external forces and torques (the controllers)

  // dissipated since the start, J (positive: energy left the system)
  double normal_damping = 0.0;      // eq. 1's dashpot
  double tangential_damping = 0.0;  // eq. 3's dashpot (sticking contacts only)
  double sliding = 0.0;             // eq. 4: Coulomb sliding
  double rolling = 0.0;             // eq. 6: cdt rolling resistance

  // what the model's discrete history does to the stored energy, J
  double stiffness_change = 0.0;  // added: eq. 3's k_t = kt sqrt(R* d) changes under a held spring
  double projection = 0.0;        // removed: the history turned into the new tangent plane
  double separation = 0.0;        // removed: the history dropped when a contact opens
  double unlisted = 0.0;          // removed: touching pairs of held spheres left out of the lists, net of relisted ones
  double removed = 0.0;           // removed: kinetic energy of spheres retired or put to sleep

  // the last step's dissipative and external powers, W (trapezoid rule), and wall forces
  double last_normal_damping_power = 0.0, last_tangential_damping_power = 0.0, last_rolling_power = 0.0,
         last_body_power = 0.0;
  std::vector<Vec3> last_wall_force;  // [wall]: force of the wall on the spheres, N

  // All of it as numbers (checkpoint files) and back; from_values throws
  // std::invalid_argument on a list of another length.
  std::vector<double> values() const;
  static EnergyAccount from_values(const std::vector<double>& values);
};

}  // namespace dem
