#pragma once
// A block of paper-material soil dropped onto a floor in the paper's 25 mm x 25 mm
// periodic prism (PAPER.md §3), 9 spheres per layer.
#include "terra/lattice_pour.hpp"

namespace fixtures {

inline dem::SceneDesc poured_block(unsigned seed, int layers, double dt = 3e-5) {
  terra::LatticePourParams p;
  p.particles = 9 * layers;
  p.seed = seed;
  p.dt = dt;
  return terra::lattice_pour(p);
}

}  // namespace fixtures
