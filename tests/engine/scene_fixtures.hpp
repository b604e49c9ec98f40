#pragma once
// Small scenes the engine tests share: the paper's soil material and a few
// particles in a box, so each test states only what it changes.
#include <cmath>

#include "dem/scene_desc.hpp"

namespace fixtures {

// Table 2 soil (G = 0.024 GPa, nu = 0.3, 2300 kg/m^3) with a chosen contact law.
inline dem::SceneDesc soil_scene(const dem::ContactLaw& law, double dt = 1e-6) {
  dem::SceneDesc d;
  dem::Material soil{"soil", 2300.0, 0.024e9, 0.3};
  d.add_material(soil);
  d.set_pair_law(0, 0, law);
  d.domain = {dem::Vec3(-0.1, -0.1, -0.1), dem::Vec3(0.1, 0.1, 0.1)};
  d.gravity = dem::Vec3::Zero();
  d.numerics.dt = dt;
  return d;
}

// Elastic-only law: Hertz with the paper's stiffnesses, no damping, no friction
// effects beyond mu_c, no cohesion, no rolling.
inline dem::ContactLaw elastic_law(double mu_c = 0.0) {
  dem::ContactLaw law;
  law.cn = law.ct = 0.0;
  law.mu_c = mu_c;
  law.mu_r = 0.0;
  law.kc = 0.0;
  return law;
}

// A rigid row of `members` spheres along x from `first`, `spacing` apart; its centre
// of mass in the middle, `inertia` the diagonal about it.
inline dem::BodyDesc clump_row(int members, const dem::Vec3& first, double spacing, double radius,
                               double mass, const dem::Vec3& inertia) {
  dem::BodyDesc clump;
  clump.name = "clump";
  for (int k = 0; k < members; ++k) {
    clump.member_positions.push_back(first + dem::Vec3(spacing * k, 0, 0));
    clump.member_radii.push_back(radius);
  }
  clump.center_of_mass = first + dem::Vec3(0.5 * spacing * (members - 1), 0, 0);
  clump.mass = mass;
  clump.inertia = inertia.asDiagonal();
  return clump;
}

inline double sphere_mass(double density, double radius) {
  return density * 4.0 / 3.0 * M_PI * radius * radius * radius;
}

}  // namespace fixtures
