// Snapshots: HDF5 datasets with the right shapes and values, and XDMF that is
// well-formed and points at them with the right dimensions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../engine/scene_fixtures.hpp"
#include "dem/world.hpp"
#include "io/hdf5_file.hpp"
#include "terra/snapshot.hpp"

using Catch::Matchers::Contains;
using dem::Vec3;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(WHEELSOIL_TEST_TMP) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

// A minimal well-formedness check: every tag closes in order, quotes pair up
// inside tags, one root element. Enough to catch a generator's slips.
bool well_formed_xml(const std::string& xml) {
  std::vector<std::string> open;
  int roots = 0;
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return false;
    if (tag.front() == '?') continue;  // the declaration
    const bool closing = tag.front() == '/';
    const bool self_closing = tag.back() == '/';
    const std::string body = closing ? tag.substr(1) : tag;
    const std::string name = body.substr(0, body.find_first_of(" /\n"));
    if (closing) {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else {
      if (open.empty()) ++roots;
      if (!self_closing) open.push_back(name);
    }
    at = end;
  }
  return open.empty() && roots == 1;
}

// 9 free spheres, 1 frozen, and a 3-member body named "wheel", moving a little.
dem::World small_world() {
  dem::SceneDesc d = fixtures::soil_scene(fixtures::elastic_law());
  for (int i = 0; i < 10; ++i) {
    dem::SphereDesc s;
    s.position = Vec3(-0.08 + 0.018 * i, 0.0, -0.05);
    s.velocity = Vec3(0.0, 0.01 * i, 0.0);
    s.radius = 4e-3 + 1e-4 * i;
    s.frozen = i == 9;
    d.spheres.push_back(s);
  }
  dem::BodyDesc wheel;
  wheel.name = "wheel";
  for (int k = 0; k < 3; ++k) {
    wheel.member_positions.push_back(Vec3(0.01 * (k - 1), 0.0, 0.05));
    wheel.member_radii.push_back(3e-3);
  }
  wheel.mass = 0.1;
  wheel.center_of_mass = Vec3(0.0, 0.0, 0.05);
  wheel.inertia = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
  wheel.velocity = Vec3(0.2, 0.0, 0.0);
  wheel.spin = Vec3(0.0, 3.0, 0.0);
  d.bodies.push_back(wheel);
  dem::World world(d, 1);
  REQUIRE(world.run(20).ok());
  world.sync_all_members();
  return world;
}

}  // namespace

TEST_CASE("a snapshot holds every particle and the wheel pose", "[snapshot]") {
  const dem::World world = small_world();
  const dem::State& state = world.state();
  const auto dir = temp_dir("snapshot_single");
  std::filesystem::create_directories(dir / "data");
  terra::SnapshotOptions options;
  options.velocity_vectors = true;
  terra::write_snapshot((dir / "data" / "snap.h5").string(), (dir / "snap.xdmf").string(),
                        world.scene(), state, 0.125, options);

  const dem::io::Hdf5File file = dem::io::Hdf5File::open_read(dir / "data" / "snap.h5");
  const auto position = file.read_matrix<double>("particles/position");
  REQUIRE(position.rows == 13);
  REQUIRE(position.cols == 3);
  for (std::size_t i = 0; i < 13; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      CHECK(position.data[3 * i + c] == state.position[i][static_cast<Eigen::Index>(c)]);
    }
  }
  CHECK(file.read<double>("particles/radius") == world.scene().radius);
  const std::vector<std::int32_t> kind = file.read<std::int32_t>("particles/kind");
  CHECK(kind == std::vector<std::int32_t>{0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 2, 2});
  const std::vector<double> speed = file.read<double>("particles/speed");
  const std::vector<double> elevation = file.read<double>("particles/elevation");
  REQUIRE(speed.size() == 13);
  for (std::size_t i = 0; i < 13; ++i) {
    CHECK(speed[i] == state.velocity[i].norm());
    CHECK(elevation[i] == state.position[i].z());
  }
  CHECK(speed[5] > 0.0);
  CHECK(file.read_matrix<double>("particles/velocity").rows == 13);

  const auto orientation = file.read_matrix<double>("bodies/orientation");
  REQUIRE(orientation.rows == 1);
  REQUIRE(orientation.cols == 4);
  const dem::Quat& q = state.bodies[0].orientation;
  CHECK(orientation.data == std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  CHECK(q.angularDistance(dem::Quat::Identity()) > 1e-6);  // it did turn: order matters
  const auto body_position = file.read_matrix<double>("bodies/position");
  CHECK(body_position.data[0] == state.bodies[0].position.x());
  CHECK(file.read_attribute<std::string>("bodies", "names") == "wheel");
  CHECK(file.read_attribute<double>("/", "time") == 0.125);
  CHECK(file.read_attribute<std::int64_t>("/", "particles") == 13);

  const std::string xdmf = read_text(dir / "snap.xdmf");
  CHECK(well_formed_xml(xdmf));
  CHECK_THAT(xdmf, Contains("<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">"));
  CHECK_THAT(xdmf, Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"13\""));
  CHECK_THAT(xdmf, Contains("GeometryType=\"XYZ\""));
  CHECK_THAT(xdmf, Contains("Dimensions=\"13 3\" NumberType=\"Float\" Precision=\"8\" "
                            "Format=\"HDF\">data/snap.h5:/particles/position</DataItem>"));
  CHECK_THAT(xdmf, Contains("Dimensions=\"13\" NumberType=\"Int\" Precision=\"4\" "
                            "Format=\"HDF\">data/snap.h5:/particles/kind</DataItem>"));
  for (const char* name : {"radius", "kind", "speed", "elevation", "velocity"}) {
    CHECK_THAT(xdmf, Contains(std::string("<Attribute Name=\"") + name + "\""));
  }
  CHECK_THAT(xdmf, Contains("<Time Value=\"0.125\"/>"));
}

TEST_CASE("a snapshot series indexes every snapshot so far with its time", "[snapshot]") {
  dem::World world = small_world();
  const auto dir = temp_dir("snapshot_series");
  terra::SnapshotSeries series(dir, "run");
  const std::vector<double> times{0.0, 0.001, 0.0025};
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::filesystem::path written = series.append(world.scene(), world.state(), times[k]);
    CHECK(std::filesystem::exists(written));
    // After each append the index is complete: a running simulation is viewable.
    const std::string index = read_text(series.index_path());
    CHECK(well_formed_xml(index));
    CHECK(count_of(index, "<Grid Name=\"run_") == k + 1);
    REQUIRE(world.run(5).ok());
    world.sync_all_members();
  }
  CHECK(series.size() == 3);
  CHECK(series.index_path() == dir / "run.xdmf");
  CHECK_FALSE(std::filesystem::exists(dir / "run.xdmf.tmp"));

  const std::string index = read_text(series.index_path());
  CHECK_THAT(index, Contains("GridType=\"Collection\" CollectionType=\"Temporal\""));
  CHECK_THAT(index, Contains("<Time Value=\"0\"/>"));
  CHECK_THAT(index, Contains("<Time Value=\"0.001\"/>"));
  CHECK_THAT(index, Contains("<Time Value=\"0.0025000000000000001\"/>"));  // %.17g
  for (const char* name : {"run_000000.h5", "run_000001.h5", "run_000002.h5"}) {
    CHECK_THAT(index, Contains(std::string(">") + name + ":/particles/position<"));
    CHECK(std::filesystem::exists(dir / name));
  }
  CHECK(count_of(index, "Dimensions=\"13 3\"") == 3);
  CHECK(count_of(index, "velocity") == 0);  // off by default

  // Each snapshot file holds its own state: the spheres moved between them.
  const auto first = dem::io::Hdf5File::open_read(dir / "run_000000.h5");
  const auto last = dem::io::Hdf5File::open_read(dir / "run_000002.h5");
  CHECK(first.read_attribute<double>("/", "time") == 0.0);
  CHECK(last.read_attribute<double>("/", "time") == 0.0025);
  CHECK(first.read_matrix<double>("particles/position").data !=
        last.read_matrix<double>("particles/position").data);
}
