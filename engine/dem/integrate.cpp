#include "dem/integrate.hpp"

#include <omp.h>

#include <algorithm>

namespace dem {

DriftSummary kick_and_drift_spheres(const Scene& sc, State& st, const std::vector<int>& spheres,
                                    const std::vector<Vec3>& reference, int threads) {
  const int n = static_cast<int>(spheres.size());
  const double dt = sc.numerics.dt, half_dt = 0.5 * dt;
  std::vector<DriftSummary> parts(threads);
#pragma omp parallel num_threads(threads)
  {
    DriftSummary local;
#pragma omp for schedule(static)
    for (int k = 0; k < n; ++k) {
      const int i = spheres[k];
      if (held(st.motion[i])) continue;
      st.velocity[i] += (half_dt * sc.inv_mass[i]) * st.force[i];
      st.spin[i] += (half_dt * sc.inv_inertia[i]) * st.torque[i];
      st.position[i] += dt * st.velocity[i];
      local.max_shift_sq = std::max(local.max_shift_sq, (st.position[i] - reference[i]).squaredNorm());
      local.checksum += st.position[i].sum() + st.spin[i].sum();
      local.lo = local.lo.cwiseMin(st.position[i]);
      local.hi = local.hi.cwiseMax(st.position[i]);
    }
    parts[omp_get_thread_num()] = local;
  }
  DriftSummary total;
  for (const DriftSummary& p : parts) {  // thread order: deterministic
    total.max_shift_sq = std::max(total.max_shift_sq, p.max_shift_sq);
    total.checksum += p.checksum;
    total.lo = total.lo.cwiseMin(p.lo);
    total.hi = total.hi.cwiseMax(p.hi);
  }
  return total;
}

void kick_spheres(const Scene& sc, State& st, const std::vector<int>& spheres, int threads) {
  const int n = static_cast<int>(spheres.size());
  const double half_dt = 0.5 * sc.numerics.dt;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int k = 0; k < n; ++k) {
    const int i = spheres[k];
    if (held(st.motion[i])) continue;  // as in the first half kick: a frozen sphere keeps v = 0
    st.velocity[i] += (half_dt * sc.inv_mass[i]) * st.force[i];
    st.spin[i] += (half_dt * sc.inv_inertia[i]) * st.torque[i];
  }
}

void move_walls(const Scene& sc, State& st, double dt) {
  for (size_t w = 0; w < sc.walls.size(); ++w) {
    const Scene::Wall& wall = sc.walls[w];
    WallState& ws = st.walls[w];
    if (wall.servo) {
      // speed proportional to the force error, capped; moves along the normal
      // (into the particles) while they push less than the target
      const PressureServo& s = *wall.servo;
      const double target = s.target_pressure * s.area;
      const double blend = s.filter_time > 0 ? std::min(1.0, dt / s.filter_time) : 1.0;
      ws.filtered_force += blend * (ws.normal_force - ws.filtered_force);
      const double error = std::clamp(s.gain * (target - ws.filtered_force) / target, -1.0, 1.0);
      ws.velocity = wall.normal * (s.max_speed * error);
    }
    ws.point += dt * ws.velocity;
  }
}

}  // namespace dem
