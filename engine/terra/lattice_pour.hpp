#pragma once
// The start of a pour (PAPER.md §3 step 1): spheres with random diameters on a
// jittered lattice above a floor, in a box periodic along x and y, ready to fall.
#include <cstdint>

#include "dem/scene_desc.hpp"
#include "terra/paper_material.hpp"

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
  dem::Material material = paper_soil();
  dem::ContactLaw law = paper_soil_soil_law();  // also between the spheres and the floor
};

// An empty block scene: one soil material (grains and floor), periodic x and y,
// Earth gravity, a plane floor at floor_z. The pour and each bed stage start here.
dem::SceneDesc periodic_soil_box(const dem::Material& material, const dem::ContactLaw& law, double dt,
                                 double floor_z = 0.0);

// A scene with the given soil material (one material: soil and floor), a plane floor,
// gravity and periodic x, y.
dem::SceneDesc lattice_pour(const LatticePourParams& p);

}  // namespace terra
