#include <hdf5.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"

using Catch::Matchers::Contains;
using dem::io::Compression;
using dem::io::Hdf5Error;
using dem::io::Hdf5File;

namespace {

// A fresh path per test: ctest runs test cases in parallel processes.
std::filesystem::path temp_file(const std::string& name) {
  const std::filesystem::path dir = WHEELSOIL_TEST_TMP;
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / name);
  return dir / name;
}

template <class Action>
std::string hdf5_error_from(Action&& action) {
  try {
    action();
  } catch (const Hdf5Error& e) {
    return e.what();
  }
  FAIL("expected dem::io::Hdf5Error");
  return {};
}

// Extremes catch narrowing and sign mistakes in the type mapping.
template <class T>
std::vector<T> extreme_values() {
  using Limits = std::numeric_limits<T>;
  return {Limits::lowest(), Limits::min(), T{0}, T{1}, static_cast<T>(42), Limits::max()};
}

}  // namespace

TEMPLATE_TEST_CASE("every numeric vector type round trips exactly", "[hdf5]", double, float,
                   std::int32_t, std::int64_t, std::uint8_t) {
  const auto path = temp_file("roundtrip_" + std::to_string(sizeof(TestType)) +
                              (std::numeric_limits<TestType>::is_integer ? "i" : "f") + ".h5");
  const std::vector<TestType> values = extreme_values<TestType>();
  {
    Hdf5File file = Hdf5File::create(path);
    file.write("deep/nested/group/values", values);
    file.write("empty", std::vector<TestType>{});
  }
  const Hdf5File file = Hdf5File::open_read(path);
  CHECK(file.read<TestType>("deep/nested/group/values") == values);
  CHECK(file.read<TestType>("/deep/nested/group/values") == values);  // absolute names too
  CHECK(file.read<TestType>("empty").empty());
}

TEST_CASE("matrices round trip with their shape", "[hdf5]") {
  const auto path = temp_file("matrix.h5");
  const std::vector<double> positions{0.1, 0.2, 0.3, -1e-300, 1e300, 7.0};
  const std::vector<std::int32_t> ids{1, 2, 3, 4, 5, 6};
  {
    Hdf5File file = Hdf5File::create(path);
    file.write_matrix("bed/positions", positions, 2, 3);
    file.write_matrix("bed/ids", ids, 3, 2);
  }
  const Hdf5File file = Hdf5File::open_read(path);
  const auto read_positions = file.read_matrix<double>("bed/positions");
  CHECK(read_positions.rows == 2);
  CHECK(read_positions.cols == 3);
  CHECK(read_positions.data == positions);
  const auto read_ids = file.read_matrix<std::int32_t>("bed/ids");
  CHECK(read_ids.rows == 3);
  CHECK(read_ids.cols == 2);
  CHECK(read_ids.data == ids);
}

TEST_CASE("compressed datasets round trip and take less space", "[hdf5]") {
  const std::vector<double> zeros(200'000, 0.0);
  const auto plain_path = temp_file("plain.h5");
  const auto packed_path = temp_file("packed.h5");
  Hdf5File::create(plain_path).write_matrix("m", zeros, 100'000, 2);
  Hdf5File::create(packed_path)
      .write_matrix("m", zeros, 100'000, 2, Compression{.deflate_level = 6, .chunk_rows = 4096});

  CHECK(Hdf5File::open_read(packed_path).read_matrix<double>("m").data == zeros);
  CHECK(std::filesystem::file_size(packed_path) * 10 < std::filesystem::file_size(plain_path));
}

TEST_CASE("attributes on the file, a group and a dataset round trip and can be replaced",
          "[hdf5]") {
  const auto path = temp_file("attributes.h5");
  {
    Hdf5File file = Hdf5File::create(path);
    file.write("run/force", std::vector<double>{1.0});
    file.write_attribute("/", "engine", "0.1.0");
    file.write_attribute("/", "empty", "");
    file.write_attribute("run", "label", "größe 10 µm");  // UTF-8 kept byte for byte
    file.write_attribute("run", "slip", 0.1);
    file.write_attribute("run/force", "seed", std::numeric_limits<std::int64_t>::min());
    file.write_attribute("run/force", "steps", 3);  // a plain int is stored as int64
    file.write_attribute("run", "slip", 0.25);      // replaces
  }
  const Hdf5File file = Hdf5File::open_read(path);
  CHECK(file.read_attribute<std::string>("/", "engine") == "0.1.0");
  CHECK(file.read_attribute<std::string>("/", "empty").empty());
  CHECK(file.read_attribute<std::string>("run", "label") == "größe 10 µm");
  CHECK(file.read_attribute<double>("run", "slip") == 0.25);
  CHECK(file.read_attribute<std::int64_t>("run/force", "seed") ==
        std::numeric_limits<std::int64_t>::min());
  CHECK(file.read_attribute<std::int64_t>("run/force", "steps") == 3);
  CHECK(file.has_attribute("run", "slip"));
  CHECK_FALSE(file.has_attribute("run", "missing"));
  CHECK_FALSE(file.has_attribute("no/such/object", "slip"));
}

TEST_CASE("appendable datasets grow row by row and continue after reopening", "[hdf5]") {
  const auto path = temp_file("appendable.h5");
  {
    Hdf5File file = Hdf5File::create(path);
    auto force = file.create_appendable<double>("series/force", 3, Compression{.deflate_level = 1});
    for (int step = 0; step < 5; ++step) {
      const double t = step;
      force.append_row(std::array{t, t + 0.5, -t});
    }
    force.append_rows(std::vector<double>{10, 11, 12, 13, 14, 15});
    CHECK(force.rows() == 7);
    CHECK_THROWS_WITH(force.append_row(std::array{1.0, 2.0}),
                      Contains("'series/force'") && Contains("width 3"));
    CHECK_THROWS_WITH(force.append_rows(std::vector<double>{1, 2, 3, 4}),
                      Contains("whole rows of width 3"));

    auto time = file.create_appendable<std::int64_t>("series/step", 0);
    time.append(1);
    time.append(2);
    CHECK(time.width() == 1);
  }
  {
    Hdf5File file = Hdf5File::open_rw(path);
    auto time = file.open_appendable<std::int64_t>("series/step");
    CHECK(time.rows() == 2);
    time.append(3);
  }
  const Hdf5File file = Hdf5File::open_read(path);
  const auto force = file.read_matrix<double>("series/force");
  REQUIRE(force.rows == 7);
  REQUIRE(force.cols == 3);
  CHECK(std::vector<double>(force.data.begin() + 9, force.data.begin() + 12) ==
        std::vector<double>{3.0, 3.5, -3.0});
  CHECK(std::vector<double>(force.data.end() - 3, force.data.end()) ==
        std::vector<double>{13, 14, 15});
  CHECK(file.read<std::int64_t>("series/step") == std::vector<std::int64_t>{1, 2, 3});
}

TEST_CASE("has() and children() see nested groups", "[hdf5]") {
  const auto path = temp_file("names.h5");
  Hdf5File file = Hdf5File::create(path);
  file.write("b/x", std::vector<std::uint8_t>{1});
  file.write("b/y/z", std::vector<std::uint8_t>{2});
  file.write("a", std::vector<float>{3.0F});

  CHECK(file.has("/"));
  CHECK(file.has("b/y"));
  CHECK(file.has("/b/y/z"));
  CHECK_FALSE(file.has("b/missing/z"));  // a missing intermediate group is "no", not an error
  CHECK_FALSE(file.has("a/below_a_dataset"));
  CHECK(file.children() == std::vector<std::string>{"a", "b"});
  CHECK(file.children("b") == std::vector<std::string>{"x", "y"});
}

TEST_CASE("create() truncates an existing file", "[hdf5]") {
  const auto path = temp_file("truncate.h5");
  Hdf5File::create(path).write("old", std::vector<double>{1.0});
  CHECK_FALSE(Hdf5File::create(path).has("old"));
}

TEST_CASE("errors name the file, the object and what failed", "[hdf5]") {
  const auto path = temp_file("errors.h5");
  {
    Hdf5File file = Hdf5File::create(path);
    file.write("bed/radii", std::vector<double>{0.001, 0.002});
    file.write_matrix("bed/positions", std::vector<double>(6, 0.0), 2, 3);
    file.write_attribute("bed", "count", 2);
  }
  const std::string p = path.string();

  SECTION("missing file") {
    const auto missing = temp_file("does_not_exist.h5");
    CHECK_THAT(hdf5_error_from([&] { (void)Hdf5File::open_read(missing); }),
               Contains(missing.string()) && Contains("no such file"));
  }
  SECTION("missing dataset") {
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<double>("bed/velocities"); }),
               Contains(p) && Contains("'bed/velocities'") && Contains("no such dataset"));
  }
  SECTION("wrong element type") {
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<std::int32_t>("bed/radii"); }),
               Contains(p) && Contains("'bed/radii'") && Contains("holds double, read as int32"));
  }
  SECTION("wrong rank") {
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<double>("bed/positions"); }),
               Contains("'bed/positions'") && Contains("rank 2, read as rank 1"));
    CHECK_THAT(hdf5_error_from([&] { (void)file.read_matrix<double>("bed/radii"); }),
               Contains("'bed/radii'") && Contains("rank 1, read as rank 2"));
  }
  SECTION("a foreign type of the right size but the wrong sign") {
    {  // written with the C API: the wrapper itself cannot write uint32
      const hid_t raw = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      const hsize_t count = 2;
      const hid_t space = H5Screate_simple(1, &count, nullptr);
      const hid_t dataset =
          H5Dcreate2(raw, "counts", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      REQUIRE(dataset >= 0);
      H5Dclose(dataset);
      H5Sclose(space);
      H5Fclose(raw);
    }
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<std::int32_t>("counts"); }),
               Contains("'counts'") && Contains("holds 4-byte unsigned integer, read as int32"));
  }
  SECTION("an extent the file does not hold is refused before it is allocated") {
    {  // a chunked dataset of 10^11 doubles, none written: a valid file whose header a
       // reader must not trust with an 800 GB allocation
      const hid_t raw = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      const hsize_t count = 100000000000ULL, unlimited = H5S_UNLIMITED, chunk = 1024;
      const hid_t space = H5Screate_simple(1, &count, &unlimited);
      const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(plist, 1, &chunk);
      const hid_t dataset = H5Dcreate2(raw, "huge", H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
      REQUIRE(dataset >= 0);
      H5Dclose(dataset);
      H5Pclose(plist);
      H5Sclose(space);
      H5Fclose(raw);
    }
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<double>("huge"); }),
               Contains("'huge'") && Contains("declares 800000000000 bytes of values but the file holds 0"));
    CHECK(file.read<double>("bed/radii").size() == 2);  // what the file holds is read as before
    CHECK(file.read_matrix<double>("bed/positions").rows == 2);
  }
  SECTION("a group is not a dataset") {
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.read<double>("bed"); }),
               Contains("'bed'") && Contains("not a dataset"));
  }
  SECTION("fixed datasets are not appendable") {
    Hdf5File file = Hdf5File::open_rw(path);
    CHECK_THAT(hdf5_error_from([&] { (void)file.open_appendable<double>("bed/radii"); }),
               Contains("'bed/radii'") && Contains("not appendable"));
  }
  SECTION("writing an existing name or a mis-sized matrix") {
    Hdf5File file = Hdf5File::open_rw(path);
    CHECK_THAT(hdf5_error_from([&] { file.write("bed/radii", std::vector<double>{1.0}); }),
               Contains("'bed/radii'") && Contains("already exists"));
    CHECK_THAT(hdf5_error_from([&] { file.write_matrix("m", std::vector<double>(5), 2, 3); }),
               Contains("'m'") && Contains("5 values given for a 2x3 matrix"));
  }
  SECTION("attributes: missing, wrong type, missing object") {
    const Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(
        hdf5_error_from([&] { (void)file.read_attribute<double>("bed", "density"); }),
        Contains(p) && Contains("attribute 'density' of 'bed'") && Contains("no such attribute"));
    CHECK_THAT(hdf5_error_from([&] { (void)file.read_attribute<double>("bed", "count"); }),
               Contains("attribute 'count' of 'bed'") && Contains("holds int64, read as double"));
    CHECK_THAT(hdf5_error_from([&] { (void)file.read_attribute<std::string>("bed", "count"); }),
               Contains("holds int64, read as string"));
    CHECK_THAT(hdf5_error_from([&] { (void)file.read_attribute<std::int64_t>("nope", "count"); }),
               Contains("'nope'") && Contains("no such object"));
  }
  SECTION("a file opened for reading refuses writes, with HDF5's own reason") {
    Hdf5File file = Hdf5File::open_read(path);
    CHECK_THAT(hdf5_error_from([&] { file.write("bed/new", std::vector<double>{1.0}); }),
               Contains(p) && Contains("'bed/new'") && Contains("cannot create dataset") &&
                   Contains("(HDF5: "));
  }
  SECTION("not an HDF5 file") {
    const auto text = temp_file("not_hdf5.h5");
    { std::ofstream(text) << "plain text\n"; }
    CHECK_THAT(hdf5_error_from([&] { (void)Hdf5File::open_read(text); }),
               Contains(text.string()) && Contains("cannot open file for reading"));
  }
}
