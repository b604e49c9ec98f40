#pragma once
// "Settled" as a stated criterion, not a step count (PAPER.md §3): the mean
// kinetic energy per free particle stays below a fraction of m g d (the energy to
// lift an average grain by its diameter) for a hold time, and, when a pressure
// servo is present, its filtered force is within a tolerance of the target.
#include <string>

#include "dem/world.hpp"

namespace terra {

struct SettleCriterion {
  // mean KE per particle < this x m g d. With the paper's nearly undamped contacts
  // (PAPER.md §1b) caged grains keep rattling at a few mm/s: a poured block of the
  // paper's soil levels off near 1e-4 and never reaches zero, so 3e-4 means "at
  // that plateau" (rms speed ~ 6 mm/s for 6 mm grains).
  double energy_fraction = 3e-4;
  double hold_time = 0.05;        // s the condition must hold
  double min_time = 0.05;         // s before the first check counts
  double max_time = 3.0;          // s; stop and report "not met" after this
  double check_interval = 0.005;  // s between checks
  double servo_tolerance = 0.02;  // relative lid-force error allowed
};

struct SettleReport {
  bool met = false;
  double simulated_time = 0.0;       // s spent in this stage
  double energy_per_particle = 0.0;  // J, at the end
  double energy_limit = 0.0;         // J
  double max_speed = 0.0;            // m/s, at the end
  dem::StepStatus status;            // a failed guard ends the stage early
  std::string describe() const;
};

// Steps the world until the criterion holds (or the time cap, or a failed guard).
SettleReport settle(dem::World& world, const SettleCriterion& criterion);

}  // namespace terra
