#include "scene/scene_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <sstream>

#include "dem/material.hpp"
#include "scene/scene_checks.hpp"
#include "study/units.hpp"
#include "terra/bed_file.hpp"
#include "terra/paper_material.hpp"

namespace campaign {

namespace {

using D = Dimension;

// the keys of each section: check_keys and study overrides (is_scene_key) use the same lists
constexpr std::array<std::string_view, 6> kSections{"experiment", "wheel", "bed", "drive", "sleep", "outputs"};
constexpr std::array<std::string_view, 3> kWheelKeys{"type", "mass", "member_scale"};
constexpr std::array<std::string_view, 14> kBedKeys{"width",        "length",       "depth",       "amplitude",
                                                    "wavenumber",   "phase",        "min_diameter", "max_diameter",
                                                    "grain_scale",  "shear_modulus_scale", "seed",  "block_side",
                                                    "fine_layer",   "coarse_scale"};
constexpr std::array<std::string_view, 21> kDriveKeys{
    "forward_speed", "slip", "spin", "rest", "ramp", "hold", "window", "periods", "lead_in",
    "min_periods", "dt", "dt_fraction", "target_pull_error", "target_torque_error", "early_stop_check",
    "sample_interval", "slip_tolerance", "speed_tolerance", "report_times",
    "force_gain", "torque_gain"};
constexpr std::array<std::string_view, 9> kSleepKeys{"enabled",       "still_speed",    "still_time",
                                                     "wake_distance", "wake_speed",     "check_interval",
                                                     "settled_start", "wake_region",    "bulb_stress_fraction"};
constexpr std::array<std::string_view, 3> kOutputKeys{"series", "snapshot_interval", "energy"};

// Fails at `node` with its key named: "key 'bed.amplitude': must not be negative".
[[noreturn]] void fail_key(const YamlNode& node, const std::string& why) {
  node.fail("key '" + node.path() + "': " + why);
}

terra::Experiment experiment_from(const YamlNode& node) {
  const std::string name = node.as<std::string>();
  if (name == "slip_drive") return terra::Experiment::kSlipDrive;
  if (name == "digging") return terra::Experiment::kDigging;
  if (name == "rough_drive") return terra::Experiment::kRoughDrive;
  fail_key(node, "unknown experiment '" + name + "' (expected slip_drive, digging or rough_drive)");
}

void positive(const YamlNode& parent, std::string_view key, double value) {
  if (value > 0) return;
  const std::string name = parent.path().empty() ? std::string(key) : parent.path() + "." + std::string(key);
  (parent.find(key) ? *parent.find(key) : parent).fail("key '" + name + "': must be positive");
}

using terra::exact_text;
std::string exact(double v) { return exact_text(v); }

// A derived value to 12 significant digits, so that 2.5 x 4 mm is the 0.01 a user
// would type and the two give one run id.
double typed(double v) { return std::stod(fmt::format("{:.12g}", v)); }

// Exactly one of the keys `a` and `b`, or neither; both is an error at the second.
void at_most_one(const YamlNode& parent, std::string_view a, std::string_view b) {
  if (parent.has(a) && parent.has(b))
    parent.at(b).fail("give " + std::string(a) + " or " + std::string(b) + ", not both");
}

std::string exact_list(const std::vector<double>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + exact(values[i]);
  return s + "]";
}

void read_wheel(const YamlNode& wheel, SceneFile& s) {
  wheel.check_keys(kWheelKeys);
  s.wheel_type = wheel.required<std::string>("type");
  const bool digging = s.drive.experiment == terra::Experiment::kDigging;
  if (s.wheel_type == "ding") {
    s.wheel = terra::WheelParams::ding();
  } else if (s.wheel_type == "mer") {
    s.wheel = terra::WheelParams::mer(digging ? 11.0 : 8.155);
  } else {
    fail_key(wheel.at("type"), "unknown wheel '" + s.wheel_type + "' (expected ding or mer)");
  }
  s.wheel.mass = quantity_or(wheel, "mass", D::kMass, s.wheel.mass);
  s.wheel.member_scale = quantity_or(wheel, "member_scale", D::kNone, 1.0);
  positive(wheel, "mass", s.wheel.mass);
  positive(wheel, "member_scale", s.wheel.member_scale);
}

// Two resolutions: bed.fine_layer of the bed's grains below the profile's troughs, on a
// base of grains bed.coarse_scale times their size (2 unless given).
void read_layers(const YamlNode& bed, SceneFile& s) {
  s.bed.fine_layer = quantity_or(bed, "fine_layer", D::kLength, 0.0);
  if (s.bed.fine_layer < 0) fail_key(bed.at("fine_layer"), "must not be negative");
  if (bed.has("coarse_scale") && s.bed.fine_layer == 0)
    fail_key(bed.at("coarse_scale"), "a coarse base needs bed.fine_layer, the thickness of the fine grains on it");
  if (s.bed.fine_layer > 0) s.block.base.scale = quantity_or(bed, "coarse_scale", D::kNone, 2.0);
}

void read_bed(const YamlNode& bed, SceneFile& s) {
  bed.check_keys(kBedKeys);
  // defaults: the paper's bed for the experiment (Tables 4-6)
  const terra::Experiment e = s.drive.experiment;
  const double paper_length =
      e == terra::Experiment::kDigging ? 0.6 : e == terra::Experiment::kRoughDrive ? 2.5 : 0.75;
  s.bed.width = quantity_or(bed, "width", D::kLength, 0.3);
  const std::optional<YamlNode> length = bed.find("length");
  const bool auto_length = length && length->is_scalar() && length->as<std::string>() == "auto";
  s.bed.length = auto_length ? 0.0 : quantity_or(bed, "length", D::kLength, paper_length);
  s.bed.depth = quantity_or(bed, "depth", D::kLength, 0.15);
  s.bed.profile.amplitude = quantity_or(bed, "amplitude", D::kLength, 0.0);
  s.bed.profile.wavenumber = quantity_or(bed, "wavenumber", D::kWavenumber, 0.0);
  s.bed.profile.phase = quantity_or(bed, "phase", D::kNone, 0.0);
  positive(bed, "width", s.bed.width);
  if (!auto_length) positive(bed, "length", s.bed.length);
  positive(bed, "depth", s.bed.depth);
  if (s.bed.profile.amplitude < 0) fail_key(bed.at("amplitude"), "must not be negative");
  if (!s.bed.profile.flat() && !(s.bed.profile.wavenumber > 0))
    (bed.has("wavenumber") ? bed.at("wavenumber") : bed)
        .fail("key 'bed.wavenumber': a rough profile needs a positive wavenumber (rad/m)");
  if (s.bed.profile.flat()) s.bed.profile.wavenumber = s.bed.profile.phase = 0.0;  // one flat bed, one id
  // grain_scale s: the paper's 4-8 mm grains times s, in blocks of 0.025 m x s (the
  // material is unchanged: the same G, density and dimensionless contact parameters,
  // so the Rayleigh time, and a dt_fraction's step, grow with s; cohesion kc is a stress
  // and cn, ct are per-time constants, so at larger s cohesion is weaker next to a
  // grain's weight: one of the things a coarse level gets wrong)
  at_most_one(bed, "min_diameter", "grain_scale");
  at_most_one(bed, "max_diameter", "grain_scale");
  const double grain_scale = quantity_or(bed, "grain_scale", D::kNone, 1.0);
  positive(bed, "grain_scale", grain_scale);
  s.block.min_diameter = quantity_or(bed, "min_diameter", D::kLength, typed(4e-3 * grain_scale));
  s.block.max_diameter = quantity_or(bed, "max_diameter", D::kLength, typed(8e-3 * grain_scale));
  if (!(s.block.min_diameter > 0 && s.block.max_diameter >= s.block.min_diameter))
    (bed.has("min_diameter") ? bed.at("min_diameter") : bed)
        .fail(fmt::format("key 'bed.min_diameter': needs 0 < min_diameter ({:g} m) <= max_diameter ({:g} m)",
                          s.block.min_diameter, s.block.max_diameter));
  // shear_modulus_scale g: the soil's G (Table 2, 24 MPa) times g, and with it the Hertz
  // coefficients kn, kt of every law, which are linear in G (Table 2), a common DEM economy:
  // softer grains allow a longer step (T_R goes as 1/sqrt(G)) and overlap more. The laws
  // are scaled in load_scene, once the drive's are known; the bed key changes with them.
  s.shear_modulus_scale = quantity_or(bed, "shear_modulus_scale", D::kNone, 1.0);
  positive(bed, "shear_modulus_scale", s.shear_modulus_scale);
  s.block.material.shear_modulus = terra::paper_soil().shear_modulus * s.shear_modulus_scale;
  for (dem::ContactLaw* law : {&s.block.law, &s.drive.soil_soil, &s.drive.wheel_soil}) {
    law->kn *= s.shear_modulus_scale;
    law->kt *= s.shear_modulus_scale;
  }
  const std::int64_t seed = bed.optional<std::int64_t>("seed", 1);
  if (seed < 0) bed.at("seed").fail("key 'bed.seed': " + std::to_string(seed) + " is negative");
  s.block.seed = static_cast<std::uint64_t>(seed);
  read_layers(bed, s);
  s.block.side = quantity_or(bed, "block_side", D::kLength,
                             typed(terra::default_block_side(grain_scale * s.block.base.scale)));
  positive(bed, "block_side", s.block.side);
  terra::fit_block_to_bed(s.block, s.bed);
}

void read_drive(const YamlNode& drive, SceneFile& s) {
  drive.check_keys(kDriveKeys);
  terra::WheelTestParams& d = s.drive;
  // defaults: the paper's schedule for the experiment (Tables 4-6; the rough runs'
  // 20 s at constant speed read as 0.5 s rest + 0.5 s ramp + 19 s hold)
  const bool digging = d.experiment == terra::Experiment::kDigging;
  const bool rough = d.experiment == terra::Experiment::kRoughDrive;
  d.forward_speed = quantity_or(drive, "forward_speed", D::kSpeed, digging ? 0.0 : rough ? 0.1 : 0.01);
  d.slip = digging ? 0.0 : quantity(drive.at("slip"), D::kNone);
  d.spin = quantity_or(drive, "spin", D::kAngularSpeed, 0.3);
  d.rest_time = quantity_or(drive, "rest", D::kTime, 0.5);
  d.ramp_time = quantity_or(drive, "ramp", D::kTime, 0.5);
  d.hold_time = quantity_or(drive, "hold", D::kTime, digging ? 10.0 : rough ? 19.0 : 15.0);
  d.window = quantity_or(drive, "window", D::kTime, rough ? d.hold_time : std::min(5.0, d.hold_time));
  const std::int64_t min_periods = drive.optional<std::int64_t>("min_periods", 2);
  if (min_periods < 0 || min_periods > 1000)
    drive.at("min_periods").fail("key 'drive.min_periods': " + std::to_string(min_periods) + " is outside [0, 1000]");
  d.min_periods = static_cast<int>(min_periods);
  if (const auto periods = drive.find("periods"); periods && !s.bed.profile.flat()) {
    // derived: a window of N whole profile periods, and the hold that contains it
    if (!rough) fail_key(*periods, "periods applies to a rough_drive only");
    const double n = quantity(*periods, D::kNone);
    if (!(n >= 1)) fail_key(*periods, "must be at least 1");
    d.window = n * s.bed.profile.period() / d.forward_speed;
    d.hold_time = quantity_or(drive, "lead_in", D::kTime, 1.0) + d.window;
  }
  // dt_fraction f: dt = f x the Rayleigh time of the smallest grain (PAPER.md §1);
  // the paper's 3e-5 s on 4 mm grains is f = 0.45
  at_most_one(drive, "dt", "dt_fraction");
  if (const auto fraction = drive.find("dt_fraction")) {
    const double f = quantity(*fraction, D::kNone);
    if (!(f > 0 && f <= d.max_rayleigh_fraction))
      fail_key(*fraction, fmt::format("must be in (0, {}] (the largest fraction of the Rayleigh time the engine accepts)",
                                 d.max_rayleigh_fraction));
    d.dt = typed(f * dem::rayleigh_time(s.block.material, 0.5 * s.block.min_diameter));
  } else {
    d.dt = quantity_or(drive, "dt", D::kTime, 3e-5);
  }
  d.sample_interval = quantity_or(drive, "sample_interval", D::kTime, 1e-3);
  d.target_pull_error = quantity_or(drive, "target_pull_error", D::kForce, 0.0);
  d.target_torque_error = quantity_or(drive, "target_torque_error", D::kTorque, 0.0);
  d.early_stop_check = quantity_or(drive, "early_stop_check", D::kTime, 0.25);
  if (d.target_pull_error < 0) fail_key(drive.at("target_pull_error"), "must not be negative (0: no target)");
  if (d.target_torque_error < 0) fail_key(drive.at("target_torque_error"), "must not be negative (0: no target)");
  positive(drive, "early_stop_check", d.early_stop_check);
  d.slip_tolerance = quantity_or(drive, "slip_tolerance", D::kNone, 0.01);
  d.speed_tolerance = quantity_or(drive, "speed_tolerance", D::kNone, 0.02);
  d.report_times.clear();
  if (const auto times = drive.find("report_times"))
    for (const YamlNode& t : times->items()) d.report_times.push_back(quantity(t, D::kTime));
  d.gains.force_per_speed_error = drive.optional<double>("force_gain", 0.0);
  d.gains.torque_per_spin_error = drive.optional<double>("torque_gain", 0.0);
  if (!digging) positive(drive, "forward_speed", d.forward_speed);
  if (!(d.slip < 1.0)) drive.at("slip").fail("key 'drive.slip': slip must be below 1");
  positive(drive, "hold", d.hold_time);
  positive(drive, "dt", d.dt);
  s.block.dt = d.dt;
}

// sleep.wake_region: box (the default) or load_bulb, whose bulb_stress_fraction (0 or left
// out: the engine's 0.1) must be a fraction in (0, 1)
void read_wake_region(const YamlNode& sleep, dem::Sleeping& z) {
  const std::string region = sleep.optional<std::string>("wake_region", "box");
  if (region == "load_bulb") {
    z.wake_region = dem::WakeRegion::kLoadBulb;
  } else if (region != "box") {
    fail_key(sleep.at("wake_region"), "unknown wake region '" + region + "' (expected box or load_bulb)");
  }
  const auto fraction = sleep.find("bulb_stress_fraction");
  if (!fraction) return;
  if (z.wake_region != dem::WakeRegion::kLoadBulb) fail_key(*fraction, "applies to wake_region: load_bulb only");
  z.bulb_stress_fraction = quantity(*fraction, D::kNone);
  if (!(z.bulb_stress_fraction >= 0 && z.bulb_stress_fraction < 1))
    fail_key(*fraction, "must be a fraction of the contact pressure in (0, 1) (0: the engine's 0.1)");
}

// sleep: values left out (or 0) take the engine's defaults, from the grain size (dem::Sleeping)
void read_sleep(const YamlNode& sleep, SceneFile& s) {
  sleep.check_keys(kSleepKeys);
  dem::Sleeping& z = s.drive.sleeping;
  z.enabled = sleep.optional<bool>("enabled", false);
  z.still_speed = quantity_or(sleep, "still_speed", D::kSpeed, 0.0);
  z.still_time = quantity_or(sleep, "still_time", D::kTime, 0.0);
  z.wake_distance = quantity_or(sleep, "wake_distance", D::kLength, 0.0);
  z.wake_speed = quantity_or(sleep, "wake_speed", D::kSpeed, 0.0);
  z.check_interval = quantity_or(sleep, "check_interval", D::kTime, 0.0);
  z.settled_start = sleep.optional<bool>("settled_start", true);  // a drive starts on a settled bed
  const std::pair<std::string_view, double> values[] = {{"still_speed", z.still_speed},
                                                        {"still_time", z.still_time},
                                                        {"wake_distance", z.wake_distance},
                                                        {"wake_speed", z.wake_speed},
                                                        {"check_interval", z.check_interval}};
  for (const auto& [key, value] : values)
    if (value < 0) fail_key(sleep.at(key), "must not be negative");
  read_wake_region(sleep, z);
}

// bed.length: auto (see the header)
double auto_bed_length(const SceneFile& s) {
  const double outer = terra::outer_radius(s.wheel);
  const double grain = s.block.max_diameter;
  const terra::WheelTestParams& d = s.drive;
  const double travel = d.forward_speed * (0.5 * d.ramp_time + d.hold_time);
  // start: frozen edge + outer radius + a grain (wheel_test's placement); end: the same
  return 2.0 * (grain + outer + grain) + travel + 2.0 * grain;
}

}  // namespace

SceneFile load_scene(const YamlNode& root) {
  root.check_keys(kSections);
  SceneFile s;
  s.source = root.file();
  s.drive.experiment = experiment_from(root.at("experiment"));
  const bool digging = s.drive.experiment == terra::Experiment::kDigging;
  // a section left out entirely takes the paper's values
  const auto file = std::make_shared<const std::string>(s.source);
  const auto section_or_empty = [&](const char* name) {
    return root.find(name).value_or(YamlNode::assembled({}, file, name, YAML::Mark()));
  };
  read_wheel(root.at("wheel"), s);
  const YamlNode bed = section_or_empty("bed");
  read_bed(bed, s);
  if (!digging && !root.has("drive"))
    root.fail("missing required section 'drive' (a " + std::string(terra::experiment_name(s.drive.experiment)) +
              " needs at least its 'slip')");
  read_drive(section_or_empty("drive"), s);
  if (s.bed.length == 0.0) {
    s.bed.length = auto_bed_length(s);
    terra::fit_block_to_bed(s.block, s.bed);
  }
  if (const auto sleep = root.find("sleep")) read_sleep(*sleep, s);
  if (const auto outputs = root.find("outputs")) {
    outputs->check_keys(kOutputKeys);
    s.write_series = outputs->optional<bool>("series", true);
    s.snapshot_interval = quantity_or(*outputs, "snapshot_interval", D::kTime, 0.0);
    s.drive.energy_ledger = outputs->optional<bool>("energy", false);  // not physics: not in the run id
  }
  check_scene(s, root);  // ranges and cross-checks, before anything is built
  return s;
}

bool is_scene_key(std::string_view path) {
  const auto dot = path.find('.');
  if (dot == std::string_view::npos) return path == "experiment";
  const std::string_view section = path.substr(0, dot), key = path.substr(dot + 1);
  const auto in = [key](const auto& keys) { return std::find(keys.begin(), keys.end(), key) != keys.end(); };
  if (section == "wheel") return in(kWheelKeys);
  if (section == "bed") return in(kBedKeys);
  if (section == "drive") return in(kDriveKeys);
  if (section == "sleep") return in(kSleepKeys);
  if (section == "outputs") return in(kOutputKeys);
  return false;
}

SceneFile load_scene_file(const std::filesystem::path& path) { return load_scene(load_yaml_file(path).root()); }

std::vector<std::pair<std::string, std::string>> physics_fields(const SceneFile& s) {
  const terra::WheelTestParams& d = s.drive;
  std::vector<std::pair<std::string, std::string>> fields{
      {"experiment", terra::experiment_name(d.experiment)},
      {"wheel.type", s.wheel_type},
      {"wheel.mass", exact(s.wheel.mass)},
      {"wheel.member_scale", exact(s.wheel.member_scale)},
      {"bed.width", exact(s.bed.width)},
      {"bed.length", exact(s.bed.length)},
      {"bed.depth", exact(s.bed.depth)},
      {"bed.amplitude", exact(s.bed.profile.amplitude)},
      {"bed.wavenumber", exact(s.bed.profile.wavenumber)},
      {"bed.phase", exact(s.bed.profile.phase)},
      {"bed.min_diameter", exact(s.block.min_diameter)},
      {"bed.max_diameter", exact(s.block.max_diameter)},
      {"bed.seed", std::to_string(s.block.seed)},
      {"bed.block_side", exact(s.block.side)},
      {"drive.forward_speed", exact(d.forward_speed)},
      {"drive.slip", exact(d.slip)},
      {"drive.spin", exact(d.spin)},
      {"drive.rest", exact(d.rest_time)},
      {"drive.ramp", exact(d.ramp_time)},
      {"drive.hold", exact(d.hold_time)},
      {"drive.window", exact(d.window)},
      {"drive.min_periods", std::to_string(d.min_periods)},
      {"drive.dt", exact(d.dt)},
      {"drive.sample_interval", exact(d.sample_interval)},
      {"drive.slip_tolerance", exact(d.slip_tolerance)},
      {"drive.speed_tolerance", exact(d.speed_tolerance)},
      {"drive.report_times", exact_list(d.report_times)},
      {"drive.force_gain", exact(d.gains.force_per_speed_error)},
      {"drive.torque_gain", exact(d.gains.torque_per_spin_error)},
  };
  // keys added after the first studies ran enter only when set away from their default,
  // so the ids of every run before them stay valid
  if (s.shear_modulus_scale != 1.0) fields.emplace_back("bed.shear_modulus_scale", exact(s.shear_modulus_scale));
  if (s.bed.fine_layer > 0) {
    fields.emplace_back("bed.fine_layer", exact(s.bed.fine_layer));
    fields.emplace_back("bed.coarse_scale", exact(s.block.base.scale));
  }
  if (d.target_pull_error > 0 || d.target_torque_error > 0) {
    fields.emplace_back("drive.target_pull_error", exact(d.target_pull_error));
    fields.emplace_back("drive.target_torque_error", exact(d.target_torque_error));
    // whole periods decide on a rough profile: the flat-bed spacing is not used there
    if (s.bed.profile.flat() || d.experiment != terra::Experiment::kRoughDrive)
      fields.emplace_back("drive.early_stop_check", exact(d.early_stop_check));
  }
  // sleeping soil likewise
  if (const dem::Sleeping& z = d.sleeping; z.enabled)
    fields.insert(fields.end(), {{"sleep.enabled", "true"},
                                 {"sleep.still_speed", exact(z.still_speed)},
                                 {"sleep.still_time", exact(z.still_time)},
                                 {"sleep.wake_distance", exact(z.wake_distance)},
                                 {"sleep.wake_speed", exact(z.wake_speed)},
                                 {"sleep.check_interval", exact(z.check_interval)},
                                 {"sleep.settled_start", z.settled_start ? "true" : "false"}});
  // the load bulb only where chosen: a box scene keeps the id it had before the choice existed
  if (const dem::Sleeping& z = d.sleeping; z.enabled && z.wake_region == dem::WakeRegion::kLoadBulb)
    fields.insert(fields.end(), {{"sleep.wake_region", "load_bulb"},
                                 {"sleep.bulb_stress_fraction", exact(z.bulb_stress_fraction)}});
  return fields;
}


namespace {

void law_fields(std::string& text, const std::string& name, const dem::ContactLaw& l) {
  text += name + "=kn " + exact(l.kn) + " kt " + exact(l.kt) + " cn " + exact(l.cn) + " ct " + exact(l.ct) +
          " mu_c " + exact(l.mu_c) + " mu_r " + exact(l.mu_r) + " kc " + exact(l.kc) + " damping " +
          std::to_string(static_cast<int>(l.damping)) + " e " + exact(l.restitution) + "\n";
}

}  // namespace

std::string run_key_text(const SceneFile& s) {
  std::string text;
  for (const auto& [key, value] : physics_fields(s)) text += key + "=" + value + "\n";
  // and what the file cannot set but the physics depends on: the bed's whole key (engine
  // version, materials, laws, settle criteria), the wheel's geometry, the experiment's constants
  std::istringstream bed(terra::bed_key_text(s.block, s.bed));
  for (std::string line; std::getline(bed, line);) text += "soil." + line + "\n";
  const terra::WheelParams& w = s.wheel;
  text += "wheel.geometry=r " + exact(w.radius) + " width " + exact(w.width) + " tread_d " + exact(w.tread_diameter) +
          " grouser_d " + exact(w.grouser_diameter) + " profile " + std::to_string(static_cast<int>(w.profile)) +
          " tread_r " + exact(w.tread_radius) + " grousers " + std::to_string(w.grouser_count) + " h " +
          exact(w.grouser_height) + " closed " + std::to_string(w.closed_sides) + " lip " + exact(w.sidewall_height) +
          " spacing " + exact(w.spacing_fraction) + " packing " + std::to_string(static_cast<int>(w.tread_packing)) +
          " layers " + std::to_string(w.grouser_layers) + " phase " + exact(w.grouser_phase) + "\n";
  const terra::WheelTestParams& d = s.drive;
  law_fields(text, "drive.wheel_soil", d.wheel_soil);
  law_fields(text, "drive.soil_soil", d.soil_soil);
  text += "drive.start_x=" + exact(d.start_x) + "\ndrive.drop_gap=" + exact(d.drop_gap) +
          "\ndrive.max_rayleigh_fraction=" + exact(d.max_rayleigh_fraction) + "\n";
  return text;
}

std::string run_id(const SceneFile& s) { return terra::key_hash(run_key_text(s)); }

std::string spec_json(const SceneFile& s) {
  std::string json = "{";
  bool first = true;
  for (const auto& [key, value] : physics_fields(s)) {
    const bool text = key == "experiment" || key == "wheel.type";
    json += (first ? "\"" : ",\"") + key + "\":" + (text ? "\"" + value + "\"" : value);
    first = false;
  }
  return json + "}";
}

std::string resolved_scene_yaml(const SceneFile& s) {
  std::ostringstream os;
  os << "# resolved: every value as the run used it (run id " << run_id(s) << ")\n";
  // one map per section, in the order sections first appear (fields added later to
  // physics_fields come after the others but belong to their section)
  std::vector<std::pair<std::string, std::string>> sections;  // name, its lines
  for (const auto& [key, value] : physics_fields(s)) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      os << key << ": " << value << "\n";
      continue;
    }
    const std::string section = key.substr(0, dot);
    if (section == "drive" && s.drive.experiment == terra::Experiment::kDigging && key == "drive.slip") continue;
    auto it = std::find_if(sections.begin(), sections.end(), [&](const auto& x) { return x.first == section; });
    if (it == sections.end()) it = sections.insert(sections.end(), {section, ""});
    it->second += "  " + key.substr(dot + 1) + ": " + value + "\n";
  }
  for (const auto& [section, lines] : sections) os << section << ":\n" << lines;
  os << "outputs:\n  series: " << (s.write_series ? "true" : "false") << "\n  snapshot_interval: "
     << exact(s.snapshot_interval) << "\n";
  if (s.drive.energy_ledger) os << "  energy: true\n";
  return os.str();
}

}  // namespace campaign
