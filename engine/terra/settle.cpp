#include "terra/settle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace terra {

std::string SettleReport::describe() const {
  std::ostringstream os;
  os << (met ? "settled" : "NOT settled") << " after " << simulated_time << " s: kinetic energy "
     << energy_per_particle << " J per particle (limit " << energy_limit << "), max speed "
     << max_speed << " m/s";
  if (!status.ok()) os << "; stopped: " << status.message;
  return os.str();
}

namespace {

struct Sample {
  double energy_per_particle;
  double max_speed;
  bool servo_on_target;
};

Sample sample(const dem::World& world, double servo_tolerance) {
  const dem::Scene& sc = world.scene();
  const dem::State& st = world.state();
  int free_count = 0;
  double max_speed = 0.0;
  for (int i = 0; i < sc.sphere_count; ++i) {
    if (dem::held(world.state().motion[i])) continue;
    ++free_count;
    max_speed = std::max(max_speed, st.velocity[i].norm());
  }
  bool on_target = true;
  for (size_t w = 0; w < sc.walls.size(); ++w) {
    if (!sc.walls[w].servo) continue;
    const double target = sc.walls[w].servo->target_pressure * sc.walls[w].servo->area;
    on_target &= std::abs(st.walls[w].filtered_force - target) <= servo_tolerance * target;
  }
  return {world.sphere_kinetic_energy() / std::max(1, free_count), max_speed, on_target};
}

}  // namespace

SettleReport settle(dem::World& world, const SettleCriterion& c) {
  const dem::Scene& sc = world.scene();
  // energy scale: an average free grain lifted by its diameter against gravity
  double mass = 0.0, diameter = 0.0;
  int free_count = 0;
  for (int i = 0; i < sc.sphere_count; ++i) {
    if (dem::held(world.state().motion[i])) continue;
    mass += sc.mass[i];
    diameter += 2.0 * sc.radius[i];
    ++free_count;
  }
  SettleReport report;
  if (free_count == 0) {
    report.met = true;
    return report;
  }
  const double g = std::max(sc.gravity.norm(), 1e-12);
  report.energy_limit = c.energy_fraction * (mass / free_count) * g * (diameter / free_count);

  const double dt = sc.numerics.dt;
  const auto steps_per_check = std::max<std::int64_t>(1, std::llround(c.check_interval / dt));
  const double start = world.state().time;
  double held = 0.0;
  while (true) {
    report.status = world.run(steps_per_check);
    const double elapsed = world.state().time - start;
    const Sample s = sample(world, c.servo_tolerance);
    report.simulated_time = elapsed;
    report.energy_per_particle = s.energy_per_particle;
    report.max_speed = s.max_speed;
    if (!report.status.ok()) return report;
    const bool quiet = s.energy_per_particle < report.energy_limit && s.servo_on_target;
    held = quiet && elapsed >= c.min_time ? held + static_cast<double>(steps_per_check) * dt : 0.0;
    if (held >= c.hold_time) {
      report.met = true;
      return report;
    }
    if (elapsed >= c.max_time) return report;
  }
}

}  // namespace terra
