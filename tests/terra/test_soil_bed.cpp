// The soil-bed procedure (PAPER.md §3): determinism, carving to the profile at
// constant depth, frozen bottom and edges, figures, and the HDF5 round trip.
#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <filesystem>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "io/hdf5_file.hpp"
#include "terra/bed_file.hpp"
#include "terra/soil_bed.hpp"

using Catch::Matchers::Contains;

namespace {

// A shallow block (about 140 spheres), quick to pour and compress.
terra::BlockParams small_block() {
  terra::BlockParams p;
  p.height = 0.045;
  return p;
}

const terra::SoilBlock& shared_block() {
  static const terra::SoilBlock block = terra::build_block(small_block(), 1);
  return block;
}

terra::BedParams rough_bed() {
  terra::BedParams bp;
  bp.width = 0.05;
  bp.length = 0.1;
  bp.depth = 0.02;
  bp.profile = {0.004, 2 * M_PI / 0.05, 0.0};  // 4 mm, one period per 50 mm
  return bp;
}

}  // namespace

TEST_CASE("a block is poured, compressed at 5 kPa and relaxed, each stage settled",
          "[terra][bed]") {
  const terra::SoilBlock& block = shared_block();
  CHECK(block.pour.met);
  CHECK(block.compress.met);
  CHECK(block.relax.met);
  CHECK(block.lid_pressure == Approx(5000.0).epsilon(0.02));  // the servo held the target
  CHECK(block.solid_fraction > 0.5);   // a packed granular block, not a gas
  CHECK(block.solid_fraction < 0.74);  // and not denser than ordered spheres can be
  CHECK(block.fill_height > small_block().height);  // the overfill left room to carve
  for (const auto& s : block.spheres) {
    CHECK(s.position.x() >= 0.0);
    CHECK(s.position.x() < block.side);
  }
}

TEST_CASE("the same block parameters and thread count give the same block", "[terra][bed]") {
  const terra::SoilBlock again = terra::build_block(small_block(), 1);
  const terra::SoilBlock& first = shared_block();
  REQUIRE(again.spheres.size() == first.spheres.size());
  terra::SoilBed a, b;
  a.spheres = first.spheres;
  b.spheres = again.spheres;
  CHECK(terra::bed_content_hash(a) == terra::bed_content_hash(b));
}

TEST_CASE("carving follows the profile at constant depth and freezes bottom and edges",
          "[terra][bed]") {
  const terra::BedParams bp = rough_bed();
  const terra::SoilBed bed = terra::tile_and_carve(shared_block(), bp, small_block().material, 1);
  double d_max = 0.0;  // the frozen layers are one largest grain present thick
  for (const auto& s : shared_block().spheres) d_max = std::max(d_max, 2.0 * s.radius);
  REQUIRE(bed.figures.particles > 300);
  // every grain wholly between the profile and depth below it
  for (const auto& s : bed.spheres) {
    const double surface = bp.profile.height(s.position.x());
    CHECK(s.position.z() + s.radius <= surface);
    CHECK(s.position.z() - s.radius >= surface - bp.depth);
  }
  // the surface follows the profile within one grain: the highest grain top in each
  // 5 mm strip lies less than one diameter below the profile there
  for (double x0 = 0.0; x0 < bp.length - 1e-9; x0 += 0.005) {
    double highest = -1.0;
    for (const auto& s : bed.spheres)
      if (s.position.x() >= x0 && s.position.x() < x0 + 0.005) {
        highest = std::max(highest, s.position.z() + s.radius - bp.profile.height(s.position.x()));
      }
    INFO("strip at x = " << x0);
    CHECK(highest > -d_max);
  }
  // frozen exactly where the procedure says
  for (const auto& s : bed.spheres) {
    const double x = s.position.x(), y = s.position.y();
    const double above_bottom = (s.position.z() - s.radius) - (bp.profile.height(x) - bp.depth);
    const bool edge = x < d_max || x > bp.length - d_max || y < d_max || y > bp.width - d_max;
    CHECK(s.frozen == (edge || above_bottom < d_max));
  }
  CHECK(bed.figures.frozen > 0);
  CHECK(bed.figures.frozen < bed.figures.particles);
  CHECK(bed.figures.coordination > 3.0);  // a packed bed: each grain touches several
  CHECK(bed.figures.bulk_density == Approx(bed.figures.solid_fraction * 2300.0).epsilon(1e-12));
}

TEST_CASE("a block too low for the bed is refused with what to change", "[terra][bed]") {
  terra::BedParams bp = rough_bed();
  bp.depth = 0.05;
  CHECK_THROWS_WITH(terra::tile_and_carve(shared_block(), bp, small_block().material, 1),
                    Contains("needs") && Contains("raise BlockParams::height"));
}

TEST_CASE("a bed saved to HDF5 loads back exactly, key and hash included", "[terra][bed]") {
  const terra::BedParams bp = rough_bed();
  const terra::SoilBed bed = terra::tile_and_carve(shared_block(), bp, small_block().material, 1);
  const std::string path = std::string(WHEELSOIL_TEST_TMP) + "/bed_round_trip.h5";
  const std::string key_text = terra::bed_key_text(small_block(), bp);
  terra::save_bed(path, bed, key_text);
  const terra::LoadedBed loaded = terra::load_bed(path);
  REQUIRE(loaded.bed.spheres.size() == bed.spheres.size());
  for (size_t i = 0; i < bed.spheres.size(); ++i) {
    CHECK(loaded.bed.spheres[i].position == bed.spheres[i].position);  // bitwise
    CHECK(loaded.bed.spheres[i].radius == bed.spheres[i].radius);
    CHECK(loaded.bed.spheres[i].frozen == bed.spheres[i].frozen);
  }
  CHECK(loaded.key == terra::bed_key(small_block(), bp));
  CHECK(loaded.key_text == key_text);
  CHECK(loaded.bed.params.profile.amplitude == bp.profile.amplitude);
  CHECK(loaded.bed.figures.coordination == bed.figures.coordination);
  // a changed parameter is a different bed; the key says so
  terra::BedParams other = bp;
  other.profile.amplitude = 0.005;
  CHECK(terra::bed_key(small_block(), other) != loaded.key);
  // a tampered file is refused
  {
    auto file = dem::io::Hdf5File::open_rw(path);
    file.write_attribute("/", "content_hash", "0000000000000000");
  }
  CHECK_THROWS_WITH(terra::load_bed(path), Contains("damaged or edited") && Contains(path));
}

// A full disk, as a file-size limit (RLIMIT_FSIZE: writes past it fail with EFBIG, as
// with ENOSPC) at every size below a whole bed's: each save either fails or leaves a bed
// that loads back exactly. HDF5 writes its metadata when the file closes, so a save that
// ignored a failed close sealed and cached a truncated bed (found by the chaos checks).
TEST_CASE("a bed saved on a full disk fails, never leaving a sealed bed that cannot be read", "[terra][bed]") {
#if defined(__SANITIZE_ADDRESS__)
  // after a failed close the process leaves libhdf5's memory to the OS (hdf5_file.cpp
  // says why), so what HDF5 allocates for this test's files is not a leak of ours
  __lsan_disable();
#endif
  const terra::BedParams bp = rough_bed();
  const terra::SoilBed bed = terra::tile_and_carve(shared_block(), bp, small_block().material, 1);
  const std::string key_text = terra::bed_key_text(small_block(), bp);
  const std::string whole = std::string(WHEELSOIL_TEST_TMP) + "/bed_whole.h5";
  terra::save_bed(whole, bed, key_text);
  const auto size = static_cast<rlim_t>(std::filesystem::file_size(whole));
  rlimit unlimited{};
  REQUIRE(getrlimit(RLIMIT_FSIZE, &unlimited) == 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails instead of killing
  int failed = 0, saved = 0;
  for (rlim_t limit = 1024; limit < size + 4096; limit += 1024) {
    const std::string path = std::string(WHEELSOIL_TEST_TMP) + "/bed_full_disk.h5";
    std::filesystem::remove(path);
    rlimit capped = unlimited;
    capped.rlim_cur = limit;
    REQUIRE(setrlimit(RLIMIT_FSIZE, &capped) == 0);
    bool threw = false;
    try {
      terra::save_bed(path, bed, key_text);
    } catch (const std::exception&) {
      threw = true;
    }
    REQUIRE(setrlimit(RLIMIT_FSIZE, &unlimited) == 0);
    INFO("file size limit " << limit << " bytes of a " << size << "-byte bed");
    if (threw) {
      ++failed;
      CHECK_FALSE(std::filesystem::exists(path));  // nothing under the bed's name
    } else {
      ++saved;
      const terra::LoadedBed loaded = terra::load_bed(path);
      REQUIRE(loaded.bed.spheres.size() == bed.spheres.size());
      bool same = true;  // every value, bit for bit: data HDF5 failed to write would read as zeros
      for (size_t i = 0; i < bed.spheres.size(); ++i)
        same &= loaded.bed.spheres[i].position == bed.spheres[i].position &&
                loaded.bed.spheres[i].radius == bed.spheres[i].radius;
      CHECK(same);
    }
  }
  std::signal(SIGXFSZ, previous);
#if defined(__SANITIZE_ADDRESS__)
  __lsan_enable();
#endif
  CHECK(failed > 0);  // the limits below the bed's size did bite
  CHECK(saved > 0);   // and those above it did not
}
