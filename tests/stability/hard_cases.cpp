#include "hard_cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "../engine/pour.hpp"
#include "dem/guards.hpp"
#include "terra/checkpoint_file.hpp"
#include "terra/paper_material.hpp"
#include "terra/settle.hpp"
#include "terra/time_series.hpp"

namespace stability {

namespace {

using dem::Vec3;

double sphere_mass(double density, double radius) { return density * 4.0 / 3.0 * dem::kPi * std::pow(radius, 3); }

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// Steps a World, watching what every case checks.
struct Watch {
  Outcome& out;
  double most_springs = 0.0;  // the most the contacts' springs held at once, J
  bool step(dem::World& world) {
    const dem::StepStatus s = world.step();
    ++out.steps;
    out.worst_overlap = std::max(out.worst_overlap, world.last_contacts().worst_overlap_ratio);
    if (!s.ok()) {
      out.failure = s.message;
      out.stopped_by = s.failed;
      return false;
    }
    const dem::EnergyReport e = *world.energy();
    out.worst_residual = std::max(out.worst_residual, std::abs(e.residual()));
    most_springs = std::max(most_springs, e.normal_elastic + e.tangential_elastic);
    return true;
  }
};

// The energy that went through the contacts: the most their springs held at once, and
// every joule put in (walls, bodies' inputs, gravity) or dissipated since the start.
double through_contacts(const dem::EnergyReport& e, double most_springs) {
  return most_springs + std::abs(e.work_in()) + e.dissipated() + std::abs(e.gravitational - e.account.initial_gravitational);
}

// The common end of a case run in a World: the ledger's final figures and the checks.
void finish(Outcome& out, const dem::World& world, const ContactScale& contacts, double most_springs,
            bool conservative) {
  const dem::EnergyReport e = *world.energy();
  const double energy = through_contacts(e, most_springs);
  out.ran = out.failure.empty();
  out.overlap_guard = world.scene().numerics.max_overlap_fraction;
  out.scale = energy;
  out.tolerance = verlet_tolerance(contacts, world.scene().numerics.dt, out.worst_overlap, energy);
  out.conservative = conservative;
  out.energy_gain = e.mechanical() - e.account.initial - e.work_in();
  out.figures.insert(out.figures.end(), {{"dissipated_J", e.dissipated()},
                                         {"sliding_J", e.account.sliding},
                                         {"stiffness_change_J", e.account.stiffness_change},
                                         {"residual_end_J", e.residual()}});
  out.judge();
}

// Table 2's soil as a material (Table 2: 2300 kg/m^3, G 24 MPa, nu 0.3).
dem::SceneDesc paper_scene(const dem::ContactLaw& law, double dt) {
  dem::SceneDesc d;
  d.add_material(terra::paper_soil());
  d.set_pair_law(0, 0, law);
  d.domain = {Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.1)};
  d.gravity = Vec3::Zero();
  d.numerics.dt = dt;
  d.numerics.energy_ledger = true;
  return d;
}

}  // namespace

dem::ContactLaw paper_soil_law() { return terra::paper_soil_soil_law(); }

void Outcome::judge() {
  const auto fail = [this](const std::string& what) { violations.push_back(what); };
  if (!ran && !refused()) fail("a guard stopped it: " + failure);
  // (an allowed stop by the overlap guard reached it by definition)
  const bool overlap_refused = refused() && stopped_by == dem::Check::kExcessiveOverlap;
  if (!overlap_refused && !(worst_overlap < overlap_guard)) fail("overlap " + fmt(worst_overlap) + " of the radius reached the guard " + fmt(overlap_guard));
  if (!(worst_residual <= tolerance))
    fail("the ledger's residual " + fmt(worst_residual) + " J exceeds its tolerance " + fmt(tolerance) + " J");
  if (conservative && !(energy_gain <= tolerance))
    fail("energy gained: " + fmt(energy_gain) + " J (tolerance " + fmt(tolerance) + " J)");
}

double verlet_tolerance(const ContactScale& c, double dt, double worst_overlap, double energy) {
  const double d_max = worst_overlap * c.radius;
  const double omega_sq = std::max(1.5 * c.kn, 3.5 * c.kt) * std::sqrt(c.r_eff * d_max) / c.m_eff;
  return 2.0 * 0.25 * omega_sq * dt * dt * energy;
}

namespace {
// each target with its name in a suite file and in a case's name
constexpr struct {
  Target target;
  const char* key;
  const char* description;
} kTargets[] = {{Target::kPlane, "plane", "plane wall"},
                {Target::kFrozenSphere, "frozen_grain", "frozen grain"},
                {Target::kClumpMember, "clump_member", "clump member"}};
}  // namespace

const char* target_name(Target t) {
  for (const auto& entry : kTargets)
    if (entry.target == t) return entry.description;
  return "?";
}

std::optional<Target> target_from_key(const std::string& key) {
  for (const auto& entry : kTargets)
    if (key == entry.key) return entry.target;
  return std::nullopt;
}

Outcome grazing_impact(const Impact& im) {
  Outcome out;
  std::ostringstream name;
  name << "grazing " << im.angle << " deg on a " << target_name(im.target) << ", mu " << im.mu
       << (im.cohesion ? ", cohesion" : "");
  out.name = name.str();
  dem::ContactLaw law = paper_soil_law();
  law.mu_c = im.mu;
  law.mu_r = 0.0;
  if (!im.cohesion) law.kc = 0.0;
  dem::SceneDesc d = paper_scene(law, im.dt);
  const double r = im.radius, a = im.angle * dem::kPi / 180.0;
  const double m = sphere_mass(d.materials[0].density, r);
  // the partner: its centre at the origin, the grain arriving from +z so that n = +z at first touch
  ContactScale contacts{law.kn, law.kt, r, m, r};
  double reach = r;
  switch (im.target) {
    case Target::kPlane:
      d.walls.push_back({"plane", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
      reach = r;
      break;
    case Target::kFrozenSphere:
      d.spheres.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), r, 0, true});
      reach = 2 * r;
      contacts.r_eff = 0.5 * r;
      break;
    case Target::kClumpMember: {
      // a row of three members, 100 grains heavy, free in every degree of freedom
      dem::BodyDesc clump;
      clump.name = "clump";
      for (int k = -1; k <= 1; ++k) {
        clump.member_positions.push_back(Vec3(1.5 * r * k, 0, 0));
        clump.member_radii.push_back(r);
      }
      clump.mass = 100 * m;
      clump.inertia = Vec3(0.4 * clump.mass * r * r, 2 * clump.mass * r * r, 2 * clump.mass * r * r).asDiagonal();
      clump.gravity = false;
      d.bodies.push_back(clump);
      reach = 2 * r;
      contacts.r_eff = 0.5 * r;
      contacts.m_eff = m * clump.mass / (m + clump.mass);
      break;
    }
  }
  d.spheres.push_back({Vec3(0, 0, reach + 1e-6), Vec3(im.speed * std::sin(a), 0, -im.speed * std::cos(a)),
                       Vec3::Zero(), r, 0, false});
  dem::World world(d, 1);
  Watch watch{out};
  // until well after it left: a grazing contact slides a while
  const double t_end = 40.0 * r / std::max(im.speed * std::cos(a), 1e-3) + 100 * im.dt;
  bool touched = false;
  while (world.state().time < t_end && watch.step(world)) {
    const bool now = world.last_contacts().contacts > 0;
    if (touched && !now && world.energy()->stored() == 0.0) break;  // off again
    touched |= now;
  }
  const dem::EnergyReport e = *world.energy();
  out.figures.push_back({"kinetic_after/before", e.kinetic() / (0.5 * m * im.speed * im.speed)});
  finish(out, world, contacts, watch.most_springs, /*conservative=*/true);
  return out;
}

Outcome wheel_case(const std::string& name, const terra::SoilBed& bed, const terra::WheelSpec& wheel,
                   terra::WheelTestParams p, int threads, const std::filesystem::path& series,
                   dem::Check refusal_allowed) {
  Outcome out;
  out.name = name;
  out.refusal_allowed = refusal_allowed;
  p.energy_ledger = true;
  terra::WheelTestOutputs outputs;
  outputs.series = series;
  const terra::WheelTestResult r = terra::run_wheel_test(bed, wheel, p, threads, outputs);
  out.steps = static_cast<std::int64_t>(std::llround(r.simulated_time / p.dt));
  out.worst_overlap = r.worst_overlap_ratio;
  out.overlap_guard = dem::Numerics{}.max_overlap_fraction;  // the wheel scene's guard
  out.ran = r.status.ok();
  if (!out.ran) {
    out.failure = r.status.message;
    out.stopped_by = r.status.failed;
  }
  const terra::TimeSeries s = terra::read_time_series(series);
  const std::vector<double>& residual = s.column("energy_residual");
  const std::vector<double>& normal = s.column("energy_elastic_normal");
  const std::vector<double>& tangential = s.column("energy_elastic_tangential");
  double most_springs = 0.0;
  for (std::size_t k = 0; k < residual.size(); ++k) {
    out.worst_residual = std::max(out.worst_residual, std::abs(residual[k]));
    most_springs = std::max(most_springs, normal[k] + tangential[k]);
  }
  const dem::EnergyReport& e = *r.energy;
  // the grains (the smallest against an equal one) set the fastest mode; the energy that
  // went through the contacts is what the wheel's inputs and gravity put in and damping took
  double r_min = 1.0;
  for (const auto& g : bed.spheres) r_min = std::min(r_min, g.radius);
  const double m_min = sphere_mass(bed.material.density, r_min);
  const ContactScale contacts{p.soil_soil.kn, p.soil_soil.kt, 0.5 * r_min, 0.5 * m_min, r_min};
  const double passed = through_contacts(e, most_springs);
  out.scale = passed;
  out.tolerance = verlet_tolerance(contacts, p.dt, out.worst_overlap, passed);
  out.conservative = false;
  out.energy_gain = e.mechanical() - e.account.initial - e.work_in();
  out.figures = {{"work_bodies_J", e.account.body_work}, {"dissipated_J", e.dissipated()},
                 {"sliding_J", e.account.sliding},      {"rolling_J", e.account.rolling},
                 {"removed_J", e.account.removed},      {"residual_end_J", e.residual()},
                 {"escaped_grains", static_cast<double>(r.escaped_grains)}};
  if (r.stats.count("sinkage")) out.figures.push_back({"sinkage_mean_m", r.stats.at("sinkage").mean});
  out.judge();
  return out;
}

Outcome resting_bed(const RestingBed& b) {
  Outcome out;
  out.name = "resting bed at " + fmt(b.fraction) + " of the allowed Rayleigh step, " + std::to_string(b.steps) + " steps";
  dem::SceneDesc d = fixtures::poured_block(b.seed, b.layers);
  const dem::Material& soil = d.materials[0];
  double r_min = 1.0, r_max = 0.0;
  for (const auto& s : d.spheres) {
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
  }
  d.set_pair_law(0, 0, paper_soil_law());
  d.numerics.dt = b.fraction * d.numerics.max_rayleigh_fraction * dem::rayleigh_time(soil, r_min);
  d.numerics.energy_ledger = true;
  dem::World world(d, 1);
  // settled as the soil-bed procedure means it (terra/settle.hpp: at the rattling plateau)
  terra::SettleCriterion settled;
  settled.max_time = b.settle_time;
  settled.hold_time = b.settle_hold;
  const terra::SettleReport report = terra::settle(world, settled);
  out.steps = world.state().step;
  if (!report.met) out.violations.push_back("it did not settle: " + report.describe());
  const int n = world.scene().sphere_count;
  const std::vector<Vec3> rest = world.state().position;
  const auto mean_height = [&] {
    double z = 0.0;
    for (int i = 0; i < n; ++i) z += world.state().position[i].z() / n;
    return z;
  };
  const double height_at_rest = mean_height();
  const dem::EnergyReport at_rest = *world.energy();
  const double diameter = 2 * r_max;
  const double mgd = sphere_mass(soil.density, 0.5 * (r_min + r_max)) * 9.81 * diameter;
  double worst_kinetic = 0.0, worst_grain = 0.0, mean_shift = 0.0;
  Watch watch{out};
  const dem::NeighborSearch& nb = world.neighbors();
  for (std::int64_t s = 0; s < b.steps && watch.step(world); ++s) {
    if (s % 100 != 0 && s + 1 != b.steps) continue;
    worst_kinetic = std::max(worst_kinetic, world.sphere_kinetic_energy() / n / mgd);
  }
  for (int i = 0; i < n; ++i) {
    const double shift = std::sqrt(nb.wrap.distance_sq(world.state().position[i], rest[i])) / diameter;
    worst_grain = std::max(worst_grain, shift);
    mean_shift += shift / n;
  }
  const double sinking = (height_at_rest - mean_height()) / diameter;
  out.figures = {{"dt_s", d.numerics.dt},
                 {"settled_after_s", report.simulated_time},
                 {"kinetic_per_grain/mgd", worst_kinetic},
                 {"mean_shift/d", mean_shift},
                 {"sinking/d", sinking},
                 {"worst_grain_shift/d", worst_grain}};
  {
    const dem::EnergyReport e = *world.energy();
    const auto& a = e.account;
    const auto& b0 = at_rest.account;
    out.figures.insert(out.figures.end(), {{"rest_gravity_J", e.gravitational - at_rest.gravitational},
                                           {"rest_rolling_J", a.rolling - b0.rolling},
                                           {"rest_sliding_J", a.sliding - b0.sliding},
                                           {"rest_damping_J", a.normal_damping + a.tangential_damping - b0.normal_damping - b0.tangential_damping},
                                           {"rest_stiffness_J", a.stiffness_change - b0.stiffness_change},
                                           {"rest_projection_J", a.projection - b0.projection},
                                           {"rest_separation_J", a.separation - b0.separation},
                                           {"rest_kinetic_J", e.kinetic() - at_rest.kinetic()},
                                           {"rest_stored_J", e.stored() - at_rest.stored()}});
  }
  if (!(worst_kinetic <= settled.energy_fraction))
    out.violations.push_back("kinetic energy per grain reached " + fmt(worst_kinetic) + " m g d at rest (settled: " +
                             fmt(settled.energy_fraction) + ")");
  if (!(mean_shift <= b.creep_bound && std::abs(sinking) <= b.creep_bound))
    out.violations.push_back("the bed crept: grains moved " + fmt(mean_shift) + " and it sank " + fmt(sinking) +
                             " diameters on average at rest (bound " + fmt(b.creep_bound) + ")");
  const ContactScale contacts{d.pair_law(0, 0).kn, d.pair_law(0, 0).kt, 0.5 * r_min, 0.5 * sphere_mass(soil.density, r_min), r_min};
  finish(out, world, contacts, watch.most_springs, /*conservative=*/true);
  return out;
}

Outcome cohesive_pour(const CohesivePour& c) {
  Outcome out;
  out.name = "pour with cohesion x" + fmt(c.kc_factor);
  dem::SceneDesc d = fixtures::poured_block(c.seed, c.layers);
  dem::ContactLaw law = paper_soil_law();
  law.kc *= c.kc_factor;
  d.set_pair_law(0, 0, law);
  d.numerics.energy_ledger = true;
  double r_min = 1.0;
  for (const auto& s : d.spheres) r_min = std::min(r_min, s.radius);
  dem::World world(d, 1);
  Watch watch{out};
  for (std::int64_t s = 0; s < c.steps && watch.step(world);) ++s;
  const dem::EnergyReport e = *world.energy();
  out.figures = {{"cohesive_J", e.cohesive}, {"contacts_per_grain", 2.0 * world.last_contacts().contacts / world.scene().sphere_count}};
  const ContactScale contacts{law.kn, law.kt, 0.5 * r_min, 0.5 * sphere_mass(d.materials[0].density, r_min), r_min};
  finish(out, world, contacts, watch.most_springs, /*conservative=*/true);
  return out;
}

Outcome pushed_bar(const PushedBar& push) {
  Outcome out;
  out.refusal_allowed = dem::Check::kDashpotOvershoot;
  out.name = "1 kg bar pushed at " + fmt(push.force) + " N into 3 mm grains, restitution " + fmt(push.restitution) +
             ", dt " + fmt(push.dt) + " s, dashpot guard " +
             (std::isinf(push.max_dashpot_rate) ? std::string("off") : "at " + fmt(push.max_dashpot_rate));
  dem::ContactLaw law = paper_soil_law();
  law.damping = dem::DampingModel::kRestitution;
  law.restitution = push.restitution;
  dem::SceneDesc d = paper_scene(law, push.dt);
  d.gravity = Vec3(0, 0, -9.81);
  d.numerics.max_dashpot_rate = push.max_dashpot_rate;
  const double r_floor = 0.003, r = 0.00295, lift = std::sqrt(18.0) * 1e-3;  // a grain's rise into a square hollow
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j)
      d.spheres.push_back({Vec3(0.003 + 0.006 * i, 0.003 + 0.006 * j, 0.003), Vec3::Zero(), Vec3::Zero(), r_floor, 0, true});
  for (int layer = 1; layer <= 2; ++layer)
    for (int i = 0; i < 12 - layer; ++i)
      for (int j = 0; j < 4 - layer; ++j)
        d.spheres.push_back({Vec3(0.003 * (1 + layer) + 0.006 * i, 0.003 * (1 + layer) + 0.006 * j, 0.003 + layer * lift),
                             Vec3::Zero(), Vec3::Zero(), r, 0, false});
  dem::BodyDesc bar;
  bar.name = "bar";
  for (int k = 0; k < 3; ++k) {
    bar.member_positions.push_back(Vec3(0.014 + 0.004 * k, 0.012, 0.020));
    bar.member_radii.push_back(0.004);
  }
  bar.center_of_mass = Vec3(0.018, 0.012, 0.020);
  bar.mass = 1.0;
  bar.inertia = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
  bar.gravity = false;
  bar.locks.translation = {true, true, false};
  bar.locks.rotation = {true, true, true};
  d.bodies.push_back(bar);
  dem::World world(d, 1);
  Watch watch{out};
  const auto settle = static_cast<std::int64_t>(0.3 / push.dt), pushed = static_cast<std::int64_t>(0.016 / push.dt);
  bool ok = true;
  std::vector<double> load;
  double worst_rate = 0.0;
  const auto step = [&] {
    const bool stepped = watch.step(world);
    worst_rate = std::max(worst_rate, dem::worst_dashpot_rate(world.scene(), world.state(), world.neighbors(), load).rate);
    return stepped;
  };
  for (std::int64_t s = 0; s < settle && ok; ++s) ok = step();
  const double force = push.force;
  world.set_controller([force](const dem::Scene&, dem::State& st) { st.bodies[0].external_force = Vec3(0, 0, -force); });
  for (std::int64_t s = 0; s < pushed && ok; ++s) ok = step();
  const dem::EnergyReport e = *world.energy();
  out.figures = {{"damping_normal_J", e.account.normal_damping}, {"damping_tangential_J", e.account.tangential_damping},
                 {"work_bodies_J", e.account.body_work}, {"worst_dashpot_rate", worst_rate}};
  const ContactScale contacts{law.kn, law.kt, 0.5 * r, 0.5 * sphere_mass(d.materials[0].density, r), r};
  finish(out, world, contacts, watch.most_springs, /*conservative=*/false);
  if (e.account.tangential_damping < 0.0 || e.account.normal_damping < 0.0) out.violations.push_back("a dashpot put energy in");
  return out;
}

namespace {

// A case of two wheel runs that must agree: both ran, and the guards' figures of the first.
void two_runs(Outcome& out, const terra::WheelTestResult& first, const terra::WheelTestResult& second, double dt) {
  out.ran = first.status.ok() && second.status.ok();
  if (!out.ran) out.failure = first.status.message + second.status.message;
  out.steps = static_cast<std::int64_t>(std::llround(first.simulated_time / dt));
  out.worst_overlap = first.worst_overlap_ratio;
  out.overlap_guard = dem::Numerics{}.max_overlap_fraction;  // the wheel scene's guard
}

bool same_lines(const dem::EnergyReport& a, const dem::EnergyReport& b) {
  const auto x = a.lines(), y = b.lines();
  return std::equal(x.begin(), x.end(), y.begin(), y.end());
}

}  // namespace

Outcome checkpoint_mid_impact(const terra::SoilBed& bed, const terra::WheelSpec& wheel, terra::WheelTestParams p,
                              int threads, const std::filesystem::path& dir) {
  Outcome out;
  out.name = "checkpoint in the middle of the wheel's impact, resumed";
  p.energy_ledger = true;
  const terra::WheelTestResult straight = terra::run_wheel_test(bed, wheel, p, threads);
  // the wheel falls drop_gap: it is in the middle of its impact a little after
  const double impact = std::sqrt(2.0 * p.drop_gap / 9.81) + 0.01;
  terra::WheelTestOutputs stop;
  stop.checkpoint = dir / "mid_impact.h5";
  stop.checkpoint_fingerprint = "mid-impact";
  std::filesystem::remove(*stop.checkpoint);
  double sim_time = 0.0;
  stop.progress = [&sim_time](double t, double) { sim_time = t; };
  stop.stop_requested = [&sim_time, impact] { return sim_time >= impact; };
  const terra::WheelTestResult first = terra::run_wheel_test(bed, wheel, p, threads, stop);
  terra::WheelTestOutputs resume = stop;
  resume.stop_requested = {};
  const terra::WheelTestResult resumed = terra::run_wheel_test(bed, wheel, p, threads, resume);
  two_runs(out, straight, resumed, p.dt);
  out.figures = {{"stopped_at_s", first.simulated_time}, {"resumed_from_step", static_cast<double>(resumed.resumed_from_step)}};
  if (!first.interrupted || resumed.resumed_from_step == 0) out.violations.push_back("the run was not stopped and resumed");
  if (resumed.state_hash != straight.state_hash) out.violations.push_back("the resumed run ends in another state");
  if (!same_lines(*resumed.energy, *straight.energy)) out.violations.push_back("the resumed ledger differs");
  if (resumed.stats.at("torque").mean != straight.stats.at("torque").mean ||
      resumed.stats.at("sinkage").mean != straight.stats.at("sinkage").mean)
    out.violations.push_back("the resumed statistics differ");
  out.tolerance = out.worst_residual = 0.0;
  out.judge();
  return out;
}

Outcome output_invariance(const terra::SoilBed& bed, const terra::WheelSpec& wheel, terra::WheelTestParams p,
                          int threads, const std::filesystem::path& dir) {
  terra::WheelTestOutputs all;  // every output there is, the ledger's series columns included
  all.series = dir / "outputs_series.h5";
  all.snapshot_dir = dir / "outputs_snapshots";
  std::filesystem::remove_all(*all.snapshot_dir);
  all.snapshot_interval = 0.05;
  p.energy_ledger = true;
  const terra::WheelTestResult loud = terra::run_wheel_test(bed, wheel, p, threads, all);
  p.energy_ledger = false;
  const terra::WheelTestResult quiet = terra::run_wheel_test(bed, wheel, p, threads);
  Outcome out;
  out.name = "every output on (series, snapshots, ledger) vs off";
  two_runs(out, quiet, loud, p.dt);
  if (loud.state_hash != quiet.state_hash) out.violations.push_back("outputs changed the trajectory");
  if (!loud.energy || quiet.energy) out.violations.push_back("the ledger was not on only where asked");
  out.figures = {{"state_hash_equal", loud.state_hash == quiet.state_hash ? 1.0 : 0.0}};
  out.judge();
  return out;
}

std::string markdown_header() {
  return "| case | result | steps | worst overlap / guard | worst residual / tolerance (J) | energy gained (J) | figures |\n"
         "|---|---|---|---|---|---|---|\n";
}

std::string markdown_row(const Outcome& o) {
  std::ostringstream os;
  os << "| " << o.name << " | " << (!o.passed() ? "**FAIL**: " : o.refused() ? "refused: " + o.failure : "pass");
  for (const std::string& v : o.violations) os << v << "; ";
  os << " | " << o.steps << " | " << fmt(o.worst_overlap) << " / " << fmt(o.overlap_guard) << " | "
     << fmt(o.worst_residual) << " / " << fmt(o.tolerance) << " | " << (o.conservative ? fmt(o.energy_gain) : "open")
     << " | ";
  for (const auto& [key, value] : o.figures) os << key << " " << fmt(value) << "; ";
  os << " |\n";
  return os.str();
}

}  // namespace stability
