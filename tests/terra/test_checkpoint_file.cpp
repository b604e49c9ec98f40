// Checkpoint files: an exact round trip of a World's checkpoint and the caller's
// extras, fingerprints, and writes that never leave half a file under the name.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "../engine/scene_fixtures.hpp"
#include "dem/world.hpp"
#include "io/hdf5_file.hpp"
#include "temp_paths.hpp"
#include "terra/checkpoint_file.hpp"
#include "terra/lattice_pour.hpp"

using Catch::Matchers::Contains;
using dem::Vec3;

namespace {

// A periodic pour (floor wall, cohesion, rolling) with a small clump falling into it.
dem::SceneDesc pour_with_clump() {
  terra::LatticePourParams p;
  p.particles = 45;
  p.seed = 4;
  dem::SceneDesc d = terra::lattice_pour(p);
  d.bodies.push_back(fixtures::clump_row(3, Vec3(0.008, 0.0125, 0.05), 0.004, 3e-3, 0.01, Vec3(1e-7, 1e-6, 1e-6)));
  return d;
}

}  // namespace

TEST_CASE("a checkpoint file gives back what was saved: the resumed World steps on bit for bit",
          "[terra][checkpoint]") {
  const auto path = fixtures::temp_path("roundtrip_checkpoint.h5");
  const dem::SceneDesc desc = pour_with_clump();
  dem::World original(desc, 1);
  REQUIRE(original.run(8000).ok());
  REQUIRE(original.state().bodies[0].contacts > 0);  // the clump is in the pour
  const terra::CheckpointExtras extras = {{"series_time", {0.001, 0.002, 1.0 / 3.0}}, {"nothing", {}}};
  terra::write_checkpoint(path, original.save_checkpoint(), "run 7 of study x", extras);
  CHECK_FALSE(std::filesystem::exists(path.string() + ".partial"));

  const terra::LoadedCheckpoint loaded = terra::read_checkpoint(path, "run 7 of study x");
  CHECK(loaded.extras == extras);
  CHECK(loaded.world.state.step == 8000);
  dem::World resumed(desc, 1);
  resumed.load_checkpoint(loaded.world);
  CHECK(resumed.state().time == original.state().time);
  CHECK(resumed.state().bodies[0].angular_momentum == original.state().bodies[0].angular_momentum);
  CHECK(resumed.state().walls[0].normal_force == original.state().walls[0].normal_force);
  REQUIRE(original.run(300).ok());
  REQUIRE(resumed.run(300).ok());
  CHECK(resumed.state_hash() == original.state_hash());
}

TEST_CASE("a checkpoint of another fingerprint, or not a checkpoint, is refused by name",
          "[terra][checkpoint]") {
  const auto path = fixtures::temp_path("fingerprint_checkpoint.h5");
  dem::World world(pour_with_clump(), 1);
  terra::write_checkpoint(path, world.save_checkpoint(), "bed 1a2b, slip 0.2");
  try {
    (void)terra::read_checkpoint(path, "bed 1a2b, slip 0.3");
    FAIL("a checkpoint of another run was read");
  } catch (const terra::CheckpointError& e) {
    CHECK_THAT(e.what(), Contains(path.string()) && Contains("'bed 1a2b, slip 0.2'") &&
                             Contains("'bed 1a2b, slip 0.3'"));
  }
  const auto other = fixtures::temp_path("not_a_checkpoint.h5");
  dem::io::Hdf5File::create(other).write("/x", std::vector<double>{1.0});
  CHECK_THROWS_AS(terra::read_checkpoint(other, ""), terra::CheckpointError);
  CHECK_THROWS_AS(terra::write_checkpoint(path, world.save_checkpoint(), "", {{"a/b", {}}}),
                  std::invalid_argument);
}

TEST_CASE("a write cut short leaves the previous checkpoint whole", "[terra][checkpoint]") {
  const auto path = fixtures::temp_path("atomic_checkpoint.h5");
  dem::World world(pour_with_clump(), 1);
  terra::write_checkpoint(path, world.save_checkpoint(), "f");
  REQUIRE(world.run(10).ok());
  // what a process killed while writing leaves: a torn temporary beside the real file
  // (named after its writer's pid, here one that no process can have: above pid_max)
  const std::string partial = path.string() + ".partial.4194999";
  std::ofstream(partial, std::ios::binary) << "\x89HDF\r\n torn";
  CHECK(terra::read_checkpoint(path, "f").world.state.step == 0);
  terra::write_checkpoint(path, world.save_checkpoint(), "f");  // and the next write replaces it
  CHECK_FALSE(std::filesystem::exists(partial));
  CHECK(terra::read_checkpoint(path, "f").world.state.step == 10);
}

TEST_CASE("a checkpoint file carries the energy ledger's account: a resumed ledger goes on to the bit",
          "[terra][checkpoint][energy]") {
  const auto path = fixtures::temp_path("ledger_checkpoint.h5");
  dem::SceneDesc desc = pour_with_clump();
  desc.numerics.energy_ledger = true;
  dem::World original(desc, 1);
  REQUIRE(original.run(3000).ok());
  terra::write_checkpoint(path, original.save_checkpoint(), "ledger");
  dem::World resumed(desc, 1);
  resumed.load_checkpoint(terra::read_checkpoint(path, "ledger").world);
  REQUIRE(original.run(500).ok());
  REQUIRE(resumed.run(500).ok());
  CHECK(resumed.state_hash() == original.state_hash());
  const auto a = original.energy()->lines(), b = resumed.energy()->lines();
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].first);
    CHECK(a[k].second == b[k].second);
  }
  // without the ledger the file has no account, and a World reading it keeps none
  desc.numerics.energy_ledger = false;
  dem::World quiet(desc, 1);
  terra::write_checkpoint(path, quiet.save_checkpoint(), "quiet");
  CHECK_FALSE(dem::io::Hdf5File::open_read(path).has("/energy"));
}
