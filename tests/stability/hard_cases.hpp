#pragma once
// The hard cases of issue #16: the scenes where DEM codes are known to go wrong, each run
// with the energy ledger on (dem/energy_ledger.hpp) and judged by the same checks:
//   - every step passes the engine's guards (no NaN or infinity, nothing left the domain);
//   - the worst overlap stays below the case's guard;
//   - the ledger closes: |residual| <= tolerance at every step (or sample) watched;
//   - where the case is conservative (no work in), no energy is gained:
//     E_end - E_0 - W_in <= tolerance.
// The tolerance follows from velocity Verlet's order (tests/engine/test_energy_ledger.cpp):
//   tolerance = 2 (w_max dt)^2 / 4 * E,
// w_max the fastest contact mode seen, w_max^2 = max(3/2 kn, 7/2 kt) sqrt(R* d_max) / m*
// (the normal Hertz spring at its stiffest, and the tangential spring, whose mass is
// m*/(1 + m* R^2/I) = 2/7 m* for solid spheres), d_max the worst overlap of the run, and
// E the energy that went through the contacts: the most their springs held at once plus
// every joule put in (walls, bodies' inputs, gravity) or dissipated, since each joule a
// contact passes on (a sliding one dissipates far more than its springs ever hold) carries
// the quadrature's error at the contact's own rate.
//
// The Catch2 tests (label `stability`) run them at small size; stability_suite runs the
// same cases at the sizes of studies/stability.yaml and writes results/stability.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "terra/soil_bed.hpp"
#include "terra/wheel_test.hpp"

namespace stability {

struct Outcome {
  std::string name;
  bool ran = false;         // every step passed the engine's guards
  std::string failure;      // the failed guard's message, or what else went wrong
  dem::Check stopped_by = dem::Check::kNone;  // the guard that stopped it
  // a case that asks too much of the engine: a stop by this guard is its right answer
  // (the engine said so), provided the checks held until then
  dem::Check refusal_allowed = dem::Check::kNone;
  std::int64_t steps = 0;
  double worst_overlap = 0.0, overlap_guard = 0.0;  // overlap / radius, and the case's bound
  double worst_residual = 0.0, tolerance = 0.0;      // |ledger residual| (J) and its bound
  double scale = 0.0;             // the energy the tolerance is a fraction of, J
  bool conservative = false;      // no work in: energy must not grow
  double energy_gain = 0.0;       // E_end - E_0 - W_in, J (meaningful when conservative)
  std::vector<std::pair<std::string, double>> figures;  // the case's own measurements
  std::vector<std::string> violations;                  // checks that failed, said plainly
  double cpu_seconds = 0.0;

  bool refused() const { return !ran && stopped_by != dem::Check::kNone && stopped_by == refusal_allowed; }
  bool passed() const { return (ran || refused()) && violations.empty(); }
  // applies the common checks to the fields above (call once they are filled)
  void judge();
};

// What the tolerance needs of the scene's contacts.
struct ContactScale {
  double kn = 0.0, kt = 0.0;  // Hertz coefficients of the stiffest law that meets
  double r_eff = 0.0;         // R* of the stiffest contact (smallest grain against a wall or equal grain)
  double m_eff = 0.0;         // m* likewise
  double radius = 0.0;        // what the guard's overlap ratio is relative to
};
double verlet_tolerance(const ContactScale& c, double dt, double worst_overlap, double energy);

// 1. A grain thrown at `angle` degrees from the normal onto a plane wall, a frozen
// grain or a clump member (a heavy free clump), the paper's soil law with mu_c = mu, no
// rolling resistance, with or without the paper's cohesion (kc 5 kPa) (LAMMPS #5007).
enum class Target { kPlane, kFrozenSphere, kClumpMember };
const char* target_name(Target t);
std::optional<Target> target_from_key(const std::string& key);  // "plane", "frozen_grain", "clump_member"
struct Impact {
  Target target = Target::kPlane;
  double angle = 80.0;  // degrees from the normal
  double mu = 0.5;
  bool cohesion = false;
  double radius = 2e-3;  // the paper's smallest grain
  double speed = 0.5;    // m/s
  double dt = 3e-5;      // the paper's step
};
Outcome grazing_impact(const Impact& impact);

// 2. A wheel case on a carved bed (a drop, a slip, a skid, a profile, a heavy wheel
// digging in): the run of terra::run_wheel_test with the ledger on, its series (written
// to `series`, read back) watched at every sample. The controllers and the retiring of
// thrown grains make it open: the balance is checked, energy gain is not.
// `refusal_allowed`: the guard whose stop is a right answer (Outcome), none by default.
Outcome wheel_case(const std::string& name, const terra::SoilBed& bed, const terra::WheelSpec& wheel,
                   terra::WheelTestParams params, int threads, const std::filesystem::path& series,
                   dem::Check refusal_allowed = dem::Check::kNone);

// 3. A poured block at `fraction` of the allowed Rayleigh step with the paper's near-zero
// damping, settled as the soil-bed procedure settles (terra/settle.hpp: at the plateau of
// rattling caged grains), then `steps` steps at rest: the kinetic energy stays bounded
// (at that plateau), the bed does not creep (grains' mean displacement and its mean
// height's fall each within `creep_bound` diameters), the ledger closes.
struct RestingBed {
  int layers = 10;  // 9 grains per layer in the paper's 25 mm prism
  double fraction = 0.95;
  double settle_time = 8.0;  // s at most
  double settle_hold = 2.0;  // s the plateau must hold (a loose pour still slumps now and then)
  std::int64_t steps = 100000;
  double creep_bound = 0.01;
  unsigned seed = 2;
};
Outcome resting_bed(const RestingBed& bed);

// 4. The paper's soil with cohesion times `kc_factor`, poured and settled: grains clump
// and bridge, nothing blows up, the ledger closes.
struct CohesivePour {
  int layers = 10;
  double kc_factor = 10.0;
  std::int64_t steps = 20000;
  unsigned seed = 3;
};
Outcome cohesive_pour(const CohesivePour& pour);

// 5. A checkpoint taken in the middle of an impact (the wheel dropped on the bed, at
// `at` of its fall's first contact ... rest), written to a file and resumed in a new
// process's World: the end state and ledger are the same to the bit.
Outcome checkpoint_mid_impact(const terra::SoilBed& bed, const terra::WheelSpec& wheel, terra::WheelTestParams params,
                              int threads, const std::filesystem::path& dir);

// 6. The same run with every output on (series, snapshots, the energy ledger) and off:
// the same state hash (LAMMPS #1631: a diagnostic must not change the trajectory).
Outcome output_invariance(const terra::SoilBed& bed, const terra::WheelSpec& wheel, terra::WheelTestParams params,
                          int threads, const std::filesystem::path& dir);

// 7. A 1 kg bar pushed with `force` newtons into two layers of 3 mm grains on a frozen floor
// (restitution `restitution`, the step `dt`): the grains it pinches against the floor and
// each other. At 0.2 of the Rayleigh step the explicit restitution dashpots are unstable
// there and put energy in unless the dashpot guard (dem/guards.hpp) stops the run: it
// passes by running through with every dashpot dissipating, or by that guard's refusal
// before any dashpot put energy in (results/stability.md).
struct PushedBar {
  double force = 30.0, restitution = 0.3, dt = 2e-5;
  double max_dashpot_rate = 2.0;  // the guard's bound (Numerics::max_dashpot_rate)
};
Outcome pushed_bar(const PushedBar& push);

// The paper's Table 2 soil law with near-zero damping (cn = ct = 0.3).
dem::ContactLaw paper_soil_law();

// One line per outcome, Markdown (results/stability.md).
std::string markdown_header();
std::string markdown_row(const Outcome& o);

}  // namespace stability
