#pragma once
// The three parts of terra::run_wheel_test, internal to terra: set-up (wheel_test.cpp:
// the scene, the wheel placed on the bed, its controllers), stepping
// (wheel_test_stepping.cpp: samples, series file, snapshots, checkpoints and resume, the
// early stop) and statistics (wheel_test_stats.cpp: window means, the tracking check,
// values at the report times).
#include <utility>

#include "dem/world.hpp"
#include "terra/wheel_test.hpp"
#include "terra/wheel_test_series.hpp"

namespace terra::wheel_test_detail {

// What the controllers want at time t: rest, a linear ramp, then hold.
struct Targets {
  double speed, spin, slip;
};
Targets targets(const WheelTestParams& p, double radius, double t);

// The controllers' output of the last step: what the samples average and a checkpoint keeps.
struct ControlOutput {
  double force = 0.0, torque = 0.0;
};

// Set-up: the wheel placed atop the bed in a World, its P controllers (PAPER.md §5)
// acting on the body every step. Not movable: the controller writes into `control`.
class WheelRig {
 public:
  WheelRig(const SoilBed& bed, const WheelSpec& wheel, const WheelTestParams& params, int threads);
  WheelRig(const WheelRig&) = delete;
  WheelRig& operator=(const WheelRig&) = delete;

  dem::World world;
  ControllerGains gains;  // as used (automatic ones resolved)
  ControlOutput control;
  double radius;          // r of eqs. 7-8
};

using Window = std::pair<double, double>;

// Stepping: from the world's step (0, or the checkpoint's when out.checkpoint holds one of
// this run) to the end, an early stop (which moves window.second) or a stop request. Fills
// the series and the result's run record (status, times, tally, hash, completed, interrupted).
void step_wheel_test(WheelRig& rig, const SoilBed& bed, const WheelTestParams& params, const WheelTestOutputs& out,
                     Window& window, WheelSeries& series, WheelTestResult& result);

// Statistics over the window: every column's, whether the controllers held what was asked,
// and (digging) the torque and sinkage at the report times.
void summarise_wheel_test(const WheelTestParams& params, double radius, const WheelSeries& series, const Window& window,
                          WheelTestResult& result);

}  // namespace terra::wheel_test_detail
