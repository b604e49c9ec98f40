#include "dem/material.hpp"

#include <cmath>
#include <stdexcept>

#include "dem/types.hpp"

namespace dem {

double normal_stiffness(const Material& m) {
  return 4.0 * m.shear_modulus / (3.0 * (1.0 - m.poisson_ratio));
}

double tangential_stiffness(const Material& m) {
  return 4.0 * m.shear_modulus / (2.0 - m.poisson_ratio);
}

double rayleigh_time(const Material& m, double radius) {
  return kPi * radius * std::sqrt(m.density / m.shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double restitution_from_damping(double c) {
  // Integrate the scaled impact with RK4 from first touch (s = 0, s' = 1) until
  // the overlap closes again; the exit speed is the restitution. The force is
  // not clipped at zero, matching the engine's normal law.
  struct S { double s, v; };
  auto accel = [c](const S& y) {
    const double s = std::max(y.s, 0.0);
    return -c * std::pow(s, 0.25) * y.v - s * std::sqrt(s);
  };
  const double h = 2e-4;  // the undamped contact lasts ~3.2 time units
  S y{0.0, 1.0};
  for (int i = 0; i < 200000; ++i) {
    const S k1{y.v, accel(y)};
    const S y2{y.s + 0.5 * h * k1.s, y.v + 0.5 * h * k1.v};
    const S k2{y2.v, accel(y2)};
    const S y3{y.s + 0.5 * h * k2.s, y.v + 0.5 * h * k2.v};
    const S k3{y3.v, accel(y3)};
    const S y4{y.s + h * k3.s, y.v + h * k3.v};
    const S k4{y4.v, accel(y4)};
    const S next{y.s + h / 6 * (k1.s + 2 * k2.s + 2 * k3.s + k4.s),
                 y.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
    if (i > 0 && next.s <= 0.0) {
      // interpolate the crossing linearly within the last step
      const double frac = y.s / (y.s - next.s);
      return -(y.v + frac * (next.v - y.v));
    }
    if (next.v <= 0.0 && next.s <= 0.0) return 0.0;
    y = next;
  }
  return 0.0;  // so much damping that the spheres never separate
}

double restitution_damping_coefficient(double e) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("coefficient of restitution must be in (0, 1], got " +
                                std::to_string(e));
  if (e == 1.0) return 0.0;
  // restitution falls monotonically with c: bisect
  double lo = 0.0, hi = 1.0;
  while (restitution_from_damping(hi) > e) hi *= 2.0;
  for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitution_from_damping(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace dem
