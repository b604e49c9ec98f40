#include "scene/scene_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>

#include "dem/material.hpp"
#include "terra/wheel.hpp"

namespace campaign {

namespace {

// Locates "section.key" in the scene's document: the key if set, else its section,
// else the root; messages always name the key.
class SceneKeys {
 public:
  explicit SceneKeys(const YamlNode& root) : root_(root) {}

  [[noreturn]] void fail(std::string_view key, const std::string& why) const {
    located(key).fail(fmt::format("key '{}': {}", key, why));
  }
  void require(bool ok, std::string_view key, const std::string& why) const {
    if (!ok) fail(key, why);
  }
  // finite and within [lo, hi] (either end open when the flag says so)
  void range(std::string_view key, double v, double lo, double hi, std::string_view unit, bool lo_open = false) const {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    if (!ok) fail(key, fmt::format("{:g} {} is outside {}{:g}, {:g}]", v, unit, lo_open ? "(" : "[", lo, hi));
  }

 private:
  YamlNode located(std::string_view key) const {
    const auto dot = key.find('.');
    if (dot == std::string_view::npos) return root_.find(key).value_or(root_);
    const std::optional<YamlNode> section = root_.is_map() ? root_.find(key.substr(0, dot)) : std::nullopt;
    if (!section) return root_;
    if (const auto leaf = section->is_map() ? section->find(key.substr(dot + 1)) : std::nullopt) return *leaf;
    return *section;
  }
  const YamlNode& root_;
};

constexpr double kMinMemberScale = 0.5;

struct ControllerBound {
  double force = 0, torque = 0;
};

// The wheel's moment of inertia about its axle, as terra::run_wheel_test computes it.
// Building the wheel (93k members at member_scale 1, 4x that at 0.5) and summing its
// inertia is by far the costliest step of reading a scene, and a study's runs share a
// few wheels, so each is computed once per process. It depends on the type, member_scale
// and mass only (the rest of WheelParams is the type's constant).
double axle_inertia(const SceneFile& s) {
  using Key = std::tuple<std::string, double, double>;
  static std::mutex mutex;
  static std::map<Key, double> computed;
  constexpr std::size_t kMaxKept = 1024;
  const Key key{s.wheel_type, s.wheel.member_scale, s.wheel.mass};
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = computed.find(key); it != computed.end()) return it->second;
  if (computed.size() >= kMaxKept) computed.clear();
  const double inertia = terra::wheel_inertia(terra::build_wheel(s.wheel), s.wheel.mass)(1, 1);
  computed.emplace(key, inertia);
  return inertia;
}

// k_v dt / m <= 1 and k_w dt / I_yy <= 1 (terra::run_wheel_test's refusal). The wheel's
// inertia is needed only when a torque gain is given (0, the default, is automatic).
ControllerBound controller_bound(const SceneFile& s) {
  const double dt = s.drive.dt;
  ControllerBound b{s.wheel.mass / dt, INFINITY};
  if (s.drive.gains.torque_per_spin_error > 0) b.torque = axle_inertia(s) / dt;
  return b;
}

void check_wheel(const SceneFile& s, const SceneKeys& k) {
  k.range("wheel.mass", s.wheel.mass, 0.0, 1000.0, "kg", true);
  // below 0.5 the wheel has more than 4x the paper's members (0.05: 400x, 37 million),
  // which no run can afford and which building it to check a gain would already not survive
  k.range("wheel.member_scale", s.wheel.member_scale, kMinMemberScale, 10.0, "(times the paper's member size)");
}

// Two resolutions: a base of coarser grains, deep enough for its frozen bottom and a
// free grain above it, under a fine layer that stays inside the bed.
void check_layers(const SceneFile& s, const SceneKeys& k) {
  const double scale = s.block.base.scale, coarse = scale * s.block.max_diameter;
  k.range("bed.coarse_scale", scale, 1.0, 4.0, "(times the fine grains' size)", true);
  const double frozen = s.bed.frozen_thickness > 0 ? s.bed.frozen_thickness : coarse;
  const double base = s.bed.depth - 2 * s.bed.profile.amplitude - s.bed.fine_layer;
  k.require(base >= frozen + coarse, "bed.fine_layer",
            fmt::format("{:g} m leaves {:g} m of base under the troughs: not one coarse grain of {:g} m above "
                        "its frozen bottom of {:g} m (bed.depth {:g} m); drop the coarse base or thin the layer",
                        s.bed.fine_layer, base, coarse, frozen, s.bed.depth));
  k.require(s.block.side >= 2 * coarse, "bed.block_side",
            fmt::format("{:g} m is less than 2 coarse grains of {:g} m", s.block.side, coarse));
}

void check_bed(const SceneFile& s, const SceneKeys& k) {
  const double d_min = s.block.min_diameter, d_max = s.block.max_diameter;
  k.range("bed.min_diameter", d_min, 0.0, 0.1, "m", true);
  k.range("bed.max_diameter", d_max, d_min, 0.1, "m (and at least min_diameter)");
  k.require(d_max <= 10 * d_min, "bed.max_diameter",
            fmt::format("{:g} m is more than 10 times min_diameter {:g} m (grains that far apart in size pack "
                        "and step badly)", d_max, d_min));
  k.range("bed.width", s.bed.width, 0.0, 10.0, "m", true);
  k.range("bed.length", s.bed.length, 0.0, 100.0, "m", true);
  k.range("bed.depth", s.bed.depth, 0.0, 2.0, "m", true);
  // the grains against the bed: a bed must be several grains deep, wide and long
  const double frozen = s.bed.frozen_thickness > 0 ? s.bed.frozen_thickness : d_max;
  k.require(s.bed.depth >= frozen + d_max, "bed.depth",
            fmt::format("{:g} m holds not even one grain of {:g} m above its frozen bottom of {:g} m", s.bed.depth,
                        d_max, frozen));
  k.require(s.block.side >= 2 * d_max, "bed.block_side",
            fmt::format("{:g} m is less than 2 grains of {:g} m", s.block.side, d_max));
  // the bed against the wheel: it must fit in it (smoke presets keep the wheel that
  // close to the frozen edges; the physics presets leave a wide margin)
  const double outer = terra::outer_radius(s.wheel);
  k.require(s.bed.width > s.wheel.width, "bed.width",
            fmt::format("{:g} m is narrower than the {} wheel ({:g} m wide)", s.bed.width, s.wheel_type,
                        s.wheel.width));
  k.require(s.bed.length > 2 * outer, "bed.length",
            fmt::format("{:g} m is shorter than the {} wheel's outer diameter ({:g} m)", s.bed.length, s.wheel_type,
                        2 * outer));
  // the profile against the bed: a trough must leave soil above the frozen bottom
  const terra::TerrainProfile& p = s.bed.profile;
  k.require(p.amplitude < s.bed.depth - frozen, "bed.amplitude",
            fmt::format("{:g} m reaches the frozen bottom: its troughs at {:g} m lie below the {:g} m frozen layer "
                        "(bed.depth {:g} m)", p.amplitude, s.bed.depth - p.amplitude, frozen, s.bed.depth));
  if (!p.flat()) {
    k.range("bed.wavenumber", p.wavenumber, 0.0, 1e4, "rad/m", true);
    k.require(p.period() >= 2 * d_max, "bed.wavenumber",
              fmt::format("{:g} rad/m makes a period of {:g} m, shorter than two grains of {:g} m", p.wavenumber,
                          p.period(), d_max));
  }
  k.range("bed.shear_modulus_scale", s.shear_modulus_scale, 0.0, 100.0, "", true);
  if (s.bed.fine_layer > 0) check_layers(s, k);
}

void check_schedule(const SceneFile& s, const SceneKeys& k) {
  const terra::WheelTestParams& d = s.drive;
  const bool digging = d.experiment == terra::Experiment::kDigging;
  if (!digging) {
    k.range("drive.forward_speed", d.forward_speed, 0.0, 10.0, "m/s", true);
    k.range("drive.slip", d.slip, -1.0, 1.0, "", true);
    k.require(d.slip < 1.0, "drive.slip", "slip must be below 1 (1: the wheel spins in place)");
  } else {
    k.range("drive.spin", d.spin, 0.0, 100.0, "rad/s", true);
  }
  k.range("drive.rest", d.rest_time, 0.0, 1e4, "s");
  k.range("drive.ramp", d.ramp_time, 0.0, 1e4, "s");
  k.range("drive.hold", d.hold_time, 0.0, 1e4, "s", true);
  k.range("drive.window", d.window, 0.0, d.hold_time, "s (the window lies within the hold)", true);
  k.require(d.min_periods >= 0, "drive.min_periods", fmt::format("{} is negative", d.min_periods));
  const double total = d.rest_time + d.ramp_time + d.hold_time;
  for (std::size_t i = 0; i < d.report_times.size(); ++i)
    k.range("drive.report_times", d.report_times[i], 0.0, total, "s (within rest + ramp + hold)");
}

void check_numerics(const SceneFile& s, const SceneKeys& k) {
  const terra::WheelTestParams& d = s.drive;
  const double dt_limit = largest_time_step(s);
  k.require(std::isfinite(d.dt) && d.dt > 0, "drive.dt", fmt::format("{:g} s is not a positive time step", d.dt));
  const double tr = dem::rayleigh_time(s.block.material, 0.5 * s.block.min_diameter);
  k.require(d.dt <= dt_limit, "drive.dt",
            fmt::format("{:g} s is {:.3g} Rayleigh times of the smallest grain ({:g} m, T_R = {:.4g} s); the engine "
                        "accepts at most {:g} T_R = {:.4g} s (or give drive.dt_fraction)",
                        d.dt, d.dt / tr, s.block.min_diameter, tr, d.max_rayleigh_fraction, dt_limit));
  const double steps = (d.rest_time + d.ramp_time + d.hold_time) / d.dt;
  k.require(steps <= 1e10, "drive.dt", fmt::format("{:.3g} steps: far more than any run can take", steps));
  k.range("drive.sample_interval", d.sample_interval, d.dt, d.window / 10,
          "s (at least dt, and at most a tenth of the window)");
  k.range("drive.slip_tolerance", d.slip_tolerance, 0.0, 1.0, "", true);
  k.range("drive.speed_tolerance", d.speed_tolerance, 0.0, 1.0, "", true);
  k.range("drive.target_pull_error", d.target_pull_error, 0.0, 1e6, "N");
  k.range("drive.target_torque_error", d.target_torque_error, 0.0, 1e6, "N m");
  k.range("drive.early_stop_check", d.early_stop_check, 0.0, 1e4, "s", true);
  // P gains: 0 is automatic (the stiffest well-damped gain); above k dt / m = 1 the
  // engine refuses them (terra/wheel_test.hpp), so they are refused here first
  const ControllerBound bound = controller_bound(s);
  k.range("drive.force_gain", d.gains.force_per_speed_error, 0.0, bound.force, "N s/m (at most wheel mass / dt)");
  k.range("drive.torque_gain", d.gains.torque_per_spin_error, 0.0, bound.torque,
          "N m s (at most the wheel's inertia about its axle / dt)");
  k.range("outputs.snapshot_interval", s.snapshot_interval, 0.0, 1e4, "s");
  if (s.snapshot_interval > 0)
    k.require(s.snapshot_interval >= d.dt, "outputs.snapshot_interval",
              fmt::format("{:g} s is shorter than the time step {:g} s", s.snapshot_interval, d.dt));
}

}  // namespace

double largest_time_step(const SceneFile& s) {
  return s.drive.max_rayleigh_fraction * dem::rayleigh_time(s.block.material, 0.5 * s.block.min_diameter);
}

void check_scene(const SceneFile& s, const YamlNode& root) {
  const SceneKeys keys(root);
  check_wheel(s, keys);
  check_bed(s, keys);
  check_schedule(s, keys);
  check_numerics(s, keys);
}

}  // namespace campaign
