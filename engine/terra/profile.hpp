#pragma once
// The terrain surface the bed is carved to (PAPER.md §3 step 4, §6):
// z = A sin(omega_p x + phi), omega_p in rad/m (PAPER.md §6 reading), flat when A = 0.
#include <cmath>

namespace terra {

struct TerrainProfile {
  double amplitude = 0.0;   // A, m
  double wavenumber = 0.0;  // omega_p, rad/m
  double phase = 0.0;       // phi, rad

  bool flat() const { return amplitude == 0.0; }
  double height(double x) const { return flat() ? 0.0 : amplitude * std::sin(wavenumber * x + phase); }
  // one period along x, m (infinite when flat)
  double period() const { return flat() || wavenumber == 0.0 ? INFINITY : 2.0 * M_PI / wavenumber; }
};

}  // namespace terra
