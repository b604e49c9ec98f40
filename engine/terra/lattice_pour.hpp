#pragma once
// The start of a pour (PAPER.md §3 step 1): spheres with random diameters on a
// jittered lattice above a floor, in a box periodic along x and y, ready to fall.
#include <cstdint>

#include "dem/scene_desc.hpp"

namespace terra {

struct LatticePourParams {
  double side_x = 0.025, side_y = 0.025;       // periodic box, m
  int particles = 100;
  double min_diameter = 4e-3, max_diameter = 8e-3;  // uniform in diameter (PAPER.md §2 reading)
  double floor_z = 0.0;
  double jitter = 0.02;            // of the lattice pitch, so layers do not stack exactly
  double initial_speed = 0.05;     // random horizontal speeds, m/s, to break symmetry
  std::uint64_t seed = 1;
  double dt = 3e-5;
};

// A scene with the paper's soil material, a plane floor, gravity and periodic x, y.
dem::SceneDesc lattice_pour(const LatticePourParams& p);

}  // namespace terra
