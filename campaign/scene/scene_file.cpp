#include "scene/scene_file.hpp"

#include <cmath>

#include "study/yaml_doc.hpp"

namespace campaign {

namespace {

terra::Experiment experiment_from(const YamlNode& node) {
  const std::string name = node.as<std::string>();
  if (name == "slip_drive") return terra::Experiment::kSlipDrive;
  if (name == "digging") return terra::Experiment::kDigging;
  if (name == "rough_drive") return terra::Experiment::kRoughDrive;
  node.fail("unknown experiment '" + name + "' (expected slip_drive, digging or rough_drive)");
}

void positive(const YamlNode& parent, std::string_view key, double value) {
  if (value > 0) return;
  if (const auto child = parent.find(key)) child->fail("must be positive");
  parent.fail(std::string(key) + " must be positive");
}

}  // namespace

SceneFile load_scene_file(const std::filesystem::path& path) {
  const YamlDoc doc = load_yaml_file(path);
  const YamlNode root = doc.root();
  root.check_keys({"experiment", "wheel", "bed", "drive", "outputs"});
  SceneFile s;
  s.source = path.string();
  terra::WheelTestParams& d = s.drive;
  d.experiment = experiment_from(root.at("experiment"));

  // the wheel: Table 3 (PAPER.md §4); the digging test carries 11 kg (Table 5)
  const YamlNode wheel = root.at("wheel");
  wheel.check_keys({"type", "mass", "member_scale"});
  s.wheel_type = wheel.required<std::string>("type");
  const bool digging = d.experiment == terra::Experiment::kDigging;
  if (s.wheel_type == "ding") {
    s.wheel = terra::WheelParams::ding();
  } else if (s.wheel_type == "mer") {
    s.wheel = terra::WheelParams::mer(digging ? 11.0 : 8.155);
  } else {
    wheel.at("type").fail("unknown wheel '" + s.wheel_type + "' (expected ding or mer)");
  }
  s.wheel.mass = wheel.optional<double>("mass", s.wheel.mass);
  s.wheel.member_scale = wheel.optional<double>("member_scale", 1.0);
  positive(wheel, "mass", s.wheel.mass);

  // the bed (PAPER.md §3, §6): Table 4-6 sizes; the profile in rad/m
  // a section left out entirely takes the paper's values too
  const YamlDoc empty = load_yaml_string("{}", s.source);
  const YamlNode bed = root.find("bed").value_or(empty.root());
  bed.check_keys({"width", "length", "depth", "amplitude", "wavenumber", "phase", "min_diameter",
                  "max_diameter", "seed", "block_side"});
  // defaults: the paper's bed for the experiment (Tables 4-6)
  const double paper_length = digging ? 0.6 : d.experiment == terra::Experiment::kRoughDrive ? 2.5 : 0.75;
  s.bed.width = bed.optional<double>("width", 0.3);
  s.bed.length = bed.optional<double>("length", paper_length);
  s.bed.depth = bed.optional<double>("depth", 0.15);
  s.bed.profile.amplitude = bed.optional<double>("amplitude", 0.0);
  s.bed.profile.wavenumber = bed.optional<double>("wavenumber", 0.0);
  s.bed.profile.phase = bed.optional<double>("phase", 0.0);
  positive(bed, "width", s.bed.width);
  positive(bed, "length", s.bed.length);
  positive(bed, "depth", s.bed.depth);
  if (!s.bed.profile.flat() && !(s.bed.profile.wavenumber > 0))
    bed.at("wavenumber").fail("a rough profile needs a positive wavenumber (rad/m)");
  s.block.min_diameter = bed.optional<double>("min_diameter", 4e-3);
  s.block.max_diameter = bed.optional<double>("max_diameter", 8e-3);
  if (!(s.block.min_diameter > 0 && s.block.max_diameter >= s.block.min_diameter))
    bed.fail("needs 0 < min_diameter <= max_diameter");
  s.block.seed = static_cast<std::uint64_t>(bed.optional<std::int64_t>("seed", 1));
  s.block.side = bed.optional<double>("block_side", 0.025);
  s.block.height = terra::required_block_height(s.bed, s.block.max_diameter) * 1.05;

  // the drive (PAPER.md §5-6)
  if (!digging && !root.has("drive"))
    root.fail("missing required section 'drive' (a " + std::string(terra::experiment_name(d.experiment)) +
              " needs at least its 'slip')");
  const YamlNode drive = root.find("drive").value_or(empty.root());
  drive.check_keys({"forward_speed", "slip", "spin", "rest", "ramp", "hold", "window", "min_periods",
                    "dt", "sample_interval", "slip_tolerance", "speed_tolerance", "report_times",
                    "force_gain", "torque_gain"});
  // defaults: the paper's schedule for the experiment (Tables 4-6; the rough runs'
  // 20 s at constant speed read as 0.5 s rest + 0.5 s ramp + 19 s hold)
  const bool rough = d.experiment == terra::Experiment::kRoughDrive;
  d.forward_speed = drive.optional<double>("forward_speed", digging ? 0.0 : rough ? 0.1 : 0.01);
  d.slip = digging ? 0.0 : drive.required<double>("slip");
  d.spin = drive.optional<double>("spin", 0.3);
  d.rest_time = drive.optional<double>("rest", 0.5);
  d.ramp_time = drive.optional<double>("ramp", 0.5);
  d.hold_time = drive.optional<double>("hold", digging ? 10.0 : rough ? 19.0 : 15.0);
  d.window = drive.optional<double>("window", rough ? d.hold_time : std::min(5.0, d.hold_time));
  d.min_periods = static_cast<int>(drive.optional<std::int64_t>("min_periods", 2));
  d.dt = drive.optional<double>("dt", 3e-5);
  d.sample_interval = drive.optional<double>("sample_interval", 1e-3);
  d.slip_tolerance = drive.optional<double>("slip_tolerance", 0.01);
  d.speed_tolerance = drive.optional<double>("speed_tolerance", 0.02);
  d.report_times = drive.optional<std::vector<double>>("report_times", {});
  d.gains.force_per_speed_error = drive.optional<double>("force_gain", 0.0);
  d.gains.torque_per_spin_error = drive.optional<double>("torque_gain", 0.0);
  if (!digging) positive(drive, "forward_speed", d.forward_speed);
  if (!(d.slip < 1.0)) drive.at("slip").fail("slip must be below 1");
  positive(drive, "hold", d.hold_time);
  positive(drive, "dt", d.dt);
  s.block.dt = d.dt;

  if (const auto outputs = root.find("outputs")) {
    outputs->check_keys({"series", "snapshot_interval"});
    s.write_series = outputs->optional<bool>("series", true);
    s.snapshot_interval = outputs->optional<double>("snapshot_interval", 0.0);
  }
  return s;
}

}  // namespace campaign
