#pragma once
// Stability guards: a step that produced a non-finite value, an overlap beyond a
// bound, or a particle outside the domain stops the run with a status naming
// the step, the particle and the values. The engine never aborts on bad physics.
#include <cstdint>
#include <string>

#include "dem/forces.hpp"
#include "dem/integrate.hpp"
#include "dem/scene.hpp"

namespace dem {

enum class Check { kNone, kNonFinite, kExcessiveOverlap, kLeftDomain };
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

// Runs the checks on what the step's stages reported; scans for the culprit only
// when a cheap summary says something is wrong.
StepStatus check_step(const Scene& scene, const State& state, const DriftSummary& drift,
                      const ContactSummary& contacts);

}  // namespace dem
