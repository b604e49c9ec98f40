#pragma once
// The soil-bed procedure of PAPER.md §3: pour a periodic block, settle, compress
// under a servoed lid, settle, remove the lid, relax; tile the block to the bed's
// size; carve the surface to a profile at constant depth; freeze bottom and edges.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/material.hpp"
#include "dem/scene_desc.hpp"
#include "terra/profile.hpp"
#include "terra/settle.hpp"

namespace terra {

// A two-resolution block (issue #15, after Pogulis & Servin 2025): coarser grains
// poured and settled first, the block's own grains poured on them, then compressed
// and relaxed together. scale 1: one resolution (the paper's procedure).
struct CoarseBase {
  double scale = 1.0;       // the base grains' diameters: the block's min..max times this
  double top_height = 0.0;  // m of the block's own grains wanted on the base (settled)
  bool enabled() const { return scale != 1.0; }
};

// Steps 1-2: one periodic block.
struct BlockParams {
  double side = 0.025;                      // m, square periodic cross-section
  double height = 0.15;                     // m of settled soil wanted (before carving)
  double overfill = 0.12;                   // pour this fraction more than wanted
  double min_diameter = 4e-3, max_diameter = 8e-3;  // uniform in diameter (PAPER.md §2 reading)
  dem::Material material;                   // default: Table 2 soil
  dem::ContactLaw law;                      // default: Table 2 soil-soil row
  double compaction_pressure = 5000.0;      // Pa (Table 2)
  double lid_speed = 0.1;                   // m/s, servo speed cap
  double dt = 3e-5;                         // s
  std::uint64_t seed = 1;
  SettleCriterion pour_settle, compress_settle, relax_settle;
  CoarseBase base;
  BlockParams();
};

// Steps 3-5: the bed.
struct BedParams {
  double width = 0.3, length = 0.75, depth = 0.15;  // m (y, x, constant depth below the profile)
  TerrainProfile profile;
  double frozen_thickness = 0.0;  // m of bottom and edge layers frozen; 0: the largest grain diameter present
  double fine_layer = 0.0;  // two resolutions: m of top grains below the profile's lowest point (0: one)
};

// The layers of a two-resolution block, measured once it has relaxed (all zero for one
// resolution). The interface is the base's equivalent height: its grains' volume over
// side^2 and its solid fraction.
struct LayerFigures {
  int top_grains = 0, base_grains = 0;
  double interface_height = 0.0;           // m above the block's floor
  double top_solid_fraction = 0.0;         // in the middle half of each layer
  double base_solid_fraction = 0.0;
  double interface_solid_fraction = 0.0;   // the lowest of slices one top grain thick within
                                           // a base grain of the interface: a gap shows here
  int sunk_top_grains = 0;                 // top grains that went under a base grain
  double deepest_top_grain = 0.0;          // m: the lowest top grain's centre below the interface
  bool enabled() const { return base_grains > 0; }
};

// A settled periodic block, spheres relative to its own corner (z = 0 at its floor).
struct SoilBlock {
  std::vector<dem::SphereDesc> spheres;
  double side = 0.0;
  double fill_height = 0.0;  // equivalent height: particle volume / (side^2 x solid fraction)
  double solid_fraction = 0.0;
  double top_max_diameter = 0.0;  // of the grains that make the surface
  LayerFigures layers;
  SettleReport base_pour, pour, compress, relax;
  double lid_pressure = 0.0;    // Pa, mean over the end of the compression
  double wall_seconds = 0.0;
};

struct BedFigures {
  int particles = 0, frozen = 0;
  double bulk_density = 0.0;       // kg/m^3: particle mass / bed volume
  double solid_fraction = 0.0;     // particle volume / bed volume
  double coordination = 0.0;       // mean contacts per particle
  double build_seconds = 0.0;      // wall time to make the block and the bed
  LayerFigures layers;             // from the block
  double fine_layer = 0.0;         // m of top grains below the profile's lowest point, as carved
};

// A carved bed: x along travel in [0, length], y across in [0, width], the surface
// at z = profile(x), the bottom at profile(x) - depth.
struct SoilBed {
  std::vector<dem::SphereDesc> spheres;
  BedParams params;
  dem::Material material;
  BedFigures figures;
};

using Progress = std::function<void(const std::string&)>;

// Steps 1-2. Throws std::runtime_error when a stage hits a failed guard, or the
// block comes out lower than the carve needs (the message says what to raise).
SoilBlock build_block(const BlockParams& params, int threads, const Progress& progress = {});

// Steps 3-5, and the figures (coordination from a contact count of the bed).
SoilBed tile_and_carve(const SoilBlock& block, const BedParams& params, const dem::Material& material,
                       int threads);

// A two-resolution bed's layers in one line: grains, solid fractions and bulk
// densities, the interface's lowest slice, sunk top grains, the carved fine layer.
std::string describe_layers(const SoilBed& bed);

// The block height a bed needs: depth plus the profile's peak-to-peak, plus two grains.
double required_block_height(const BedParams& bed, double max_diameter);
// The height of top grains a two-resolution block needs for bed.fine_layer: that layer
// plus the profile's peak-to-peak, plus the top grain the carve keeps above the crests
// (BlockParams::overfill is the margin).
double required_top_height(const BedParams& bed, double max_diameter);
// Sizes `block` for `bed` as every scene does: its height (required_block_height, 5 %
// over) and, on a coarse base, its top layer's (required_top_height).
void fit_block_to_bed(BlockParams& block, const BedParams& bed);
// A block's default side: 0.025 m (a few of the paper's largest grains across) times the
// scale of the block's largest grains (grain scale, times the coarse base's on two resolutions).
double default_block_side(double largest_grain_scale);

// Mean volume of a grain with diameters uniform in [a, b]: (pi/6) E[d^3], with
// E[d^3] = (b^4 - a^4) / (4 (b - a)).
double mean_sphere_volume(double a, double b);

// Solid fraction of a periodic block's slice a <= z <= b (side x side across): the
// spheres' volume between the two planes over the slice's.
double solid_fraction_between(const std::vector<dem::SphereDesc>& spheres, double side, double a, double b);

}  // namespace terra
