#pragma once
// Materials and the contact law between two of them (PAPER.md §1, Tables 1-2).
#include <string>
#include <vector>

namespace dem {

// Bulk properties of a particle's material.
struct Material {
  std::string name;
  double density = 2300.0;        // kg/m^3
  double shear_modulus = 0.024e9; // G, Pa
  double poisson_ratio = 0.3;     // nu
};

// How the normal and tangential dashpots are set.
enum class DampingModel {
  // gamma_n = cn m* sqrt(R* d), gamma_t = ct m* sqrt(R* d): the paper's own form
  // (LIGGGHTS hertz/stiffness), PAPER.md §1b.
  kStiffnessCoefficients,
  // gamma = c(e) sqrt(m* k sqrt(R* d)): c solved so that a head-on Hertz impact
  // rebounds with exactly the coefficient of restitution e.
  kRestitution,
};

// Coefficients of the contact between two materials (one row of Table 2).
struct ContactLaw {
  double kn = 45.71e6;  // eq. 1 normal stiffness, N/m^2
  double kt = 56.47e6;  // eq. 3 tangential stiffness, N/m^2
  double cn = 0.3;      // eq. 1 normal damping, 1/(m s)
  double ct = 0.3;      // eq. 3 tangential damping, 1/(m s)
  double mu_c = 0.75;   // eq. 4 Coulomb friction coefficient
  double mu_r = 0.9;    // eq. 6 rolling friction coefficient
  double kc = 5000.0;   // eq. 5 cohesion energy density, Pa
  DampingModel damping = DampingModel::kStiffnessCoefficients;
  double restitution = 1.0;  // used with DampingModel::kRestitution
};

// kn = 4G/(3(1-nu)), kt = 4G/(2-nu) (PAPER.md §1, below eq. 6).
double normal_stiffness(const Material& m);
double tangential_stiffness(const Material& m);

// Rayleigh time T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (PAPER.md §1).
double rayleigh_time(const Material& m, double radius);

// Dimensionless dashpot c for which the undamped-Hertz-plus-dashpot impact
//   s'' + c s^(1/4) s' + s^(3/2) = 0
// rebounds with speed ratio e. Solved numerically once per law, so the
// restitution a study asks for is the one it gets (no empirical fit).
double restitution_damping_coefficient(double e);

// Speed ratio after a head-on impact with dimensionless dashpot c (the inverse).
double restitution_from_damping(double c);

}  // namespace dem
