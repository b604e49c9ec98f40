#include "terra/wheel_test.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "dem/bodies.hpp"
#include "terra/measurements.hpp"
#include "terra/paper_material.hpp"
#include "terra/wheel_test_parts.hpp"

namespace terra {

const char* experiment_name(Experiment e) {
  switch (e) {
    case Experiment::kSlipDrive: return "slip_drive";
    case Experiment::kDigging: return "digging";
    case Experiment::kRoughDrive: return "rough_drive";
  }
  return "unknown";
}

WheelTestParams::WheelTestParams()
    : wheel_soil(paper_wheel_soil_law()), soil_soil(paper_soil_soil_law()) {}

WheelSpec make_wheel_spec(const WheelParams& params) {
  const WheelGeometry geometry = build_wheel(params);
  WheelSpec spec;
  spec.body = wheel_body(geometry, params, dem::Vec3::Zero(), 1);
  spec.radius = params.radius;
  spec.outer_radius = outer_radius(params);
  spec.centre = dem::Vec3::Zero();
  return spec;
}

std::pair<double, double> averaging_window(const WheelTestParams& p, const TerrainProfile& profile) {
  const double end = p.rest_time + p.ramp_time + p.hold_time;
  double length = std::min(p.window, p.hold_time);
  if (p.experiment == Experiment::kRoughDrive && !profile.flat()) {
    // a whole number of profile periods at the forward speed (PAPER.md §5)
    const double period_time = profile.period() / p.forward_speed;
    const int periods = static_cast<int>(std::floor(std::min(p.window, p.hold_time) / period_time + 1e-9));
    if (periods < p.min_periods) {
      std::ostringstream os;
      os << "a rough-terrain run needs at least " << p.min_periods << " profile periods ("
         << p.min_periods * period_time << " s at " << p.forward_speed << " m/s) in its window and hold, but "
         << "window " << p.window << " s and hold " << p.hold_time << " s give " << periods;
      throw std::invalid_argument(os.str());
    }
    // min_periods 0 (smoke runs shorter than a period): the plain window
    if (periods > 0) length = periods * period_time;
  }
  return {end - length, end};
}

// The measured quantities, one column each (PAPER.md §5), in the order of Column
// (wheel_test_series.hpp). Forces and torques are averaged over the steps of each
// sample interval; poses are instantaneous.
const std::vector<SeriesColumn>& wheel_test_columns() {
  static const std::vector<SeriesColumn> c = {
      {"time", "s", "simulated time"},
      {"drawbar_pull", "N", "minus the controller's longitudinal force (PAPER.md §5), interval mean"},
      {"torque", "N m", "controller torque about y holding the spin, interval mean"},
      {"sinkage", "m", "eq. 7: z_profile(x_c) - (z_c - r), against the original profile"},
      {"slip", "1", "eq. 8: (r w - v_x)/(r w) from interval-mean w and v_x"},
      {"x", "m", "wheel centre x"},
      {"z", "m", "wheel centre z"},
      {"vx", "m/s", "forward speed, interval mean"},
      {"spin", "rad/s", "spin about y, interval mean"},
      {"contacts", "1", "wheel-soil contacts"},
      {"soil_kinetic_energy", "J", "kinetic energy of the free soil"},
      {"wall_per_sim_second", "s/s", "wall seconds per simulated second so far"},
  };
  return c;
}

// With the energy ledger, its terms as columns after the measured ones (EnergyReport::lines).
std::vector<SeriesColumn> energy_columns() {
  std::vector<SeriesColumn> c;
  for (const auto& [name, value] : dem::EnergyReport{}.lines())
    c.push_back({"energy_" + name, "J", "energy ledger (dem/energy_ledger.hpp): " + name});
  return c;
}

namespace {

dem::SceneDesc wheel_scene(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& p) {
  dem::SceneDesc d;
  const int soil = d.add_material(bed.material);
  const int steel = d.add_material(bed.material);  // members' own properties never enter
  d.set_pair_law(soil, soil, p.soil_soil);
  d.set_pair_law(soil, steel, p.wheel_soil);
  d.set_pair_law(steel, steel, p.wheel_soil);
  d.spheres = bed.spheres;
  for (auto& s : d.spheres) s.material = soil;
  const BedParams& bp = bed.params;
  // placement: atop one end (digging: atop the centre), just above the highest grain under it
  double max_d = 0.0;
  for (const auto& s : bed.spheres) max_d = std::max(max_d, 2.0 * s.radius);
  const double edge = bp.frozen_thickness > 0 ? bp.frozen_thickness : max_d;
  const double x0 = p.start_x >= 0 ? p.start_x
                    : p.experiment == Experiment::kDigging ? 0.5 * bp.length
                                                           : edge + wheel.outer_radius + max_d;
  double top = -1e9, z_lo = 1e9, z_hi = -1e9;
  for (const auto& s : bed.spheres) {
    z_lo = std::min(z_lo, s.position.z());
    z_hi = std::max(z_hi, s.position.z());
    if (std::abs(s.position.x() - x0) < wheel.outer_radius) top = std::max(top, s.position.z() + s.radius);
  }
  const dem::Vec3 start(x0, 0.5 * bp.width, top + wheel.outer_radius + p.drop_gap);
  dem::BodyDesc body = wheel.body;
  const dem::Vec3 shift = start - wheel.centre;  // the wheel's centre, not its centre of mass, goes to start
  for (auto& x : body.member_positions) x += shift;
  body.center_of_mass += shift;
  body.material = steel;
  // motion in the x-z plane, rotation about y only (digging: x locked too)
  body.locks.translation = {p.experiment == Experiment::kDigging, true, false};
  body.locks.rotation = {true, false, true};
  body.velocity.setZero();
  body.spin.setZero();
  d.bodies.push_back(std::move(body));
  d.domain = {dem::Vec3(-0.2, -0.2, z_lo - 0.05), dem::Vec3(bp.length + 0.2, bp.width + 0.2, z_hi + 0.6)};
  d.gravity = dem::Vec3(0, 0, -9.81);
  d.numerics.dt = p.dt;
  d.numerics.max_rayleigh_fraction = p.max_rayleigh_fraction;
  d.numerics.retire_escaped = true;  // a grain thrown off the bed falls out for good
  d.effects = p.effects;
  d.numerics.sleeping = p.sleeping;
  d.numerics.contact_kernel = p.contact_kernel;
  d.numerics.energy_ledger = p.energy_ledger;
  return d;
}

// 0 means automatic (k_v = m / dt, k_w = I_yy / dt); gains above k dt / m = 1 are refused.
ControllerGains resolve_gains(ControllerGains gains, double mass, double inertia_y, double dt_step) {
  if (gains.force_per_speed_error <= 0) gains.force_per_speed_error = mass / dt_step;
  if (gains.torque_per_spin_error <= 0) gains.torque_per_spin_error = inertia_y / dt_step;
  if (gains.force_per_speed_error * dt_step / mass > 1.0 + 1e-12 ||
      gains.torque_per_spin_error * dt_step / inertia_y > 1.0 + 1e-12) {
    std::ostringstream os;
    os << "controller gains too stiff for the time step: k_v dt / m = " << gains.force_per_speed_error * dt_step / mass
       << ", k_w dt / I = " << gains.torque_per_spin_error * dt_step / inertia_y << " (at most 1)";
    throw std::invalid_argument(os.str());
  }
  return gains;
}

}  // namespace

namespace wheel_test_detail {

Targets targets(const WheelTestParams& p, double radius, double t) {
  const double f = std::clamp((t - p.rest_time) / std::max(p.ramp_time, 1e-12), 0.0, 1.0);
  if (p.experiment == Experiment::kDigging) return {0.0, f * p.spin, 1.0};
  const double v = f * p.forward_speed, s = f * p.slip;
  return {v, spin_for_slip(radius, s, v), s};
}

WheelRig::WheelRig(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& p, int threads)
    : world(wheel_scene(bed, wheel, p), threads), radius(wheel.radius) {
  const dem::Scene& sc = world.scene();
  const double inertia_y = dem::world_inertia(sc.bodies[0], world.state().bodies[0])(1, 1);
  gains = resolve_gains(p.gains, sc.bodies[0].mass, inertia_y, sc.numerics.dt);
  // the controllers act on the body every step (PAPER.md §5)
  world.set_controller([&p, this](const dem::Scene&, dem::State& st) {
    dem::BodyState& b = st.bodies[0];
    const Targets want = targets(p, radius, st.time);
    control.force = p.experiment == Experiment::kDigging
                        ? 0.0 : gains.force_per_speed_error * (want.speed - b.velocity.x());
    control.torque = gains.torque_per_spin_error * (want.spin - b.spin.y());
    b.external_force = dem::Vec3(control.force, 0, 0);
    b.external_torque = dem::Vec3(0, control.torque, 0);
  });
}

}  // namespace wheel_test_detail

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

WheelTestResult run_wheel_test(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& p,
                               int threads, const WheelTestOutputs& out) {
  using namespace wheel_test_detail;
  WheelTestResult result;
  Window window = averaging_window(p, bed.params.profile);  // an early stop ends it sooner
  result.window_start = window.first;
  result.window_end = window.second;
  WheelRig rig(bed, wheel, p, threads);
  const dem::Scene& sc = rig.world.scene();
  result.effects = sc.effects.describe();
  result.soil_particles = sc.sphere_count;
  result.wheel_members = sc.particle_count() - sc.sphere_count;
  result.gains = rig.gains;

  WheelSeries series;
  step_wheel_test(rig, bed, p, out, window, series, result);
  if (result.interrupted) return result;  // statistics of a part of the run would mislead
  summarise_wheel_test(p, rig.radius, series, window, result);
  return result;
}

}  // namespace terra
