#include "terra/lattice_pour.hpp"

#include <cmath>
#include <random>


namespace terra {

dem::SceneDesc periodic_soil_box(const dem::Material& material, const dem::ContactLaw& law, double dt,
                                 double floor_z) {
  dem::SceneDesc d;
  d.add_material(material);
  d.set_pair_law(0, 0, law);
  d.periodic = {true, true, false};
  d.numerics.dt = dt;
  d.gravity = dem::Vec3(0, 0, -9.81);
  d.walls.push_back({"floor", dem::Vec3(0, 0, floor_z), dem::Vec3::UnitZ(), 0, dem::Vec3::Zero(), std::nullopt});
  return d;
}

dem::SceneDesc lattice_pour(const LatticePourParams& p) {
  dem::SceneDesc d = periodic_soil_box(p.material, p.law, p.dt, p.floor_z);
  // sites at least one largest diameter apart (plus jitter room): no overlap at start
  const double min_pitch = p.max_diameter * (1.0 + 2.0 * p.jitter);
  const int nx = std::max(1, static_cast<int>(std::floor(p.side_x / min_pitch)));
  const int ny = std::max(1, static_cast<int>(std::floor(p.side_y / min_pitch)));
  const double px = p.side_x / nx, py = p.side_y / ny, pz = min_pitch;
  const int layers = (p.particles + nx * ny - 1) / (nx * ny);
  d.domain = {dem::Vec3(0, 0, p.floor_z - p.max_diameter),
              dem::Vec3(p.side_x, p.side_y, p.floor_z + (layers + 2) * pz + 0.1)};
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> diameter(p.min_diameter, p.max_diameter), unit(-1.0, 1.0);
  for (int k = 0; k < p.particles; ++k) {
    const int layer = k / (nx * ny), cell = k % (nx * ny);
    // one draw per statement: argument evaluation order is unspecified
    const double jx = unit(rng), jy = unit(rng), vx = unit(rng), vy = unit(rng);
    const double radius = 0.5 * diameter(rng);
    const dem::Vec3 x(px * (0.5 + cell % nx + p.jitter * jx), py * (0.5 + cell / nx + p.jitter * jy),
                      p.floor_z + pz * (0.5 + layer));
    const dem::Vec3 v(p.initial_speed * vx, p.initial_speed * vy, 0.0);
    d.spheres.push_back({x, v, dem::Vec3::Zero(), radius, 0, false});
  }
  return d;
}

}  // namespace terra
