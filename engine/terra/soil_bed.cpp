#include "terra/soil_bed.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dem/world.hpp"
#include "terra/lattice_pour.hpp"
#include "terra/paper_material.hpp"

namespace terra {

BlockParams::BlockParams() : material(paper_soil()), law(paper_soil_soil_law()) {
  compress_settle.max_time = 2.0;
  relax_settle.max_time = 1.0;
}

namespace {

// Mean sphere volume for diameters uniform in [a, b]: (pi/6) E[d^3].
double mean_sphere_volume(double a, double b) {
  const double mean_d3 = a == b ? a * a * a : (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
  return M_PI / 6.0 * mean_d3;
}

double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// The spheres of a world, back as descriptions (for the next stage's scene).
std::vector<dem::SphereDesc> spheres_of(const dem::World& world) {
  const dem::Scene& sc = world.scene();
  const dem::State& st = world.state();
  std::vector<dem::SphereDesc> out(sc.sphere_count);
  for (int i = 0; i < sc.sphere_count; ++i)
    out[i] = {st.position[i], st.velocity[i], st.spin[i], sc.radius[i], sc.material[i], dem::held(st.motion[i])};
  return out;
}

// The block scene for one stage: same material, floor, periodic x, y; a lid if asked.
dem::SceneDesc stage_scene(const BlockParams& p, std::vector<dem::SphereDesc> spheres, double lid_z) {
  dem::SceneDesc d = periodic_soil_box(p.material, p.law, p.dt);
  double top = 0.0;
  for (const auto& s : spheres) top = std::max(top, s.position.z() + s.radius);
  d.domain = {dem::Vec3(0, 0, -p.max_diameter), dem::Vec3(p.side, p.side, top + 0.5)};
  if (lid_z > 0) {
    dem::PlaneWallDesc lid;
    lid.name = "lid";
    lid.point = dem::Vec3(0, 0, lid_z);
    lid.normal = -dem::Vec3::UnitZ();
    lid.servo = dem::PressureServo{p.compaction_pressure, p.side * p.side, p.lid_speed, 1.0, 2e-3};
    d.walls.push_back(lid);
  }
  d.spheres = std::move(spheres);
  return d;
}

void check_stage(const SettleReport& r, const std::string& stage) {
  if (!r.status.ok()) throw std::runtime_error("soil block, " + stage + ": " + r.status.message);
}

}  // namespace

double required_block_height(const BedParams& bed, double max_diameter) {
  return bed.depth + 2.0 * std::abs(bed.profile.amplitude) + 2.0 * max_diameter;
}

SoilBlock build_block(const BlockParams& p, int threads, const Progress& progress) {
  const double start = omp_get_wtime();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  // 1. pour enough grains for a loose solid fraction of 0.6 to reach the height
  LatticePourParams pour;
  pour.side_x = pour.side_y = p.side;
  pour.min_diameter = p.min_diameter;
  pour.max_diameter = p.max_diameter;
  pour.seed = p.seed;
  pour.dt = p.dt;
  pour.material = p.material;
  pour.law = p.law;
  const double wanted = p.height * (1.0 + p.overfill);
  pour.particles = static_cast<int>(
      std::ceil(0.6 * p.side * p.side * wanted / mean_sphere_volume(p.min_diameter, p.max_diameter)));
  SoilBlock block;
  block.side = p.side;
  dem::World pouring(lattice_pour(pour), threads);
  say("pouring " + std::to_string(pour.particles) + " spheres");
  block.pour = settle(pouring, p.pour_settle);
  check_stage(block.pour, "pour");
  say("poured: " + block.pour.describe());

  // 2. compress under a servoed lid at the compaction pressure, settle again
  std::vector<dem::SphereDesc> spheres = spheres_of(pouring);
  double top = 0.0;
  for (const auto& s : spheres) top = std::max(top, s.position.z() + s.radius);
  dem::World pressing(stage_scene(p, spheres, top + 0.25 * p.min_diameter), threads);
  block.compress = settle(pressing, p.compress_settle);
  check_stage(block.compress, "compression");
  block.lid_pressure = pressing.state().walls[1].filtered_force / (p.side * p.side);
  say("compressed: " + block.compress.describe());

  // ... remove the lid and let it relax
  dem::World relaxing(stage_scene(p, spheres_of(pressing), -1.0), threads);
  block.relax = settle(relaxing, p.relax_settle);
  check_stage(block.relax, "relaxation");
  say("relaxed: " + block.relax.describe());

  // the block, wrapped into [0, side) across, at rest
  block.spheres = spheres_of(relaxing);
  double volume = 0.0, z_max = 0.0;
  for (auto& s : block.spheres) {
    for (int a = 0; a < 2; ++a) s.position[a] -= p.side * std::floor(s.position[a] / p.side);
    s.velocity.setZero();
    s.spin.setZero();
    volume += sphere_volume(s.radius);
    z_max = std::max(z_max, s.position.z());
  }
  // solid fraction from the middle of the block, away from floor and surface
  const double lo = 0.25 * z_max, hi = 0.75 * z_max;
  double middle = 0.0;
  for (const auto& s : block.spheres)
    if (s.position.z() >= lo && s.position.z() < hi) middle += sphere_volume(s.radius);
  block.solid_fraction = middle / (p.side * p.side * (hi - lo));
  block.fill_height = volume / (p.side * p.side * block.solid_fraction);
  block.wall_seconds = omp_get_wtime() - start;
  return block;
}

SoilBed tile_and_carve(const SoilBlock& block, const BedParams& bp, const dem::Material& material,
                       int threads) {
  const double start = omp_get_wtime();
  double max_d = 0.0;
  for (const auto& s : block.spheres) max_d = std::max(max_d, 2.0 * s.radius);
  const double needed = required_block_height(bp, max_d);
  if (block.fill_height < needed) {
    std::ostringstream os;
    os << "the soil block is " << block.fill_height << " m high but the bed needs " << needed
       << " m (depth " << bp.depth << " + profile peak-to-peak " << 2 * std::abs(bp.profile.amplitude)
       << " + one grain); raise BlockParams::height or overfill";
    throw std::runtime_error(os.str());
  }
  SoilBed bed;
  bed.params = bp;
  bed.material = material;
  const double thick = bp.frozen_thickness > 0 ? bp.frozen_thickness : max_d;
  const double A = std::abs(bp.profile.amplitude);
  // the block's filled surface one grain above the profile's crests
  const double shift_z = A + max_d - block.fill_height;
  const int nx = static_cast<int>(std::ceil(bp.length / block.side));
  const int ny = static_cast<int>(std::ceil(bp.width / block.side));
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (const auto& s : block.spheres) {
        dem::SphereDesc t = s;
        t.position += dem::Vec3(ix * block.side, iy * block.side, shift_z);
        const double x = t.position.x(), y = t.position.y(), z = t.position.z();
        if (x >= bp.length || y >= bp.width) continue;
        // 4. carve: keep the grains that lie wholly between the profile and the constant
        // depth below it (by their tops and bottoms, so the surface is the profile itself
        // and eq. 7's sinkage is measured from the grains' tops, not their centres)
        const double surface = bp.profile.height(x);
        if (z + t.radius > surface || z - t.radius < surface - bp.depth) continue;
        // 5. freeze the bottom layer (grains whose bottoms lie within `thick` of the bed's
        // bottom: a full grain-diameter band of centres for every size, no holes) and the
        // x and y edges: they act as walls
        const double above_bottom = (z - t.radius) - (surface - bp.depth);
        t.frozen = above_bottom < thick || x < thick || x > bp.length - thick || y < thick ||
                   y > bp.width - thick;
        bed.spheres.push_back(t);
      }
  // figures
  BedFigures& f = bed.figures;
  f.particles = static_cast<int>(bed.spheres.size());
  double mass = 0.0, volume = 0.0;
  for (const auto& s : bed.spheres) {
    volume += sphere_volume(s.radius);
    f.frozen += s.frozen ? 1 : 0;
  }
  mass = volume * material.density;
  const double bed_volume = bp.width * bp.length * bp.depth;
  f.bulk_density = mass / bed_volume;
  f.solid_fraction = volume / bed_volume;
  // coordination: touching pairs counted by the engine's own neighbour search
  dem::SceneDesc probe;
  probe.add_material(material);
  dem::ContactLaw law;
  law.kc = 0;
  law.mu_r = 0;
  probe.set_pair_law(0, 0, law);
  probe.spheres = bed.spheres;
  for (auto& s : probe.spheres) s.frozen = false;  // count frozen-frozen contacts too
  probe.domain = {dem::Vec3(-1, -1, -A - bp.depth - 1), dem::Vec3(bp.length + 1, bp.width + 1, A + 1)};
  probe.gravity = dem::Vec3::Zero();
  probe.numerics.dt = 1e-9;  // nothing is stepped
  dem::World counter(probe, threads);
  f.coordination = f.particles > 0 ? 2.0 * counter.last_contacts().contacts / f.particles : 0.0;
  f.build_seconds = block.wall_seconds + (omp_get_wtime() - start);
  return bed;
}

}  // namespace terra
