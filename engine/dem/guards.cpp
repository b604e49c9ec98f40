#include "dem/guards.hpp"

#include <cmath>
#include <sstream>

namespace dem {

const char* check_name(Check c) {
  switch (c) {
    case Check::kNone: return "none";
    case Check::kNonFinite: return "non-finite value";
    case Check::kExcessiveOverlap: return "excessive overlap";
    case Check::kLeftDomain: return "particle left the domain";
  }
  return "unknown";
}

namespace {

StepStatus failure(Check c, const State& st, int particle) {
  StepStatus s;
  s.failed = c;
  s.step = st.step;
  s.time = st.time;
  s.particle = particle;
  if (particle >= 0) {
    s.position = st.position[particle];
    s.velocity = st.velocity[particle];
  }
  return s;
}

void describe(StepStatus& s, const std::string& detail) {
  std::ostringstream os;
  os << check_name(s.failed) << " at step " << s.step << " (t = " << s.time << " s): particle "
     << s.particle << " at (" << s.position.x() << ", " << s.position.y() << ", "
     << s.position.z() << ") m with velocity (" << s.velocity.x() << ", " << s.velocity.y()
     << ", " << s.velocity.z() << ") m/s; " << detail;
  s.message = os.str();
}

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

StepStatus check_step(const Scene& sc, const State& st, const DriftSummary& drift,
                      const ContactSummary& contacts) {
  // non-finite: the drift checksum carries any NaN or infinity in positions or spins
  if (!std::isfinite(drift.checksum)) {
    for (int i = 0; i < sc.sphere_count; ++i) {
      if (!finite(st.position[i]) || !finite(st.velocity[i]) || !finite(st.spin[i]) ||
          !finite(st.force[i])) {
        StepStatus s = failure(Check::kNonFinite, st, i);
        describe(s, "its position, velocity, spin or force is not finite");
        return s;
      }
    }
  }
  for (size_t b = 0; b < st.bodies.size(); ++b) {
    const BodyState& bs = st.bodies[b];
    if (!finite(bs.position) || !finite(bs.velocity) || !finite(bs.spin) || !finite(bs.force)) {
      StepStatus s = failure(Check::kNonFinite, st, sc.bodies[b].member_begin);
      s.position = bs.position;
      s.velocity = bs.velocity;
      describe(s, "rigid body " + std::to_string(b) + " '" + sc.bodies[b].name +
                      "' has a non-finite pose, velocity or force");
      return s;
    }
  }
  // overlap beyond the bound
  if (contacts.worst_overlap_ratio > sc.numerics.max_overlap_fraction) {
    StepStatus s = failure(Check::kExcessiveOverlap, st, contacts.worst_i);
    s.other = contacts.worst_j;
    s.value = contacts.worst_overlap_ratio;
    s.limit = sc.numerics.max_overlap_fraction;
    std::ostringstream os;
    os << "overlap with " << (s.other >= 0 ? "particle " + std::to_string(s.other)
                                           : "wall " + std::to_string(-1 - s.other))
       << " is " << s.value << " of the smaller radius, above the bound " << s.limit
       << " (Numerics::max_overlap_fraction); the time step may be too large for the speeds";
    describe(s, os.str());
    return s;
  }
  // leaving the domain along a non-periodic axis
  for (int a = 0; a < 3; ++a) {
    if (sc.effects.periodic[a]) continue;
    if (drift.lo[a] >= sc.domain.lo[a] && drift.hi[a] <= sc.domain.hi[a]) continue;
    for (int i = 0; i < sc.sphere_count; ++i) {
      const double x = st.position[i][a];
      if (held(st.motion[i]) || (x >= sc.domain.lo[a] && x <= sc.domain.hi[a])) continue;
      StepStatus s = failure(Check::kLeftDomain, st, i);
      s.value = x;
      s.limit = x < sc.domain.lo[a] ? sc.domain.lo[a] : sc.domain.hi[a];
      std::ostringstream os;
      os << std::string(1, "xyz"[a]) << " = " << x << " m is outside the domain ["
         << sc.domain.lo[a] << ", " << sc.domain.hi[a] << "] m";
      describe(s, os.str());
      return s;
    }
  }
  return {};
}

}  // namespace dem
