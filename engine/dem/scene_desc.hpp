#pragma once
// Plain description structs with defaults: what a user builds, before compiling
// it into a Scene (after MuJoCo's model/data split). No behaviour here.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dem/material.hpp"
#include "dem/types.hpp"

namespace dem {

struct SphereDesc {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
  double radius = 0.0;
  int material = 0;
  bool frozen = false;  // frozen particles never move and act as infinitely heavy walls
};

// Which of a rigid body's six degrees of freedom are held fixed (world axes).
struct DofLocks {
  std::array<bool, 3> translation{false, false, false};
  std::array<bool, 3> rotation{false, false, false};
  bool any_rotation() const { return rotation[0] || rotation[1] || rotation[2]; }
};

// A rigid clump of member spheres that never touch each other.
struct BodyDesc {
  std::string name;
  std::vector<Vec3> member_positions;  // world frame, at the initial pose
  std::vector<double> member_radii;
  int material = 0;
  double mass = 1.0;
  Vec3 center_of_mass = Vec3::Zero();   // world frame
  Mat3 inertia = Mat3::Identity();      // about the centre of mass, world axes at the initial pose
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
  DofLocks locks;
  bool gravity = true;
};

// A pressure servo: moves the wall along its normal so the total normal force
// on it approaches target_pressure * area (for compacting a bed at 5 kPa).
struct PressureServo {
  double target_pressure = 5000.0;  // Pa
  double area = 0.0;                // m^2
  double max_speed = 0.05;          // m/s, cap on the wall's speed
  // wall speed = max_speed * clamp(gain * (target - force)/target, -1, 1), where
  // force is the measured force low-pass filtered over filter_time: grains rattling
  // against the wall would otherwise make the servo hunt at full speed
  double gain = 1.0;
  double filter_time = 2e-3;  // s
};

// An analytic plane; particles on the side `normal` points to are inside.
struct PlaneWallDesc {
  std::string name;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  int material = 0;
  Vec3 velocity = Vec3::Zero();  // a prescribed translation (ignored when servoed)
  std::optional<PressureServo> servo;
};

// Effects a scene may switch off even when its materials call for them (ablations).
struct EffectOverrides {
  bool allow_cohesion = true;
  bool allow_rolling = true;
};

// Sleeping soil (DESIGN.md, issue #6): a free sphere that has stayed in place for a while
// far from every moving body, is held where it is: not integrated, and its pairs with
// other held (sleeping or frozen) spheres are not listed, so it costs almost nothing.
// Towards awake spheres it acts as a frozen sphere of its own mass (it pushes back, its
// velocity is zero). It wakes when the box around a moving body's active members comes
// within wake_distance (then all sleepers within 1.5 wake_distance wake at once), or the
// body's load bulb reaches it (wake_region kLoadBulb), or when an awake sphere faster than
// wake_speed touches it.
// The tangential history of a pair of two held spheres is dropped at the rebuild that
// unlists it and restarts at zero when one wakes: part of what sleeping costs in accuracy.
// Where a moving body keeps soil awake (Sleeping::wake_region).
enum class WakeRegion {
  // the box around the body's active members (those near soil), grown by wake_distance
  kBox,
  // that box, and the pressure bulb under the body's contact patch (the horizontal bounds
  // of the soil's contact points on it): where Boussinesq's elastic half-space puts a
  // vertical stress of at least bulb_stress_fraction of the patch's mean pressure, counted
  // from the patch's lowest contact point (dem/sleep_wake_region.hpp). It follows the
  // load, not the grain size: at the paper's grains, 4 d from the members left asleep soil
  // the wheel's load reached, and sleepers, held in place, stiffened the bed (issue #15)
  kLoadBulb,
};

// A value of 0 takes the default, from the largest free diameter d and gravity g:
struct Sleeping {
  bool enabled = false;  // off: the step loop is exactly the one without this struct
  // 0.01 sqrt(g d) (4 mm/s for d = 16 mm): a grain this slow has a kinetic energy of
  // 5e-5 m g d, the scale below which a bed counts as settled (terra/settle.hpp).
  // Still: within still_speed * still_time of where the still clock started (a mean
  // speed below still_speed, however it jitters: a caged grain rattling in place is
  // still). Not the spin: under eq. 6's rolling torque a grain at rest chatters in spin
  double still_speed = 0.0;  // m/s
  // 2 sqrt(2 d / g) (0.11 s for 16 mm): twice the time gravity takes to move an
  // unsupported grain a diameter, so a still grain is a supported one
  double still_time = 0.0;  // s
  // 4 d from a moving body's active members: the grains a wheel pushes within a few
  // checks, and the layers its load reaches, are always awake. At 2 d the benchmark's
  // torque came out 0.17 N m (9 %, 0.8 SE) below sleeping off, at 4 d 0.01 N m, for 28 %
  // more time (results/sleeping_soil.md). The load spreads over the contact's width, not
  // a number of grains: at much smaller grains this distance may need setting
  double wake_distance = 0.0;  // m
  // 5 still_speed: well above the sleeping threshold, so grains jostling at rest wake no
  // one (at 2 still_speed the benchmark bed woke about as often as it slept)
  double wake_speed = 0.0;  // m/s
  // R / (1 m/s) (8 ms for 16 mm): a grain thrown at 1 m/s moves a radius between
  // decisions. A wake rebuilds the lists, O(N): at a quarter of this the benchmark's
  // 0.75 m bed rebuilt at almost every check and cost more asleep than awake
  double check_interval = 0.0;  // s between sleep/wake decisions (rounded to whole steps)
  // The scene starts from settled soil (a bed from the soil-bed procedure): every free
  // sphere slower than still_speed counts as still for still_time already, so those away
  // from moving bodies sleep at the first check instead of after still_time awake (on the
  // 2.5 m benchmark bed those first 0.11 s cost a fifth of the run)
  bool settled_start = false;
  WakeRegion wake_region = WakeRegion::kBox;
  // kLoadBulb: 0.1, the classical pressure bulb of foundation engineering (the isobar of
  // a tenth of the contact pressure bounds the soil a footing compresses). Below a 70 x
  // 160 mm patch (the MER wheel at the paper's sinkage) it lies 0.22 m deep: the whole
  // 0.15 m bed under the wheel. Must be in (0, 1)
  double bulb_stress_fraction = 0.0;
};

// Which implementation of the one contact evaluator runs the sphere and member pairs
// (dem/contact_law-inl.hpp). Both give the same bits; the scalar one is the reference.
enum class ContactKernel {
  kVector,  // several contacts per instruction, on the CPU's best SIMD target (contact_batch.cpp)
  kScalar,  // one contact at a time
};

struct Numerics {
  double dt = 3e-5;                     // s
  double skin = 0.0;                    // Verlet skin, m; 0 = half the largest free radius
  double max_rayleigh_fraction = 0.5;   // refuse dt above this fraction of T_R
  double max_overlap_fraction = 0.5;    // guard: overlap / smaller radius
  // guard, restitution damping only: dt times the rate at which a contact's tangential
  // dashpots damp it (dem/guards.hpp, DashpotRate); above 2 the explicit dashpot is unstable
  double max_dashpot_rate = 2.0;
  int check_every = 1;                  // run the stability guards every n steps
  // A free sphere that leaves the domain stops the run (the default: it usually means
  // a blow-up), or, when set, is retired: frozen where it is, like a frozen sphere (free
  // spheres may still land on it; with frozen or retired ones it exerts nothing).
  // Wheel scenes set it, since a grain thrown over the bed's edge falls out for good.
  bool retire_escaped = false;
  Sleeping sleeping;
  ContactKernel contact_kernel = ContactKernel::kVector;  // not physics: results are the same
  // The energy ledger (dem/energy_ledger.hpp, World::energy): kinetic, gravitational and
  // stored energy, the work of walls and bodies' inputs, what damping, sliding and rolling
  // dissipate. Not physics either: the trajectory is the same to the bit with it on; off
  // (the default), it costs nothing.
  bool energy_ledger = false;
};

struct SceneDesc {
  std::vector<Material> materials;
  // pair_laws[a * materials.size() + b]: the law between materials a and b
  // (symmetric; set with set_pair_law).
  std::vector<ContactLaw> pair_laws;
  std::vector<SphereDesc> spheres;
  std::vector<BodyDesc> bodies;
  std::vector<PlaneWallDesc> walls;
  Box domain;                                      // particles must stay inside (except periodic axes wrap)
  std::array<bool, 3> periodic{false, false, false};
  Vec3 gravity{0.0, 0.0, -9.81};
  Numerics numerics;
  EffectOverrides effects;

  int add_material(const Material& m);
  void set_pair_law(int a, int b, const ContactLaw& law);
  const ContactLaw& pair_law(int a, int b) const;
};

}  // namespace dem
