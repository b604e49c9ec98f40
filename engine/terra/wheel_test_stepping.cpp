// Stepping a wheel test (wheel_test_parts.hpp): one sample per sample interval, the series
// file, snapshots, whole-run checkpoints and the resume from one, the early stop.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "terra/checkpoint_file.hpp"
#include "terra/early_stop.hpp"
#include "terra/measurements.hpp"
#include "terra/snapshot.hpp"
#include "terra/time_series.hpp"
#include "terra/wheel_test_parts.hpp"

namespace terra {

namespace wheel_test_detail {
namespace {

// The controller output and wheel motion summed over the steps of the current sample.
struct SampleSums {
  double force = 0, torque = 0, v = 0, w = 0;
};

// What the step loop carries besides the world and the series: a checkpoint's extras.
struct LoopCarry {
  SampleSums sums;
  double wall_before = 0.0;            // wall seconds of the processes before a resume
  std::vector<double> snapshot_times;  // of a resumed run's earlier snapshots
};

// The sample at the end of an interval of n steps.
SampleRow take_sample(const dem::World& world, const TerrainProfile& profile, double r, const SampleSums& sums,
                      double n, double wall) {
  const dem::BodyState& b = world.state().bodies[0];
  const double t = world.state().time, v = sums.v / n, w = sums.w / n;
  SampleRow row;
  row[Column::kTime] = t;
  row[Column::kDrawbarPull] = drawbar_pull(sums.force / n);
  row[Column::kTorque] = sums.torque / n;
  row[Column::kSinkage] = sinkage(profile, b.position.x(), b.position.z(), r);
  row[Column::kSlip] = w != 0.0 ? slip(r, w, v) : 0.0;
  row[Column::kX] = b.position.x();
  row[Column::kZ] = b.position.z();
  row[Column::kVx] = v;
  row[Column::kSpin] = w;
  row[Column::kContacts] = static_cast<double>(b.contacts);
  row[Column::kSoilKineticEnergy] = world.sphere_kinetic_energy();
  row[Column::kWallPerSimSecond] = wall / t;
  return row;
}

// With the energy ledger, its terms at the end of the sample, appended to the series.
void take_energy_sample(const dem::World& world, WheelSeries& series) {
  if (const std::optional<dem::EnergyReport> e = world.energy()) {
    std::size_t c = 0;
    for (const auto& [name, value] : e->lines()) series.energy[c++].push_back(value);
  }
}

// Sample k as the series file holds it: the measured columns, then the ledger's.
std::vector<double> file_row(const WheelSeries& series, std::size_t k) {
  const SampleRow measured = series.row(k);
  std::vector<double> row(measured.values().begin(), measured.values().end());
  for (const std::vector<double>& term : series.energy) row.push_back(term[k]);
  return row;
}

std::vector<SeriesColumn> file_columns(const WheelSeries& series) {
  std::vector<SeriesColumn> c = wheel_test_columns();
  if (!series.energy.empty())
    for (SeriesColumn& e : energy_columns()) c.push_back(std::move(e));
  return c;
}

CheckpointExtras checkpoint_extras(const WheelSeries& series, const LoopCarry& carry, const ControlOutput& control,
                                   const std::vector<double>& snapshot_times, double wall,
                                   const std::vector<double>& shape) {
  CheckpointExtras x;
  for (std::size_t c = 0; c < kColumnCount; ++c) x["series_" + column_name(column_at(c))] = series[column_at(c)];
  const std::vector<SeriesColumn> energy = energy_columns();
  for (std::size_t c = 0; c < series.energy.size(); ++c) x["series_" + energy[c].name] = series.energy[c];
  x["accumulators"] = {carry.sums.force, carry.sums.torque, carry.sums.v, carry.sums.w};
  x["control"] = {control.force, control.torque};
  x["snapshot_times"] = snapshot_times;
  x["wall_seconds"] = {wall};
  x["run_shape"] = shape;
  return x;
}

// Loads the checkpoint at `path` into the rig, the series and the carry; returns its step.
// The run's shape guards against a fingerprint reused for other parameters.
std::int64_t resume(const std::filesystem::path& path, const std::string& fingerprint, const std::vector<double>& shape,
                    std::int64_t per_sample, WheelRig& rig, WheelSeries& series, LoopCarry& carry) {
  LoadedCheckpoint loaded = read_checkpoint(path, fingerprint);
  CheckpointExtras& x = loaded.extras;
  const auto fetch = [&](const std::string& name, std::optional<size_t> size) -> std::vector<double>& {
    const auto it = x.find(name);
    if (it == x.end() || (size && it->second.size() != *size))
      throw CheckpointError(path.string() + ": not a wheel test checkpoint (its '" + name +
                            "' is missing or of another size)");
    return it->second;
  };
  if (fetch("run_shape", shape.size()) != shape)
    throw CheckpointError(path.string() + ": checkpoint of a run with other steps, sampling, "
                          "snapshots or columns, under the same fingerprint '" + fingerprint + "'");
  rig.world.load_checkpoint(loaded.world);
  const std::int64_t step = rig.world.state().step;
  for (std::size_t c = 0; c < kColumnCount; ++c)
    series[column_at(c)] = std::move(fetch("series_" + column_name(column_at(c)), static_cast<size_t>(step / per_sample)));
  const std::vector<SeriesColumn> energy = energy_columns();
  for (std::size_t c = 0; c < series.energy.size(); ++c)
    series.energy[c] = std::move(fetch("series_" + energy[c].name, static_cast<size_t>(step / per_sample)));
  const std::vector<double>& sums = fetch("accumulators", 4);
  carry.sums = {sums[0], sums[1], sums[2], sums[3]};
  const std::vector<double>& last_control = fetch("control", 2);
  rig.control = {last_control[0], last_control[1]};
  carry.snapshot_times = fetch("snapshot_times", std::nullopt);
  carry.wall_before = fetch("wall_seconds", 1)[0];
  return step;
}

// The end of the stepping: the run record and, for a completed run, the checkpoint removed.
void record_run(const dem::World& world, const WheelTestOutputs& out, double wall_start, double cpu_start,
                WheelTestResult& result) {
  result.simulated_time = world.state().time;
  result.escaped_grains = world.retired_count();
  result.wall_seconds = omp_get_wtime() - wall_start;
  result.stage_seconds = world.stage_times();
  result.cpu_seconds = process_cpu_seconds() - cpu_start;
  result.sleep = world.sleep_tally();
  result.state_hash = world.state_hash();
  result.energy = world.energy();
  result.completed = result.status.ok() && !result.interrupted;
  if (result.completed && out.checkpoint) std::filesystem::remove(*out.checkpoint);
}

}  // namespace

void step_wheel_test(WheelRig& rig, const SoilBed& bed, const WheelTestParams& p, const WheelTestOutputs& out,
                     Window& window, WheelSeries& series, WheelTestResult& result) {
  dem::World& world = rig.world;
  const dem::Scene& sc = world.scene();
  const double total = p.rest_time + p.ramp_time + p.hold_time;
  const double dt = sc.numerics.dt;
  const auto steps = static_cast<std::int64_t>(std::llround(total / dt));
  const auto per_sample = std::max<std::int64_t>(1, std::llround(p.sample_interval / dt));
  const EarlyStop early_stop(p, bed.params.profile, window, static_cast<double>(per_sample) * dt);
  const auto per_snapshot = std::max<std::int64_t>(1, std::llround(out.snapshot_interval / dt));
  LoopCarry carry;
  if (p.energy_ledger) series.energy.resize(energy_columns().size());
  const std::vector<double> shape = {static_cast<double>(steps), static_cast<double>(per_sample),
                                     static_cast<double>(per_snapshot),
                                     static_cast<double>(kColumnCount + series.energy.size())};
  if (out.checkpoint && std::filesystem::exists(*out.checkpoint))
    result.resumed_from_step =
        resume(*out.checkpoint, out.checkpoint_fingerprint, shape, per_sample, rig, series, carry);

  std::optional<TimeSeriesWriter> writer;
  if (out.series) {
    writer.emplace(*out.series, file_columns(series), TimeSeriesOptions{.identity = out.series_identity});
    for (size_t k = 0; k < series.samples(); ++k) writer->append(file_row(series, k));  // the samples before a resume
  }
  std::optional<SnapshotSeries> snapshots;
  if (out.snapshot_dir) {
    snapshots.emplace(*out.snapshot_dir);
    snapshots->resume(carry.snapshot_times);
  }

  const double wall_start = omp_get_wtime();
  const double cpu_start = process_cpu_seconds();
  double last_checkpoint = wall_start;
  auto save_checkpoint = [&] {
    const double now = omp_get_wtime();
    const std::vector<double> snapshot_times = snapshots ? snapshots->times() : std::vector<double>{};
    write_checkpoint(*out.checkpoint, world.save_checkpoint(), out.checkpoint_fingerprint,
                     checkpoint_extras(series, carry, rig.control, snapshot_times, carry.wall_before + now - wall_start, shape));
    last_checkpoint = now;
    ++result.checkpoints_written;
  };
  result.status = {};
  SampleSums& sums = carry.sums;
  for (std::int64_t s = world.state().step + 1; s <= steps; ++s) {
    result.status = world.step();
    result.worst_overlap_ratio = std::max(result.worst_overlap_ratio, world.last_contacts().worst_overlap_ratio);
    if (!result.status.ok()) break;
    const dem::BodyState& b = world.state().bodies[0];
    sums.force += rig.control.force;
    sums.torque += rig.control.torque;
    sums.v += b.velocity.x();
    sums.w += b.spin.y();
    bool stop = false, checkpoint_due = false;
    if (s % per_sample == 0) {
      const double wall = carry.wall_before + omp_get_wtime() - wall_start;
      const SampleRow row = take_sample(world, bed.params.profile, rig.radius, sums, static_cast<double>(per_sample), wall);
      series.append(row);
      take_energy_sample(world, series);
      if (writer) writer->append(file_row(series, series.samples() - 1));
      sums = {};
      if (out.progress) out.progress(row[Column::kTime], total);
      if (const auto end = early_stop.window_end(row[Column::kTime], series[Column::kTime],
                                                 series[Column::kDrawbarPull], series[Column::kTorque])) {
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
  record_run(world, out, wall_start, cpu_start, result);
}

}  // namespace wheel_test_detail
}  // namespace terra
