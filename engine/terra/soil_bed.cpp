#include "terra/soil_bed.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

// The highest sphere top.
double top_of(const std::vector<dem::SphereDesc>& spheres) {
  double top = 0.0;
  for (const auto& s : spheres) top = std::max(top, s.position.z() + s.radius);
  return top;
}

// The block scene for one stage: same material, floor, periodic x, y; a lid if asked.
dem::SceneDesc stage_scene(const BlockParams& p, std::vector<dem::SphereDesc> spheres, double lid_z) {
  dem::SceneDesc d = periodic_soil_box(p.material, p.law, p.dt);
  d.domain = {dem::Vec3(0, 0, -p.max_diameter), dem::Vec3(p.side, p.side, top_of(spheres) + 0.5)};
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

// One stage of the procedure: settle, stop on a failed guard, say how it ended.
SettleReport settle_stage(dem::World& world, const SettleCriterion& criterion, const std::string& stage,
                          const std::string& done, const std::function<void(const std::string&)>& say) {
  SettleReport r = settle(world, criterion);
  if (!r.status.ok()) throw std::runtime_error("soil block, " + stage + ": " + r.status.message);
  say(done + ": " + r.describe());
  return r;
}

// Volume of a sphere (centre z = c, radius r) between the planes z = a and z = b.
double slab_volume(double c, double r, double a, double b) {
  const double lo = std::max(a - c, -r), hi = std::min(b - c, r);
  if (hi <= lo) return 0.0;
  const auto cap = [r](double t) { return M_PI * (r * r * t - t * t * t / 3.0); };
  return cap(hi) - cap(lo);
}

// A two-resolution block's layers: which sphere is a base grain (in `in_base`), their
// solid fractions, the interface and whether top grains sank into the base.
LayerFigures measure_layers(const std::vector<dem::SphereDesc>& spheres, const std::vector<std::uint8_t>& in_base,
                            double side, double top_max_diameter, double& fill_height) {
  LayerFigures f;
  const double area = side * side;
  double base_volume = 0.0, top_volume = 0.0, base_top = 0.0, top_top = 0.0, base_max_d = 0.0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const dem::SphereDesc& s = spheres[i];
    (in_base[i] ? base_volume : top_volume) += sphere_volume(s.radius);
    (in_base[i] ? f.base_grains : f.top_grains) += 1;
    (in_base[i] ? base_top : top_top) = std::max(in_base[i] ? base_top : top_top, s.position.z());
    if (in_base[i]) base_max_d = std::max(base_max_d, 2.0 * s.radius);
  }
  const auto solid_fraction = [&](double a, double b) { return solid_fraction_between(spheres, side, a, b); };
  f.base_solid_fraction = solid_fraction(0.25 * base_top, 0.75 * base_top);
  f.interface_height = base_volume / (area * f.base_solid_fraction);
  const double zi = f.interface_height;
  f.top_solid_fraction = solid_fraction(zi + 0.25 * (top_top - zi), zi + 0.75 * (top_top - zi));
  f.interface_solid_fraction = 1.0;
  f.deepest_top_grain = -std::numeric_limits<double>::infinity();
  for (double a = zi - base_max_d; a < zi + base_max_d; a += top_max_diameter)
    f.interface_solid_fraction = std::min(f.interface_solid_fraction, solid_fraction(a, a + top_max_diameter));
  // sunk: a top grain found under a base grain (that grain's bottom above its centre,
  // and its centre within a base radius across, periodic in x and y)
  const auto across = [side](double d) { return d - side * std::round(d / side); };
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (in_base[i]) continue;
    const dem::Vec3& x = spheres[i].position;
    f.deepest_top_grain = std::max(f.deepest_top_grain, zi - x.z());
    for (std::size_t j = 0; j < spheres.size(); ++j) {
      if (!in_base[j]) continue;
      const dem::Vec3& b = spheres[j].position;
      const double r = spheres[j].radius, dx = across(b.x() - x.x()), dy = across(b.y() - x.y());
      if (b.z() - r > x.z() && dx * dx + dy * dy < r * r) {
        ++f.sunk_top_grains;
        break;
      }
    }
  }
  fill_height = zi + top_volume / (area * f.top_solid_fraction);
  return f;
}

// The spheres a lattice pour of diameters min_d..max_d needs for `height` of settled
// soil at a loose solid fraction of 0.6, their lowest layer at floor_z.
dem::SceneDesc pour_scene(const BlockParams& p, double min_d, double max_d, double height, double floor_z,
                          std::uint64_t seed) {
  LatticePourParams pour;
  pour.side_x = pour.side_y = p.side;
  pour.min_diameter = min_d;
  pour.max_diameter = max_d;
  pour.floor_z = floor_z;
  pour.seed = seed;
  pour.dt = p.dt;
  pour.material = p.material;
  pour.law = p.law;
  const double wanted = height * (1.0 + p.overfill);
  pour.particles = static_cast<int>(std::ceil(0.6 * p.side * p.side * wanted / mean_sphere_volume(min_d, max_d)));
  return lattice_pour(pour);
}

// A world's spheres are in its own (spatial) order: a per-sphere tag follows them.
void follow_order(const dem::World& world, std::vector<std::uint8_t>& tag) {
  if (tag.empty()) return;
  std::vector<std::uint8_t> out(tag.size());
  for (int i = 0; i < world.scene().sphere_count; ++i) out[i] = tag[world.scene().source_index[i]];
  tag = std::move(out);
}

// The first stage's scene: the lattice pour, or for two resolutions the settled base
// with the block's own grains poured on it (in_base tags the base's spheres).
dem::SceneDesc first_pour(const BlockParams& p, int threads, SoilBlock& block, std::vector<std::uint8_t>& in_base,
                          const std::function<void(const std::string&)>& say) {
  if (!p.base.enabled()) return pour_scene(p, p.min_diameter, p.max_diameter, p.height, 0.0, p.seed);
  const double k = p.base.scale;
  dem::World base(pour_scene(p, k * p.min_diameter, k * p.max_diameter, p.height - p.base.top_height, 0.0, p.seed),
                  threads);
  std::ostringstream what;
  what << "pouring a base of " << base.scene().sphere_count << " spheres " << k << " times the size";
  say(what.str());
  block.base_pour = settle_stage(base, p.pour_settle, "base pour", "base poured", say);
  std::vector<dem::SphereDesc> spheres = spheres_of(base);
  // another stream of the seed for the top grains
  const dem::SceneDesc grains = pour_scene(p, p.min_diameter, p.max_diameter, p.base.top_height, top_of(spheres),
                                           p.seed ^ 0x9e3779b97f4a7c15ULL);
  in_base.assign(spheres.size(), 1);
  in_base.resize(spheres.size() + grains.spheres.size(), 0);
  spheres.insert(spheres.end(), grains.spheres.begin(), grains.spheres.end());
  return stage_scene(p, std::move(spheres), -1.0);
}

}  // namespace

double solid_fraction_between(const std::vector<dem::SphereDesc>& spheres, double side, double a, double b) {
  double v = 0.0;
  for (const auto& s : spheres) v += slab_volume(s.position.z(), s.radius, a, b);
  return v / (side * side * (b - a));
}

double mean_sphere_volume(double a, double b) {
  const double mean_d3 = a == b ? a * a * a : (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
  return M_PI / 6.0 * mean_d3;
}

double required_block_height(const BedParams& bed, double max_diameter) {
  return bed.depth + 2.0 * std::abs(bed.profile.amplitude) + 2.0 * max_diameter;
}

double required_top_height(const BedParams& bed, double max_diameter) {
  return bed.fine_layer + 2.0 * std::abs(bed.profile.amplitude) + max_diameter;
}

void fit_block_to_bed(BlockParams& block, const BedParams& bed) {
  block.height = required_block_height(bed, block.max_diameter) * 1.05;
  if (block.base.enabled()) block.base.top_height = required_top_height(bed, block.max_diameter);
}

double default_block_side(double largest_grain_scale) { return 0.025 * largest_grain_scale; }

std::string describe_layers(const SoilBed& bed) {
  const LayerFigures& f = bed.figures.layers;
  const double rho = bed.material.density;
  std::ostringstream os;
  os.precision(4);
  os << f.top_grains << " top grains on " << f.base_grains << " base grains; solid fraction (bulk density, kg/m^3) top "
     << f.top_solid_fraction << " (" << rho * f.top_solid_fraction << "), base " << f.base_solid_fraction << " ("
     << rho * f.base_solid_fraction << "), lowest slice at the interface " << f.interface_solid_fraction << "; "
     << f.sunk_top_grains << " top grains under a base grain, the deepest " << f.deepest_top_grain
     << " m below the interface; top grains " << bed.figures.fine_layer
     << " m deep under the troughs (asked " << bed.params.fine_layer << " m)";
  return os.str();
}

SoilBlock build_block(const BlockParams& p, int threads, const Progress& progress) {
  const double start = omp_get_wtime();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  if (p.base.enabled() && !(p.base.top_height > 0 && p.base.top_height < p.height))
    throw std::runtime_error("soil block: a coarse base needs 0 < top_height (" + std::to_string(p.base.top_height) +
                             " m) < height (" + std::to_string(p.height) + " m)");
  SoilBlock block;
  block.side = p.side;
  // 1. pour enough grains for a loose solid fraction of 0.6 to reach the height (on a
  // settled coarse base, for two resolutions)
  std::vector<std::uint8_t> in_base;  // empty for one resolution
  dem::World pouring(first_pour(p, threads, block, in_base, say), threads);
  follow_order(pouring, in_base);
  say("pouring " + std::to_string(pouring.scene().sphere_count) + " spheres");
  block.pour = settle_stage(pouring, p.pour_settle, "pour", "poured", say);

  // 2. compress under a servoed lid at the compaction pressure, settle again
  const std::vector<dem::SphereDesc> spheres = spheres_of(pouring);
  dem::World pressing(stage_scene(p, spheres, top_of(spheres) + 0.25 * p.min_diameter), threads);
  follow_order(pressing, in_base);
  block.compress = settle_stage(pressing, p.compress_settle, "compression", "compressed", say);
  block.lid_pressure = pressing.state().walls[1].filtered_force / (p.side * p.side);

  // ... remove the lid and let it relax
  dem::World relaxing(stage_scene(p, spheres_of(pressing), -1.0), threads);
  follow_order(relaxing, in_base);
  block.relax = settle_stage(relaxing, p.relax_settle, "relaxation", "relaxed", say);

  // the block, wrapped into [0, side) across, at rest
  block.spheres = spheres_of(relaxing);
  double volume = 0.0, z_max = 0.0;
  for (std::size_t i = 0; i < block.spheres.size(); ++i) {
    dem::SphereDesc& s = block.spheres[i];
    for (int a = 0; a < 2; ++a) s.position[a] -= p.side * std::floor(s.position[a] / p.side);
    s.velocity.setZero();
    s.spin.setZero();
    volume += sphere_volume(s.radius);
    z_max = std::max(z_max, s.position.z());
    if (in_base.empty() || !in_base[i]) block.top_max_diameter = std::max(block.top_max_diameter, 2.0 * s.radius);
  }
  if (p.base.enabled()) {
    block.layers = measure_layers(block.spheres, in_base, p.side, block.top_max_diameter, block.fill_height);
    block.solid_fraction = block.layers.top_solid_fraction;
    say("layers: the interface " + std::to_string(block.layers.interface_height) + " m above the floor");
  } else {
    // solid fraction from the middle of the block, away from floor and surface
    const double lo = 0.25 * z_max, hi = 0.75 * z_max;
    double middle = 0.0;
    for (const auto& s : block.spheres)
      if (s.position.z() >= lo && s.position.z() < hi) middle += sphere_volume(s.radius);
    block.solid_fraction = middle / (p.side * p.side * (hi - lo));
    block.fill_height = volume / (p.side * p.side * block.solid_fraction);
  }
  block.wall_seconds = omp_get_wtime() - start;
  return block;
}

SoilBed tile_and_carve(const SoilBlock& block, const BedParams& bp, const dem::Material& material,
                       int threads) {
  const double start = omp_get_wtime();
  double max_d = 0.0;
  for (const auto& s : block.spheres) max_d = std::max(max_d, 2.0 * s.radius);
  // the surface's grains: the block's own (for two resolutions, not the base's)
  const double top_d = block.layers.enabled() ? block.top_max_diameter : max_d;
  const double needed = required_block_height(bp, top_d);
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
  const double shift_z = A + top_d - block.fill_height;
  if (bp.fine_layer > 0 || block.layers.enabled()) {
    // two resolutions: the top grains reach fine_layer below the profile's troughs
    bed.figures.layers = block.layers;
    bed.figures.fine_layer = -A - (block.layers.interface_height + shift_z);
    if (!block.layers.enabled() || bed.figures.fine_layer < bp.fine_layer) {
      std::ostringstream os;
      os << "the soil block's top grains reach " << (block.layers.enabled() ? bed.figures.fine_layer : 0.0)
         << " m below the profile's troughs but the bed needs bed.fine_layer = " << bp.fine_layer
         << " m; raise CoarseBase::top_height or overfill";
      throw std::runtime_error(os.str());
    }
  }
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
