#include "terra/wheel_test.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <ctime>

#include "dem/bodies.hpp"
#include "terra/checkpoint_file.hpp"
#include "terra/early_stop.hpp"
#include "terra/measurements.hpp"
#include "terra/paper_material.hpp"
#include "terra/snapshot.hpp"
#include "terra/time_series.hpp"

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

namespace {

// The measured quantities, one column each (PAPER.md §5). Forces and torques are
// averaged over the steps of each sample interval; poses are instantaneous.
const std::vector<SeriesColumn>& measured_columns() {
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

// With the energy ledger, its terms follow (dem::EnergyReport::lines, at the sample).
std::vector<SeriesColumn> columns(bool energy) {
  std::vector<SeriesColumn> c = measured_columns();
  if (energy)
    for (const auto& [name, value] : dem::EnergyReport{}.lines())
      c.push_back({"energy_" + name, "J", "energy ledger (dem/energy_ledger.hpp): " + name});
  return c;
}

dem::SceneDesc wheel_scene(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& p,
                           dem::Vec3& start) {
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
  start = dem::Vec3(x0, 0.5 * bp.width, top + wheel.outer_radius + p.drop_gap);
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

// What the controllers want at time t: rest, a linear ramp, then hold.
struct Targets {
  double speed, spin, slip;
};
Targets targets(const WheelTestParams& p, double radius, double t) {
  const double f = std::clamp((t - p.rest_time) / std::max(p.ramp_time, 1e-12), 0.0, 1.0);
  if (p.experiment == Experiment::kDigging) return {0.0, f * p.spin, 1.0};
  const double v = f * p.forward_speed, s = f * p.slip;
  return {v, spin_for_slip(radius, s, v), s};
}

}  // namespace

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

WheelTestResult run_wheel_test(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& p,
                               int threads, const WheelTestOutputs& out) {
  WheelTestResult result;
  auto window = averaging_window(p, bed.params.profile);  // an early stop ends it sooner
  result.window_start = window.first;
  result.window_end = window.second;
  dem::Vec3 start;
  dem::World world(wheel_scene(bed, wheel, p, start), threads);
  const dem::Scene& sc = world.scene();
  result.effects = sc.effects.describe();
  result.soil_particles = sc.sphere_count;
  result.wheel_members = sc.particle_count() - sc.sphere_count;

  // the controllers act on the body every step (PAPER.md §5)
  const double mass = sc.bodies[0].mass;
  const double inertia_y = dem::world_inertia(sc.bodies[0], world.state().bodies[0])(1, 1);
  const double dt_step = sc.numerics.dt;
  ControllerGains gains = p.gains;
  if (gains.force_per_speed_error <= 0) gains.force_per_speed_error = mass / dt_step;
  if (gains.torque_per_spin_error <= 0) gains.torque_per_spin_error = inertia_y / dt_step;
  if (gains.force_per_speed_error * dt_step / mass > 1.0 + 1e-12 ||
      gains.torque_per_spin_error * dt_step / inertia_y > 1.0 + 1e-12) {
    std::ostringstream os;
    os << "controller gains too stiff for the time step: k_v dt / m = " << gains.force_per_speed_error * dt_step / mass
       << ", k_w dt / I = " << gains.torque_per_spin_error * dt_step / inertia_y << " (at most 1)";
    throw std::invalid_argument(os.str());
  }
  result.gains = gains;
  struct Control {
    double force = 0.0, torque = 0.0;
  } control;
  const double r = wheel.radius;
  world.set_controller([&p, &control, gains, r](const dem::Scene&, dem::State& st) {
    dem::BodyState& b = st.bodies[0];
    const Targets want = targets(p, r, st.time);
    control.force = p.experiment == Experiment::kDigging
                        ? 0.0 : gains.force_per_speed_error * (want.speed - b.velocity.x());
    control.torque = gains.torque_per_spin_error * (want.spin - b.spin.y());
    b.external_force = dem::Vec3(control.force, 0, 0);
    b.external_torque = dem::Vec3(0, control.torque, 0);
  });

  const std::vector<SeriesColumn> column_set = columns(p.energy_ledger);
  std::vector<std::vector<double>> series(column_set.size());
  const double total = p.rest_time + p.ramp_time + p.hold_time;
  const double dt = sc.numerics.dt;
  const auto steps = static_cast<std::int64_t>(std::llround(total / dt));
  const auto per_sample = std::max<std::int64_t>(1, std::llround(p.sample_interval / dt));
  const EarlyStop early_stop(p, bed.params.profile, window, static_cast<double>(per_sample) * dt);
  const auto per_snapshot = std::max<std::int64_t>(1, std::llround(out.snapshot_interval / dt));
  double sum_force = 0, sum_torque = 0, sum_v = 0, sum_w = 0;
  double wall_before = 0.0;  // wall seconds of the processes before a resume
  std::vector<double> snapshot_times;  // of a resumed run's earlier snapshots

  // a checkpoint holds the world and, as extras, this loop's own state; the run's
  // shape guards against a fingerprint reused for other parameters
  const std::vector<double> shape = {static_cast<double>(steps), static_cast<double>(per_sample),
                                     static_cast<double>(per_snapshot), static_cast<double>(series.size())};
  if (out.checkpoint && std::filesystem::exists(*out.checkpoint)) {
    LoadedCheckpoint loaded = read_checkpoint(*out.checkpoint, out.checkpoint_fingerprint);
    CheckpointExtras& x = loaded.extras;
    const auto fetch = [&](const std::string& name, std::optional<size_t> size) -> std::vector<double>& {
      const auto it = x.find(name);
      if (it == x.end() || (size && it->second.size() != *size))
        throw CheckpointError(out.checkpoint->string() + ": not a wheel test checkpoint (its '" + name +
                              "' is missing or of another size)");
      return it->second;
    };
    if (fetch("run_shape", shape.size()) != shape)
      throw CheckpointError(out.checkpoint->string() + ": checkpoint of a run with other steps, sampling, "
                            "snapshots or columns, under the same fingerprint '" + out.checkpoint_fingerprint + "'");
    world.load_checkpoint(loaded.world);
    const std::int64_t step = world.state().step;
    for (size_t c = 0; c < series.size(); ++c)
      series[c] = std::move(fetch("series_" + column_set[c].name, static_cast<size_t>(step / per_sample)));
    const std::vector<double>& sums = fetch("accumulators", 4);
    sum_force = sums[0];
    sum_torque = sums[1];
    sum_v = sums[2];
    sum_w = sums[3];
    const std::vector<double>& last_control = fetch("control", 2);
    control.force = last_control[0];
    control.torque = last_control[1];
    snapshot_times = fetch("snapshot_times", std::nullopt);
    wall_before = fetch("wall_seconds", 1)[0];
    result.resumed_from_step = step;
  }

  std::optional<TimeSeriesWriter> writer;
  if (out.series) {
    writer.emplace(*out.series, column_set, TimeSeriesOptions{.identity = out.series_identity});
    std::vector<double> row(series.size());
    for (size_t k = 0; k < series[0].size(); ++k) {  // the samples before a resume
      for (size_t c = 0; c < series.size(); ++c) row[c] = series[c][k];
      writer->append(row);
    }
  }
  std::optional<SnapshotSeries> snapshots;
  if (out.snapshot_dir) {
    snapshots.emplace(*out.snapshot_dir);
    snapshots->resume(snapshot_times);
  }

  auto extras = [&](double wall) {
    CheckpointExtras x;
    for (size_t c = 0; c < series.size(); ++c) x["series_" + column_set[c].name] = series[c];
    x["accumulators"] = {sum_force, sum_torque, sum_v, sum_w};
    x["control"] = {control.force, control.torque};
    x["snapshot_times"] = snapshots ? snapshots->times() : std::vector<double>{};
    x["wall_seconds"] = {wall};
    x["run_shape"] = shape;
    return x;
  };
  const double wall_start = omp_get_wtime();
  const double cpu_start = process_cpu_seconds();
  double last_checkpoint = wall_start;
  auto save_checkpoint = [&] {
    const double now = omp_get_wtime();
    write_checkpoint(*out.checkpoint, world.save_checkpoint(), out.checkpoint_fingerprint,
                     extras(wall_before + now - wall_start));
    last_checkpoint = now;
    ++result.checkpoints_written;
  };
  result.status = {};
  for (std::int64_t s = world.state().step + 1; s <= steps; ++s) {
    result.status = world.step();
    result.worst_overlap_ratio = std::max(result.worst_overlap_ratio, world.last_contacts().worst_overlap_ratio);
    if (!result.status.ok()) break;
    const dem::BodyState& b = world.state().bodies[0];
    sum_force += control.force;
    sum_torque += control.torque;
    sum_v += b.velocity.x();
    sum_w += b.spin.y();
    bool stop = false, checkpoint_due = false;
    if (s % per_sample == 0) {
      const double n = static_cast<double>(per_sample);
      const double t = world.state().time, v = sum_v / n, w = sum_w / n;
      const double wall = wall_before + omp_get_wtime() - wall_start;
      std::vector<double> row = {t,
                                 drawbar_pull(sum_force / n),
                                 sum_torque / n,
                                 sinkage(bed.params.profile, b.position.x(), b.position.z(), r),
                                 w != 0.0 ? slip(r, w, v) : 0.0,
                                 b.position.x(),
                                 b.position.z(),
                                 v,
                                 w,
                                 static_cast<double>(b.contacts),
                                 world.sphere_kinetic_energy(),
                                 wall / t};
      if (const std::optional<dem::EnergyReport> e = world.energy())
        for (const auto& [name, value] : e->lines()) row.push_back(value);
      for (size_t c = 0; c < series.size(); ++c) series[c].push_back(row[c]);
      if (writer) writer->append(row);
      sum_force = sum_torque = sum_v = sum_w = 0;
      if (out.progress) out.progress(t, total);
      if (const auto end = early_stop.window_end(t, series[0], series[1], series[2])) {
        window.second = *end;
        result.window_end = *end;
        result.stopped_early = true;
        break;  // completed: the rest of the hold is not needed
      }
      if (s < steps) {
        stop = out.stop_requested && out.stop_requested();
        checkpoint_due = omp_get_wtime() - last_checkpoint >= out.checkpoint_interval_wall;
      }
    }
    if (snapshots && s % per_snapshot == 0) {
      world.sync_all_members();
      snapshots->append(sc, world.state(), world.state().time);
    }
    checkpoint_due |= out.checkpoint_every_steps > 0 && s % out.checkpoint_every_steps == 0 && s < steps;
    if (out.checkpoint && (checkpoint_due || stop)) save_checkpoint();
    if (stop) {
      result.interrupted = true;
      break;
    }
  }
  if (writer) writer->close();
  result.simulated_time = world.state().time;
  result.escaped_grains = world.retired_count();
  result.wall_seconds = omp_get_wtime() - wall_start;
  result.stage_seconds = world.stage_times();
  result.cpu_seconds = process_cpu_seconds() - cpu_start;
  result.sleep = world.sleep_tally();
  result.state_hash = world.state_hash();
  result.energy = world.energy();
  result.completed = result.status.ok() && !result.interrupted;
  if (result.interrupted) return result;  // statistics of a part of the run would mislead
  if (result.completed && out.checkpoint) std::filesystem::remove(*out.checkpoint);

  // window statistics of every quantity
  const std::vector<double>& time = series[0];
  for (size_t c = 1; c < measured_columns().size(); ++c)  // the ledger's terms are not measurements
    result.stats[column_set[c].name] = window_stats(time, series[c], window.first, window.second);

  // did the controllers hold what was asked over the window?
  const Targets want = targets(p, r, total);
  for (size_t k = 0; k < time.size(); ++k) {
    if (time[k] < window.first || time[k] > window.second) continue;
    if (p.experiment == Experiment::kDigging) {
      result.worst_speed_error = std::max(result.worst_speed_error, std::abs(series[8][k] - want.spin) / want.spin);
    } else {
      result.worst_slip_error = std::max(result.worst_slip_error, std::abs(series[4][k] - want.slip));
      result.worst_speed_error =
          std::max(result.worst_speed_error, std::abs(series[7][k] - want.speed) / want.speed);
    }
  }
  result.tracking_ok = result.completed && result.worst_slip_error <= p.slip_tolerance &&
                       result.worst_speed_error <= p.speed_tolerance;
  std::ostringstream os;
  os << "over the window, slip within " << result.worst_slip_error << " of " << want.slip
     << " (tolerance " << p.slip_tolerance << "), "
     << (p.experiment == Experiment::kDigging ? "spin" : "speed") << " within "
     << 100 * result.worst_speed_error << " % (tolerance " << 100 * p.speed_tolerance << " %)";
  if (result.stopped_early)
    os << "; stopped early at t = " << result.window_end << " s: standard errors " << result.stats["drawbar_pull"].std_error
       << " N and " << result.stats["torque"].std_error << " N m (targets " << p.target_pull_error << " N, "
       << p.target_torque_error << " N m; 0: none)";
  result.tracking_message = os.str();

  // digging: the series at the stated times too (nearest sample)
  for (const char* name : {"torque", "sinkage"}) {
    const size_t c = std::find_if(column_set.begin(), column_set.end(),
                                  [&](const SeriesColumn& col) { return col.name == name; }) - column_set.begin();
    for (double t : p.report_times) {
      double best = NAN, gap = INFINITY;
      if (t > result.simulated_time + p.sample_interval) {  // after an early stop: not reached
        result.at_times[name].push_back(NAN);
        continue;
      }
      for (size_t k = 0; k < time.size(); ++k)
        if (std::abs(time[k] - t) < gap) {
          gap = std::abs(time[k] - t);
          best = series[c][k];
        }
      result.at_times[name].push_back(best);
    }
  }
  return result;
}

}  // namespace terra
