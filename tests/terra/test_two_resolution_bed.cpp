// Two-resolution beds (issue #15): a base of coarser grains poured and settled first,
// the bed's own grains poured on it, compressed and relaxed together; carved so that
// the fine grains reach bed.fine_layer below the troughs. The interface must hold no
// gap and no fine grains sunk into the base; one-resolution beds keep their keys.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "terra/bed_file.hpp"
#include "terra/soil_bed.hpp"

using Catch::Matchers::Contains;

namespace {

constexpr double kCoarse = 2.0;  // base grains 8-16 mm under the paper's 4-8 mm

terra::BedParams layered_bed() {
  terra::BedParams bp;
  bp.width = 0.08;
  bp.length = 0.08;
  bp.depth = 0.05;
  bp.profile = {0.003, 2 * M_PI / 0.04, 0.0};  // 3 mm, one period per 40 mm
  bp.fine_layer = 0.01;
  return bp;
}

terra::BlockParams layered_block() {
  terra::BlockParams p;
  p.side = 0.04;  // two and a half of the largest base grains
  p.height = terra::required_block_height(layered_bed(), p.max_diameter) * 1.05;
  p.base.scale = kCoarse;
  p.base.top_height = terra::required_top_height(layered_bed(), p.max_diameter);
  return p;
}

const terra::SoilBlock& shared_block() {
  static const terra::SoilBlock block = terra::build_block(layered_block(), 1);
  return block;
}

bool is_base_grain(const dem::SphereDesc& s, const terra::BlockParams& p) {
  return s.radius > 0.5 * p.max_diameter;  // the two size ranges meet only at 8 mm
}

}  // namespace

TEST_CASE("a two-resolution block: base grains poured first, the fine ones on them, every stage settled",
          "[terra][bed][layers]") {
  const terra::BlockParams p = layered_block();
  const terra::SoilBlock& block = shared_block();
  CHECK(block.base_pour.met);
  CHECK(block.pour.met);
  CHECK(block.compress.met);
  CHECK(block.relax.met);
  const terra::LayerFigures& f = block.layers;
  REQUIRE(f.enabled());
  int base = 0;
  for (const auto& s : block.spheres) base += is_base_grain(s, p) ? 1 : 0;
  CHECK(base == f.base_grains);
  CHECK(f.top_grains + f.base_grains == static_cast<int>(block.spheres.size()));
  CHECK(block.top_max_diameter <= p.max_diameter);
  // both layers packed like the one-resolution block (same shape of size distribution)
  for (double phi : {f.top_solid_fraction, f.base_solid_fraction}) {
    CHECK(phi > 0.5);
    CHECK(phi < 0.74);
  }
  // no gap: a slice one fine grain thick across the interface holds solids like a layer
  // does (a gap that thick would read near 0, half of it near 0.3)
  CHECK(f.interface_solid_fraction > 0.45);
  // no percolation: at a size ratio of 2 (spontaneous percolation needs ~6.5) a few
  // small top grains may enter the base's surface pores, none go deeper: the deepest
  // lies within two base grains of the interface (one layer and its pocket), and
  // under 2 % of the top grains are under a base grain at all
  CHECK(f.deepest_top_grain < 2 * kCoarse * p.max_diameter);
  CHECK(f.sunk_top_grains < 0.02 * f.top_grains);
  CHECK(f.interface_height > 0.0);
  CHECK(f.interface_height < block.fill_height);
}

TEST_CASE("a two-resolution bed is carved with its fine grains at least fine_layer deep under the troughs",
          "[terra][bed][layers]") {
  const terra::BlockParams p = layered_block();
  const terra::BedParams bp = layered_bed();
  const terra::SoilBed bed = terra::tile_and_carve(shared_block(), bp, p.material, 1);
  REQUIRE(bed.figures.layers.enabled());
  CHECK(bed.figures.fine_layer >= bp.fine_layer);
  // the interface in the bed's coordinates, from the carved figure
  const double interface_z = -bp.profile.amplitude - bed.figures.fine_layer;
  const double base_d = kCoarse * p.max_diameter;
  int fine = 0, coarse = 0;
  for (const auto& s : bed.spheres) {
    const double z = s.position.z(), surface = bp.profile.height(s.position.x());
    CHECK(z + s.radius <= surface);           // carved to the profile
    CHECK(z - s.radius >= surface - bp.depth);  // at constant depth
    if (is_base_grain(s, p)) {
      ++coarse;
      CHECK(z < interface_z + base_d);  // the base stays below the fine layer
    } else {
      ++fine;
    }
  }
  CHECK(fine > 0);
  CHECK(coarse > 0);
  // the frozen bottom is as thick as the largest grain present: a base grain
  for (const auto& s : bed.spheres)
    if (s.position.z() - s.radius < bp.profile.height(s.position.x()) - bp.depth + 1e-3) CHECK(s.frozen);
  // asking for more fine grains than the block holds is refused, saying what to raise
  terra::BedParams deeper = bp;
  deeper.fine_layer = 0.03;
  CHECK_THROWS_WITH(terra::tile_and_carve(shared_block(), deeper, p.material, 1),
                    Contains("bed.fine_layer") && Contains("top_height"));
  CHECK_THAT(terra::describe_layers(bed), Contains("top grains under a base grain") && !Contains("nan"));
}

TEST_CASE("two resolutions change the bed's key, and one resolution keeps the key text it had", "[terra][bed][layers]") {
  terra::BlockParams one = layered_block();
  one.base = {};
  terra::BedParams flat = layered_bed();
  flat.fine_layer = 0.0;
  const std::string text = terra::bed_key_text(one, flat);
  CHECK_THAT(text, !Contains("base") && !Contains("fine_layer"));
  CHECK_THAT(terra::bed_key_text(layered_block(), layered_bed()), Contains("block.base.scale=2\n"));
  CHECK(terra::bed_key(layered_block(), layered_bed()) != terra::bed_key(one, layered_bed()));
  terra::BlockParams coarser = layered_block();
  coarser.base.scale = 3.0;
  CHECK(terra::bed_key(coarser, layered_bed()) != terra::bed_key(layered_block(), layered_bed()));
}

TEST_CASE("a two-resolution bed's layers survive the HDF5 round trip", "[terra][bed][layers]") {
  const terra::BedParams bp = layered_bed();
  const terra::SoilBed bed = terra::tile_and_carve(shared_block(), bp, layered_block().material, 1);
  const std::string path = std::string(WHEELSOIL_TEST_TMP) + "/two_resolution_bed.h5";
  terra::save_bed(path, bed, terra::bed_key_text(layered_block(), bp));
  const terra::LoadedBed loaded = terra::load_bed(path, terra::bed_key(layered_block(), bp));
  const terra::LayerFigures &a = bed.figures.layers, &b = loaded.bed.figures.layers;
  CHECK(loaded.bed.params.fine_layer == bp.fine_layer);
  CHECK(loaded.bed.figures.fine_layer == bed.figures.fine_layer);
  CHECK(b.top_grains == a.top_grains);
  CHECK(b.base_grains == a.base_grains);
  CHECK(b.sunk_top_grains == a.sunk_top_grains);
  CHECK(b.deepest_top_grain == a.deepest_top_grain);
  CHECK(b.interface_height == a.interface_height);
  CHECK(b.top_solid_fraction == a.top_solid_fraction);
  CHECK(b.base_solid_fraction == a.base_solid_fraction);
  CHECK(b.interface_solid_fraction == a.interface_solid_fraction);
}
