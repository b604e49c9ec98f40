#pragma once
// The single-wheel experiments of PAPER.md §5-6 on a carved soil bed: a wheel
// held at a forward speed and a slip (or a spin, when digging) by proportional
// controllers, and the paper's measurements with their window statistics.
#include <filesystem>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dem/scene_desc.hpp"
#include "dem/world.hpp"
#include "terra/soil_bed.hpp"
#include "terra/wheel.hpp"
#include "terra/window_stats.hpp"

namespace terra {

enum class Experiment {
  kSlipDrive,  // smooth-soil slip sweep (Table 4): rest, ramp slip, hold
  kDigging,    // wheel digging (Table 5): x locked, ramp spin, hold
  kRoughDrive, // rough terrain (Table 6): constant speed and slip over a profile
};
const char* experiment_name(Experiment e);

// The wheel as a rigid body built around the origin (axis along y), with the radius
// the paper's slip and sinkage use (without grousers, eqs. 7-8).
struct WheelSpec {
  dem::BodyDesc body;
  double radius = 0.125;        // r in eqs. 7-8
  double outer_radius = 0.13;   // with grousers: for placement
  dem::Vec3 centre = dem::Vec3::Zero();  // the wheel's centre in the body's frame as given
                                         // (the MER's centre of mass is off it, towards its closed side)
};

// A wheel from its Table 3 parameters (terra/wheel.hpp), centred at the origin.
WheelSpec make_wheel_spec(const WheelParams& params);

// P controllers (PAPER.md §5): torque = k_w (w_wanted - w), force = k_v (v_wanted - v).
// 0 means automatic: k_v = m / dt and k_w = I_yy / dt, the stiffest proportional
// gain that is still well damped (the error is removed in about one step; explicit
// integration goes unstable at k dt / m = 2). A P controller leaves a steady error
// of (soil force) / k = dt x (soil force / m): with dt = 3e-5 s and a resistance of
// ~3 m/s^2 per unit mass that is 1e-4 m/s, 1 % of the smooth sweep's 0.01 m/s.
// Gains above k dt / m = 1 are refused.
struct ControllerGains {
  double torque_per_spin_error = 0.0;  // N m per rad/s
  double force_per_speed_error = 0.0;  // N per m/s
};

struct WheelTestParams {
  Experiment experiment = Experiment::kSlipDrive;
  double forward_speed = 0.01;  // m/s wanted (not used when digging)
  double slip = 0.2;            // wanted slip, eq. 8 (not used when digging)
  double spin = 0.3;            // rad/s wanted when digging
  double rest_time = 0.5, ramp_time = 0.5, hold_time = 15.0;  // s
  ControllerGains gains;
  dem::ContactLaw wheel_soil;   // Table 2 wheel-soil row by default
  dem::ContactLaw soil_soil;    // the bed's own law
  double start_x = -1.0;        // wheel centre x; < 0: atop one end (digging: the centre)
  double drop_gap = 0.002;      // m between the lowest grouser and the surface at start
  // averaging window: the last `window` seconds; for a rough profile rounded down
  // to a whole number of periods (at least `min_periods`) at the forward speed;
  // with min_periods 0 and less than one period, the window as given
  double window = 5.0;
  int min_periods = 2;
  // early stop: with a target > 0, the run ends as soon as the window so far gives
  // the drawbar pull's (and torque's) batch-means standard error at or below it, on two
  // checks in a row (one check could be a low draw of a noisy error estimate). Checks
  // fall at whole profile periods after window start + min_periods periods (rough), or
  // every early_stop_check seconds after half the planned window (flat, digging);
  // the window then ends there. Off (0) by default: the window is as planned.
  double target_pull_error = 0.0;    // N
  double target_torque_error = 0.0;  // N m
  double early_stop_check = 0.25;    // s between checks on a flat bed
  double sample_interval = 1e-3;  // s between recorded samples
  double slip_tolerance = 0.01, speed_tolerance = 0.02;
  std::vector<double> report_times;  // digging: values at these times too
  double dt = 3e-5;
  double max_rayleigh_fraction = 0.5;
  dem::EffectOverrides effects;
  dem::Sleeping sleeping;       // sleeping soil (off by default; dem/scene_desc.hpp)
  dem::ContactKernel contact_kernel = dem::ContactKernel::kVector;  // not physics: same results
  // The energy ledger (dem::Numerics::energy_ledger): the result's `energy`, and the series
  // columns energy_<term> (one per EnergyReport::lines). Not physics: same results.
  bool energy_ledger = false;
  WheelTestParams();
};

struct WheelTestOutputs {
  std::optional<std::filesystem::path> series;  // HDF5 time series of every quantity
  std::string series_identity;  // the run id the series is sealed under (none: left unsealed)
  std::optional<std::filesystem::path> snapshot_dir;
  double snapshot_interval = 0.5;  // s
  std::function<void(double sim_time, double total_time)> progress;

  // Whole-run checkpoints (terra/checkpoint_file.hpp): the world, the samples so far,
  // the accumulators of the current sample, the controllers' last output, the
  // snapshot count. A run that finds a checkpoint of its fingerprint at `checkpoint`
  // continues from it and ends as it would have uninterrupted (bit for bit on the
  // same thread count; the series file is rewritten from the checkpointed samples and
  // differs only in wall_per_sim_second); one that completes deletes the file. A
  // checkpoint of another fingerprint is an error (CheckpointError).
  std::optional<std::filesystem::path> checkpoint;
  std::string checkpoint_fingerprint;   // the caller's identity of the run
  double checkpoint_interval_wall = 300;  // wall seconds between checkpoints, checked every sample
  std::int64_t checkpoint_every_steps = 0;  // also every this many steps (0: not by steps)
  // Checked at every sample: true stops the run there, writing a checkpoint when there
  // is a path; the result is then interrupted, not completed, and has no statistics.
  std::function<bool()> stop_requested;
};

struct WheelTestResult {
  bool completed = false;         // ran to the end with every guard passing
  bool interrupted = false;       // stopped by stop_requested (checkpointed if there was a path)
  std::int64_t resumed_from_step = 0;  // the checkpoint's step this run continued from; 0 if fresh
  int checkpoints_written = 0;
  dem::StepStatus status;         // the failing guard, if any
  std::string effects;            // what the compiled scene simulated
  int soil_particles = 0, wheel_members = 0;
  int escaped_grains = 0;         // thrown off the bed and retired (frozen) on the way
  // wall_seconds: this process's stepping only, not the runs before a resume
  double simulated_time = 0.0, wall_seconds = 0.0;
  dem::StageTimes stage_seconds;  // where this process's stepping went (World::stage_times)
  double cpu_seconds = 0.0;       // this process's CPU time over the same stepping (all threads)
  dem::SleepTally sleep;          // sleeping soil: how much slept (checks 0 when off)
  std::uint64_t state_hash = 0;   // World::state_hash at the end: a rerun that should not change bits must match it
  std::optional<dem::EnergyReport> energy;  // the energy ledger at the end (params.energy_ledger)
  double worst_overlap_ratio = 0.0;  // the largest overlap / radius of any step (the guard's measure)
  double window_start = 0.0, window_end = 0.0;
  bool stopped_early = false;     // the targets were met before the planned end
  std::map<std::string, WindowStats> stats;  // drawbar_pull, torque, sinkage, slip, ...
  std::map<std::string, std::vector<double>> at_times;  // digging: torque, sinkage at report_times
  ControllerGains gains;          // as used (automatic ones resolved)
  bool tracking_ok = false;
  double worst_slip_error = 0.0, worst_speed_error = 0.0;
  std::string tracking_message;
};

// CPU seconds of this process so far, all threads (beside wall seconds: a loaded
// machine stretches wall time, not CPU time).
double process_cpu_seconds();

// The averaging window [start, end] for a run of these parameters on this profile;
// throws std::invalid_argument when a rough run is too short for min_periods.
std::pair<double, double> averaging_window(const WheelTestParams& p, const TerrainProfile& profile);

WheelTestResult run_wheel_test(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& params,
                               int threads, const WheelTestOutputs& outputs = {});

}  // namespace terra
