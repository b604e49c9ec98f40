#pragma once
// A single-wheel scene described in YAML: which experiment, which wheel, which
// bed, and the drive. It is what `campaign run-one` reads, and what a study's
// base + preset + matrix row resolve to for each run. Values are SI numbers or
// strings with a unit ("6.5 mm", "0.3 rad/s"; study/units.hpp); every key is
// checked, and an error names the file, line, column and key. A key left out
// takes the paper's value for that experiment (PAPER.md Tables 3-6): bed 0.3 m
// wide and 0.15 m deep, 0.75 / 0.6 / 2.5 m long (slip drive / digging / rough
// drive); speed 0.01 / - / 0.1 m/s; spin 0.3 rad/s when digging; rest 0.5 s,
// ramp 0.5 s, hold 15 / 10 / 19 s; dt 3e-5 s; wheel mass 8.155 kg (11 kg
// digging); 4-8 mm grains. Only `experiment`, `wheel.type` and (except digging)
// `drive.slip` need saying.
//
//   experiment: rough_drive          # slip_drive | digging | rough_drive
//   wheel: {type: mer, mass: 8.155 kg, member_scale: 1}
//   bed: {width: 0.3 m, length: 2.5 m, depth: 0.15 m, amplitude: 19.5 mm, wavenumber: 32.2 rad/m,
//         min_diameter: 4 mm, max_diameter: 8 mm, seed: 1}
//   drive: {forward_speed: 0.1 m/s, slip: 0.05, rest: 0.5 s, ramp: 0.5 s, hold: 19 s, window: 10 s, dt: 3e-5}
//   sleep: {enabled: false, still_speed: 0, still_time: 0, wake_distance: 0, wake_speed: 0,
//           check_interval: 0, settled_start: true,   # sleeping soil (dem::Sleeping); 0: the
//           wake_region: box, bulb_stress_fraction: 0} # engine's default; settled_start: the bed
//                                # counts as still from t = 0; wake_region: box | load_bulb (the
//                                # pressure bulb under the contact patch too, to the isobar of
//                                # bulb_stress_fraction of the patch's pressure, in (0, 1); 0: 0.1)
//   outputs: {series: true, snapshot_interval: 0, energy: false}  # energy: the energy ledger,
//                                # its terms as series columns (WheelTestParams::energy_ledger)
//
// The sleep fields are physics fields only when sleeping is enabled: a scene without
// it keeps the run id it had before the section existed.
//
// Derived values (resolved when the scene is read, so a run's record holds the
// numbers it ran with):
//  - drive.periods: N (rough drives): the window is N whole profile periods at the
//    forward speed and the hold is drive.lead_in (default 1 s) plus that window; this
//    replaces drive.hold and drive.window, which still apply on a flat bed (a study's
//    flat controls).
//  - bed.length: auto: the wheel's start clearance, its travel over rest + ramp +
//    hold, and a wheel diameter plus two grains of margin at the far end.
//  - bed.grain_scale: s (instead of min/max_diameter): the paper's 4-8 mm grains
//    times s, and a block side of 0.025 m x s unless given; the material stays the
//    paper's (Table 2), so only the size changes.
//  - bed.fine_layer: t (and bed.coarse_scale: k, default 2): a two-resolution bed, the
//    bed's grains reaching t below the profile's troughs on a base of grains k times
//    their size (terra::CoarseBase), in blocks of 0.025 m x s x k unless given.
//  - bed.shear_modulus_scale: g: the soil's shear modulus (Table 2: 24 MPa) and the
//    laws' Hertz coefficients kn, kt times g.
//  - drive.dt_fraction: f (instead of dt): dt = f x the Rayleigh time of the smallest
//    grain; the paper's 3e-5 s on 4 mm grains is f = 0.45.
//  - the wanted spin follows from slip and speed (eq. 8) inside the experiment.
//
// Early stop (terra/early_stop.hpp): drive.target_pull_error: 0.5 N and/or
// drive.target_torque_error: 0.05 N m end the run once the window's standard errors
// reach them (checked at whole profile periods, or every drive.early_stop_check
// seconds after half the window on a flat bed); the record's window_end says where.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "study/yaml_doc.hpp"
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
  double shear_modulus_scale = 1.0;  // bed.shear_modulus_scale, as written (the laws are scaled by it)
};

// Throws YamlError (file:line:column: message) for anything it cannot accept.
SceneFile load_scene_file(const std::filesystem::path& path);
SceneFile load_scene(const YamlNode& root);

// Every field that changes the run's physics, as "section.key" and its exact text
// (doubles printed with 17 digits), in a fixed order. Outputs are not in it.
std::vector<std::pair<std::string, std::string>> physics_fields(const SceneFile& s);
// What the run id hashes (print it to see why two ids differ): "key=value" lines of
// physics_fields, then of what a file cannot set but the physics depends on (the bed's
// key text with the engine version, the wheel geometry, the contact laws).
std::string run_key_text(const SceneFile& s);
std::string run_id(const SceneFile& s);  // 16 hex digits
// The physics fields as one canonical JSON object (keys in physics_fields order).
std::string spec_json(const SceneFile& s);
// A complete scene file with every value resolved: loading it gives the same run id.
std::string resolved_scene_yaml(const SceneFile& s);

// "bed.amplitude" names a scene value (the keys study presets and matrices may set).
bool is_scene_key(std::string_view path);

}  // namespace campaign
