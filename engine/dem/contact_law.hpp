#pragma once
// The contact law as small stateless kernels, one per sub-model, exactly as the
// paper's engine (LIGGGHTS 3.8 `hertz/stiffness tangential history cohesion sjkr
// rolling_friction cdt`) evaluates them: PAPER.md §1 eqs. 1-6 and §1b.
// Conventions: n points from j to i, d > 0 is the overlap, forces are on i.
#include <cmath>

#include "dem/types.hpp"

namespace dem::law {

// The kernels run millions of times a step; they must inline into the contact loop.
#define DEM_KERNEL [[gnu::always_inline]] inline

// Per-contact geometry and the sqrt(R* d) factor every sub-model scales with.
struct Geometry {
  Vec3 n;        // unit normal, from j to i
  double d;      // overlap
  double r_eff;  // R* = Ri Rj / (Ri + Rj) (Ri for a plane)
  double p;      // sqrt(R* d)
};

// eq. 1: scalar normal force along n, F_n = kn p d - gamma_n v_n (not clipped at zero).
DEM_KERNEL double hertz_normal(double kn_p, double gamma_n, double d, double v_n) {
  return kn_p * d - gamma_n * v_n;
}

// eqs. 3-4: tangential spring on the accumulated displacement `shear`, kept in
// the tangent plane, with the Coulomb limit. When `advance` is set the history is
// advanced by v_t dt, projected, and truncated to the limit when sliding; the
// set-up evaluation before the first step leaves it alone (as LIGGGHTS does).
// Returns the tangential force on i.
DEM_KERNEL Vec3 tangential_history(Vec3& shear, const Vec3& v_t, const Vec3& n, double kt_p,
                               double gamma_t, double mu_c, double f_normal, double dt,
                               bool advance) {
  Vec3 s = shear;
  if (advance) {
    s += v_t * dt;
    s -= n * s.dot(n);  // keep the history in the current tangent plane
  }
  Vec3 f_t = -kt_p * s;
  const double f_limit = mu_c * std::abs(f_normal);
  const double f_t_sq = f_t.squaredNorm();
  if (f_t_sq > f_limit * f_limit) {
    // sliding: cap at mu_c |F_n|, no damping, and shrink the spring to match
    f_t *= f_limit / std::sqrt(f_t_sq);
    s = -f_t / kt_p;
  } else {
    f_t -= gamma_t * v_t;
  }
  if (advance) shear = s;
  return f_t;
}

// eq. 5: area of the circle where two spheres of radii ri, rj at centre distance r
// intersect (the lens circle): A = -(pi/4)(r-ri-rj)(r+ri-rj)(r-ri+rj)(r+ri+rj)/r^2.
DEM_KERNEL double sjkr_contact_area(double r, double ri, double rj) {
  return -0.25 * kPi * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r);
}

// eq. 5 against a plane at centre-to-wall distance h: A = pi (R^2 - h^2).
DEM_KERNEL double sjkr_wall_contact_area(double radius, double h) {
  return kPi * (radius * radius - h * h);
}

// eq. 6 (cdt): rolling torque on i, T = -mu_r (kn p d) R* w_rel/|w_rel| with
// its component along n removed (no torsion). Elastic normal force only.
DEM_KERNEL Vec3 cdt_rolling_torque(const Vec3& w_rel, const Vec3& n, double mu_r,
                               double f_elastic, double r_eff) {
  const double w_mag = w_rel.norm();
  if (w_mag <= 0.0) return Vec3::Zero();
  Vec3 torque = w_rel * (mu_r * f_elastic * r_eff / w_mag);
  torque -= n * torque.dot(n);
  return -torque;
}

}  // namespace dem::law
