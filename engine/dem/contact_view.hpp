#pragma once
// What the scalar contact evaluator reads of one particle, straight from the scene and the
// state (forces.cpp's contact loops, the energy ledger's passes).
#include "dem/contact_law.hpp"
#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

using Lanes = law::ScalarLanes;

DEM_KERNEL law::V3<double> lanes(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Raw pointers into the scene and state for the contact loops: the compiler can keep
// them in registers (through std::vector it reloads them after every store).
struct ContactView {
  const Vec3* __restrict position;
  const Vec3* __restrict velocity;
  const Vec3* __restrict spin;
  const double* __restrict radius;
  const double* __restrict guard_radius;
  const int* __restrict material;
  const double* __restrict inv_mass;
  const PairCoefficients* __restrict pairs;
  const Vec3* __restrict image_shift;
  int material_count;
  double dt;

  ContactView(const Scene& sc, const State& st, const PeriodicWrap& w)
      : position(st.position.data()), velocity(st.velocity.data()), spin(st.spin.data()),
        radius(sc.radius.data()), guard_radius(sc.guard_radius.data()), material(sc.material.data()),
        inv_mass(st.contact_inv_mass.data()), pairs(sc.pairs.data()), image_shift(w.image_shift.data()),
        material_count(sc.material_count), dt(sc.numerics.dt) {}

  DEM_KERNEL law::Side<Lanes> side(int p) const {
    return {lanes(position[p]), lanes(velocity[p]), lanes(spin[p]), radius[p], inv_mass[p], guard_radius[p]};
  }
  // what the touching test needs (law::pair_geometry): position, radius, 1/m
  DEM_KERNEL law::Side<Lanes> contact_side(int p) const {
    law::Side<Lanes> s;
    s.x = lanes(position[p]);
    s.radius = radius[p];
    s.inv_mass = inv_mass[p];
    return s;
  }
  DEM_KERNEL int coefficient_index(int mi, int mj) const { return mi * material_count + mj; }
  DEM_KERNEL law::Coefficients<Lanes> coefficients(int mi, int mj) const {
    const PairCoefficients& c = pairs[coefficient_index(mi, mj)];
    return {c.kn, c.kt, c.damp_n, c.damp_t, c.mu_c, c.mu_r, c.kc};
  }
};

}  // namespace dem
