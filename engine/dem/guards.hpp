#pragma once
// Stability guards: a step that produced a non-finite value, an overlap beyond a
// bound, a particle outside the domain, or dashpots too stiff for the step stops the
// run with a status naming the step, the particle and the values. The engine never
// aborts on bad physics.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/forces.hpp"
#include "dem/integrate.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

enum class Check { kNone, kNonFinite, kExcessiveOverlap, kLeftDomain, kDashpotOvershoot };
const char* check_name(Check c);

struct StepStatus {
  Check failed = Check::kNone;
  std::int64_t step = 0;
  double time = 0.0;
  int particle = -1;  // index in the State
  int other = -1;     // partner particle, or -1 - wall for a wall
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double value = 0.0;  // the offending value (overlap ratio, coordinate, ...)
  double limit = 0.0;
  std::string message;

  bool ok() const { return failed == Check::kNone; }
};

// The explicit dashpots' step bound, for restitution damping (whose gamma grows with
// the overlap; the paper's form is ~1e-9 of critical and never near it). Velocity
// Verlet multiplies a damped mode's half-step velocity by 1 - dt * lambda per step, so a
// pure dashpot is stable (and takes energy out) only while dt * lambda < 2, lambda the
// largest eigenvalue of M^-1 C; a spring of frequency w beside it tightens that to
// 2 - (w dt)^2 / 2, so the bound is necessary, not sufficient. lambda is bounded per
// contact by block Gershgorin on the contact-space matrix B M^-1 B^T Gamma (the same
// nonzero eigenvalues): the sum, over every contact of its two spheres, of 3.5 gamma_t / m
// of the sphere it acts on (1/m + R^2/I of a solid sphere, the largest mobility a
// tangential force has), held spheres moving nothing. The normal dashpots are covered:
// damp_n = damp_t, so gamma_n = sqrt(kn / kt) gamma_t <= gamma_t for Poisson ratios up to
// 0.5, and a normal force has mobility 1/m. A body member counts as a solid sphere of
// the body's mass: no bound for a light clump, whose lever arms are longer.
struct DashpotRate {
  double rate = 0.0;   // the largest bound on dt * lambda over the touching contacts
  int i = -1, j = -1;  // its particles, the more loaded first (j = -1 - wall for a wall)
};
// `load` is scratch, one value per particle. When no contact's bound can exceed `below`
// (twice the most loaded sphere's share), rate is that, and i, j are not found.
DashpotRate worst_dashpot_rate(const Scene& scene, const State& state, const NeighborSearch& lists,
                               std::vector<double>& load, double below = 0.0);

// Runs the checks on what the step's stages reported; scans for the culprit only
// when a cheap summary says something is wrong.
StepStatus check_step(const Scene& scene, const State& state, const DriftSummary& drift,
                      const ContactSummary& contacts, const DashpotRate& dashpots = {});

}  // namespace dem
