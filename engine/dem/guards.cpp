#include "dem/guards.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/contact_view.hpp"

namespace dem {

const char* check_name(Check c) {
  switch (c) {
    case Check::kNone: return "none";
    case Check::kNonFinite: return "non-finite value";
    case Check::kExcessiveOverlap: return "excessive overlap";
    case Check::kLeftDomain: return "particle left the domain";
    case Check::kDashpotOvershoot: return "dashpots too stiff for the time step";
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

// A contact's failure: the particle, its partner (-1 - wall for a wall), the value and bound.
StepStatus contact_failure(Check c, const State& st, int particle, int other, double value, double limit) {
  StepStatus s = failure(c, st, particle);
  s.other = other;
  s.value = value;
  s.limit = limit;
  return s;
}

std::string partner_name(int other) {
  return other >= 0 ? "particle " + std::to_string(other) : "wall " + std::to_string(-1 - other);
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

// 1/m + R^2/I of a solid sphere, the largest lever a tangential force has on it
constexpr double kTangentialMobility = 3.5;

// gamma_t of a touching contact at overlap d (eqs. 1 and 3, restitution form)
double tangential_gamma(const law::Coefficients<Lanes>& c, double m_eff, double r_eff, double d) {
  const double p = std::sqrt(r_eff * d);
  double gamma_n = 0.0, gamma_t = 0.0;
  law::dashpots<Lanes, true>(c, m_eff, p, c.kn * p, c.kt * p, gamma_n, gamma_t);
  return gamma_t;
}

// Calls visit(i, j, gamma_t) for every touching listed pair (j = -1 - w for wall w): the
// contacts the force loop evaluates, with its overlap, R* and m*. Sliding contacts, whose
// tangential dashpot is off, are counted too: their sliding may end within the step.
template <class Visit>
void for_each_touching(const Scene& sc, const State& st, const NeighborSearch& nb, Visit&& visit) {
  const ContactView cv(sc, st, nb.wrap);
  const bool periodic = sc.effects.any_periodic();
  for (const PairList* list : {&nb.sphere_pairs, &nb.member_pairs}) {
    for (int r = 0; r < list->rows(); ++r) {
      const int i = list->row_particle[r];
      const law::Side<Lanes> si = cv.contact_side(i);
      for (int k = list->offsets[r]; k < list->offsets[r + 1]; ++k) {
        const int j = list->partner[k];
        const law::V3<double> shift = periodic ? lanes(cv.image_shift[list->image[k]]) : law::V3<double>{0, 0, 0};
        const law::PairGeometry<Lanes> g = law::pair_geometry<Lanes, true>(si, cv.contact_side(j), shift);
        if (!g.touching) continue;
        const double d = g.rsum - std::sqrt(law::squared_norm(g.dx));
        const law::Effective<Lanes> eff = law::effective_radius_and_mass<Lanes>(sc.radius[i], sc.radius[j], g);
        visit(i, j, tangential_gamma(cv.coefficients(sc.material[i], sc.material[j]), eff.mass, eff.radius, d));
      }
    }
  }
  for (std::size_t w = 0; w < sc.walls.size(); ++w) {
    const law::V3<double> point = lanes(st.walls[w].point), normal = lanes(sc.walls[w].normal);
    for (int i = 0; i < sc.sphere_count; ++i) {
      if (held(st.motion[i])) continue;  // walls leave held spheres alone (forces.cpp)
      const law::WallGeometry<Lanes> g = law::wall_geometry<Lanes>(cv.contact_side(i), point, normal);
      if (!g.touching) continue;
      visit(i, -1 - static_cast<int>(w),
            tangential_gamma(cv.coefficients(sc.material[i], sc.walls[w].material), 1.0 / st.contact_inv_mass[i],
                             sc.radius[i], g.d));
    }
  }
}

}  // namespace

DashpotRate worst_dashpot_rate(const Scene& sc, const State& st, const NeighborSearch& nb, std::vector<double>& load,
                               double below) {
  load.assign(st.position.size(), 0.0);
  const double dt = sc.numerics.dt;
  // what a tangential force moves: nothing of a held sphere (an asleep one keeps its mass
  // in m* but is not integrated), 3.5 / m of a free one
  const auto share = [&](int p, double gamma_t) {
    return held(st.motion[p]) ? 0.0 : kTangentialMobility * gamma_t * st.contact_inv_mass[p] * dt;
  };
  double most = 0.0;
  for_each_touching(sc, st, nb, [&](int i, int j, double gamma_t) {
    most = std::max(most, load[i] += share(i, gamma_t));
    if (j >= 0) most = std::max(most, load[j] += share(j, gamma_t));
  });
  DashpotRate worst;
  if (2.0 * most <= below) {  // no pair's sum can pass it
    worst.rate = 2.0 * most;
    return worst;
  }
  for_each_touching(sc, st, nb, [&](int i, int j, double) {
    const double other = j >= 0 ? load[j] : 0.0;
    if (load[i] + other <= worst.rate) return;
    worst = other > load[i] ? DashpotRate{load[i] + other, j, i} : DashpotRate{load[i] + other, i, j};
  });
  return worst;
}

StepStatus check_step(const Scene& sc, const State& st, const DriftSummary& drift,
                      const ContactSummary& contacts, const DashpotRate& dashpots) {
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
    StepStatus s = contact_failure(Check::kExcessiveOverlap, st, contacts.worst_i, contacts.worst_j,
                                   contacts.worst_overlap_ratio, sc.numerics.max_overlap_fraction);
    std::ostringstream os;
    os << "overlap with " << partner_name(s.other) << " is " << s.value << " of the smaller radius, above the bound "
       << s.limit << " (Numerics::max_overlap_fraction); the time step may be too large for the speeds";
    describe(s, os.str());
    return s;
  }
  if (dashpots.rate > sc.numerics.max_dashpot_rate) {
    StepStatus s = contact_failure(Check::kDashpotOvershoot, st, dashpots.i, dashpots.j, dashpots.rate,
                                   sc.numerics.max_dashpot_rate);
    std::ostringstream os;
    os << "the tangential dashpots of its contact with " << partner_name(s.other) << " damp at dt * rate = " << s.value
       << " per step at most, above the bound " << s.limit
       << " (Numerics::max_dashpot_rate): the explicit dashpots may be unstable there and put energy in; "
          "this check passes in this state below a time step of "
       << sc.numerics.dt * s.limit / s.value << " s (less where the load grows)";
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
