// layer_packing: how the two layers of a two-resolution block pack, over several seeds,
// against one-resolution blocks of each layer's grains alone in the same block.
//
//   layer_packing --seeds 8 --dt 2.99061e-5
//
// Builds the block a scene with bed.fine_layer and bed.coarse_scale asks for (the
// paper's grains, PAPER.md §3's pour, compress and relax, on a base --coarse-scale
// times their size) once per seed, and prints each layer's solid fraction in the middle
// half of the layer, the interface's lowest slice and the fine grains under a coarse
// one; then one-resolution blocks of the fine and of the coarse grains, the middle half
// of their fill. Last, each figure's mean and standard deviation over the seeds: a
// block of a few hundred coarse grains is one sample, so one bed says little.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <vector>

#include "terra/soil_bed.hpp"
#include "terra/window_stats.hpp"

namespace {

struct Tally {
  std::vector<double> values;
  void add(double v) { values.push_back(v); }
  [[nodiscard]] std::string describe() const {
    const terra::WindowStats w = terra::window_stats(values);  // stddev NaN for one seed
    return fmt::format("{:.4f} +- {:.4f} (sd; {:.4f} to {:.4f}, {} seeds)", w.mean, w.stddev, w.min, w.max,
                       values.size());
  }
};

// The middle half of a one-resolution block's fill, as measure_layers takes a layer's.
double middle_half_solid_fraction(const terra::SoilBlock& block, double side) {
  double top = 0.0;
  for (const auto& s : block.spheres) top = std::max(top, s.position.z());
  return terra::solid_fraction_between(block.spheres, side, 0.25 * top, 0.75 * top);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Packing of a two-resolution block's layers over seeds, against each grain size alone"};
  int seeds = 8;
  double dt = 3e-5, depth = 0.15, fine_layer = 0.04, coarse_scale = 2.0;
  app.add_option("--seeds", seeds, "blocks of seeds 1..N")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--dt", dt, "time step of the pours, s (a scene's drive.dt)")->capture_default_str();
  app.add_option("--depth", depth, "bed depth, m")->capture_default_str();
  app.add_option("--fine-layer", fine_layer, "bed.fine_layer, m")->capture_default_str();
  app.add_option("--coarse-scale", coarse_scale, "bed.coarse_scale")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  terra::BedParams bed;
  bed.depth = depth;
  bed.fine_layer = fine_layer;
  Tally top, base, slice, fine_alone, coarse_alone;
  for (int seed = 1; seed <= seeds; ++seed) {
    terra::BlockParams p;
    p.side = terra::default_block_side(coarse_scale);  // as a scene sets it
    p.seed = static_cast<std::uint64_t>(seed);
    p.dt = dt;
    p.base.scale = coarse_scale;
    terra::fit_block_to_bed(p, bed);
    const terra::LayerFigures l = terra::build_block(p, 1).layers;
    top.add(l.top_solid_fraction);
    base.add(l.base_solid_fraction);
    slice.add(l.interface_solid_fraction);
    fmt::print("seed {}: two resolutions: top {:.4f}, base {:.4f}, lowest slice {:.4f}, interface {:.4f} m, "
               "{} of {} top grains under a base grain\n",
               seed, l.top_solid_fraction, l.base_solid_fraction, l.interface_solid_fraction, l.interface_height,
               l.sunk_top_grains, l.top_grains);
    for (const double scale : {1.0, coarse_scale}) {
      terra::BlockParams one = p;
      one.base = {};
      one.height = depth;
      one.min_diameter *= scale;
      one.max_diameter *= scale;
      const double fraction = middle_half_solid_fraction(terra::build_block(one, 1), one.side);
      (scale == 1.0 ? fine_alone : coarse_alone).add(fraction);
      fmt::print("seed {}: one resolution, grains {}x: {:.4f}\n", seed, scale, fraction);
    }
    std::fflush(stdout);
  }
  fmt::print("top layer:           {}\n", top.describe());
  fmt::print("base layer:          {}\n", base.describe());
  fmt::print("interface's lowest:  {}\n", slice.describe());
  fmt::print("fine grains alone:   {}\n", fine_alone.describe());
  fmt::print("coarse grains alone: {}\n", coarse_alone.describe());
}
