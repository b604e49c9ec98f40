#pragma once
// The small, fast wheel scene the terra tests share: a bed of 8-16 mm grains (a few
// seconds to build, once per test process), the MER wheel at a third of its member
// resolution, and a short slip drive.
#include "terra/soil_bed.hpp"
#include "terra/wheel.hpp"
#include "terra/wheel_test.hpp"

namespace fixtures {

inline terra::BlockParams coarse_block() {
  terra::BlockParams p;
  p.min_diameter = 8e-3;
  p.max_diameter = 16e-3;
  p.side = 0.05;   // the periodic block must stay wider than two grains
  p.height = 0.085;
  p.dt = 6e-5;     // the Rayleigh time doubles with the grain size
  return p;
}

inline const terra::SoilBlock& block() {
  static const terra::SoilBlock b = terra::build_block(coarse_block(), 1);
  return b;
}

inline terra::SoilBed bed(const terra::TerrainProfile& profile = {}) {
  terra::BedParams p;
  p.width = 0.2;
  p.length = 0.4;
  p.depth = 0.04;
  p.profile = profile;
  return terra::tile_and_carve(block(), p, coarse_block().material, 1);
}

// The MER wheel at a third of its member resolution (about 5,600 members).
inline terra::WheelSpec coarse_mer(double mass) {
  terra::WheelParams w = terra::WheelParams::mer(mass);
  w.member_scale = 3.0;
  return terra::make_wheel_spec(w);
}

inline terra::WheelTestParams drive(double slip) {
  terra::WheelTestParams p;
  p.experiment = terra::Experiment::kSlipDrive;
  p.forward_speed = 0.05;
  p.slip = slip;
  p.rest_time = 0.15;
  p.ramp_time = 0.1;
  p.hold_time = 0.5;
  p.window = 0.3;
  // a P controller's steady error is dt x (soil torque / inertia): the paper's step
  // keeps it inside 0.01 slip
  p.dt = 3e-5;
  return p;
}

}  // namespace fixtures
