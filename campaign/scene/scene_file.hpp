#pragma once
// A single-wheel scene described in YAML, for `campaign run-one`: which experiment,
// which wheel, which bed, and the drive. Values are SI numbers; every key is
// checked, and an error names the file, line, column and key. A key left out takes
// the paper's value for that experiment (PAPER.md Tables 3-6): bed 0.3 m wide and
// 0.15 m deep, 0.75 / 0.6 / 2.5 m long (slip drive / digging / rough drive); speed
// 0.01 / - / 0.1 m/s; spin 0.3 rad/s when digging; rest 0.5 s, ramp 0.5 s, hold
// 15 / 10 / 19 s; dt 3e-5 s; wheel mass 8.155 kg (11 kg digging); 4-8 mm grains.
// Only `experiment`, `wheel.type` and (except digging) `drive.slip` need saying.
//
//   experiment: rough_drive          # slip_drive | digging | rough_drive
//   wheel: {type: mer, mass: 8.155, member_scale: 1}
//   bed: {width: 0.3, length: 2.5, depth: 0.15, amplitude: 0.0195, wavenumber: 32.2,
//         min_diameter: 0.004, max_diameter: 0.008, seed: 1}
//   drive: {forward_speed: 0.1, slip: 0.05, rest: 0.5, ramp: 0.5, hold: 19, window: 10, dt: 3e-5}
//   outputs: {series: true, snapshot_interval: 0}
#include <filesystem>
#include <string>

#include "terra/soil_bed.hpp"
#include "terra/wheel.hpp"
#include "terra/wheel_test.hpp"

namespace campaign {

struct SceneFile {
  std::string source;  // the file it came from
  terra::WheelTestParams drive;
  terra::WheelParams wheel;
  std::string wheel_type;  // "ding" or "mer"
  terra::BlockParams block;
  terra::BedParams bed;
  bool write_series = true;
  double snapshot_interval = 0.0;  // s; 0: no snapshots
};

// Throws YamlError (file:line:column: message) for anything it cannot accept.
SceneFile load_scene_file(const std::filesystem::path& path);

}  // namespace campaign
