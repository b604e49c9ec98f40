// The seal of an HDF5 file (io/sealed_file.hpp) and the atomic file it is written
// through (common/atomic_file.hpp).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/sealed_file.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

fs::path tmp(const std::string& name) { return fs::path(WHEELSOIL_TEST_TMP) / name; }

fs::path sealed_file(const std::string& name) {
  const fs::path path = tmp(name);
  {
    auto f = dem::io::Hdf5File::create(path);
    f.write("/values", std::vector<double>{1.0, 2.0, 3.0});
    f.write_attribute("/", "note", "sealed");
  }
  dem::io::seal_file(path, "test", "identity 1");
  return path;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("a sealed file names its kind and identity, and HDF5 reads it as before", "[io][seal]") {
  const fs::path path = sealed_file("sealed.h5");
  const dem::io::Seal seal = dem::io::verify_seal(path, "test");
  CHECK(seal.identity == "identity 1");
  CHECK(seal.bytes + dem::io::kSealBytes == fs::file_size(path));
  CHECK(dem::io::Hdf5File::open_read(path).read<double>("/values") == std::vector<double>{1.0, 2.0, 3.0});
  CHECK_THROWS_WITH(dem::io::verify_seal(path, "bed"), Contains("a test file, not a bed file"));
  CHECK_THROWS_WITH(dem::io::seal_file(path, "test", "again"), Contains("sealed already"));
}

TEST_CASE("any change to a sealed file is found before HDF5 reads it", "[io][seal]") {
  const fs::path path = sealed_file("damaged.h5");
  const std::string genuine = bytes_of(path);
  SECTION("an attribute rewritten") {
    dem::io::Hdf5File::open_rw(path).write_attribute("/", "note", "edited");
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("damaged or edited") && Contains(path.string()));
  }
  SECTION("one bit of the data flipped") {
    std::string b = genuine;
    b[b.size() - 1] = static_cast<char>(b.back() ^ 1);
    std::ofstream(path, std::ios::binary) << b;
    CHECK_THROWS_AS(dem::io::verify_seal(path, "test"), wheelsoil::IntegrityError);
  }
  SECTION("truncated, extended, emptied, unsealed") {
    fs::resize_file(path, genuine.size() - 1);
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("truncated"));
    std::ofstream(path, std::ios::binary) << genuine << "tail";
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("extended"));
    std::ofstream(path, std::ios::binary) << "";
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("truncated"));
    {
      auto f = dem::io::Hdf5File::create(path);  // made, never sealed: a writer from before seals
      f.write_attribute("/", "note", "old");
    }
    CHECK_FALSE(dem::io::is_sealed(path));
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("not a sealed wheelsoil file"));
  }
  SECTION("missing") {
    fs::remove(path);
    CHECK_THROWS_WITH(dem::io::verify_seal(path, "test"), Contains("cannot open"));
  }
}

TEST_CASE("an atomic file appears whole on commit, or not at all", "[io][atomic]") {
  const fs::path path = tmp("atomic.txt");
  fs::remove(path);
  for (int n = 1; n <= 10; ++n) fs::remove(path.string() + ".damaged." + std::to_string(n));  // an earlier run's
  {
    wheelsoil::AtomicFile out(path);
    std::ofstream(out.temp_path()) << "half";
    CHECK_FALSE(fs::exists(path));
  }  // never committed: the temporary is gone and nothing was published
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(path.string() + ".partial." + std::to_string(::getpid())));
  wheelsoil::write_file_atomically(path, "whole\n");
  CHECK(bytes_of(path) == "whole\n");
  // a writer killed before its commit left a temporary; the next writer removes it
  const fs::path stale = path.string() + ".partial.4194999";
  std::ofstream(stale) << "torn";
  wheelsoil::write_file_atomically(path, "again\n");
  CHECK_FALSE(fs::exists(stale));
  CHECK(bytes_of(path) == "again\n");
  CHECK_THROWS_AS(wheelsoil::write_file_atomically(tmp("no/such/folder/x.txt"), "x"), wheelsoil::Error);
  // set aside: the damaged file keeps its bytes under a new name, the next one numbers on
  const fs::path first = wheelsoil::set_aside(path);
  CHECK(first == path.string() + ".damaged.1");
  wheelsoil::write_file_atomically(path, "third\n");
  CHECK(wheelsoil::set_aside(path) == path.string() + ".damaged.2");
  CHECK(bytes_of(first) == "again\n");
}
