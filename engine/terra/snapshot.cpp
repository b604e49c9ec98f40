#include "terra/snapshot.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.hpp"
#include "dem/sleeping.hpp"
#include "io/hdf5_file.hpp"

namespace terra {

namespace {

// Round-trip precision, so the time ParaView shows is the time written.
std::string format_double(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

ParticleKind kind_of(const dem::Scene& scene, const dem::State& state, int i) {
  if (scene.body[i] >= 0) return ParticleKind::wheel_member;
  const dem::Motion m = state.motion[i];  // asleep: soil
  return m == dem::Motion::kFrozen || m == dem::Motion::kRetired ? ParticleKind::frozen : ParticleKind::free_soil;
}

std::vector<double> flattened(const std::vector<dem::Vec3>& vectors) {
  std::vector<double> out;
  out.reserve(3 * vectors.size());
  for (const dem::Vec3& v : vectors) out.insert(out.end(), {v.x(), v.y(), v.z()});
  return out;
}

void write_snapshot_content(const std::filesystem::path& path, const dem::Scene& scene, const dem::State& state,
                            double time, const SnapshotOptions& options, std::size_t n);

// Writes the particle and body data of one snapshot; returns the particle count.
std::size_t write_snapshot_h5(const std::filesystem::path& path, const dem::Scene& scene,
                              const dem::State& state, double time,
                              const SnapshotOptions& options) {
  const std::size_t n = state.position.size();
  if (scene.radius.size() != n || state.velocity.size() != n || state.motion.size() != n) {
    throw std::runtime_error("write_snapshot(" + path.string() + "): scene has " +
                             std::to_string(scene.radius.size()) + " particles, state " +
                             std::to_string(n) + " positions and " +
                             std::to_string(state.velocity.size()) + " velocities");
  }
  // a reader (ParaView following the index) never sees half a snapshot
  wheelsoil::AtomicFile out(path);
  write_snapshot_content(out.temp_path(), scene, state, time, options, n);
  out.commit();
  return n;
}

void write_snapshot_content(const std::filesystem::path& path, const dem::Scene& scene, const dem::State& state,
                            double time, const SnapshotOptions& options, std::size_t n) {
  std::vector<std::int32_t> kind(n);
  std::vector<double> speed(n), elevation(n);
  for (std::size_t i = 0; i < n; ++i) {
    kind[i] = static_cast<std::int32_t>(kind_of(scene, state, static_cast<int>(i)));
    speed[i] = state.velocity[i].norm();
    elevation[i] = state.position[i].z();
  }
  const dem::io::Compression compression{options.deflate_level, 0};
  dem::io::Hdf5File file = dem::io::Hdf5File::create(path);
  file.write_matrix("particles/position", flattened(state.position), n, 3, compression);
  file.write("particles/radius", scene.radius, compression);
  file.write("particles/kind", kind, compression);
  file.write("particles/speed", speed, compression);
  file.write("particles/elevation", elevation, compression);
  if (options.velocity_vectors) {
    file.write_matrix("particles/velocity", flattened(state.velocity), n, 3, compression);
  }
  file.write_attribute("particles", "kind_values", "0 free soil, 1 frozen, 2 wheel member");

  const std::size_t bodies = state.bodies.size();
  if (bodies > 0) {
    std::vector<dem::Vec3> position, velocity, spin;
    std::vector<double> orientation;
    std::string names;
    for (std::size_t b = 0; b < bodies; ++b) {
      const dem::BodyState& body = state.bodies[b];
      position.push_back(body.position);
      velocity.push_back(body.velocity);
      spin.push_back(body.spin);
      const dem::Quat& q = body.orientation;
      orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
      if (b > 0) names += ',';
      if (b < scene.bodies.size()) names += scene.bodies[b].name;
    }
    file.write_matrix("bodies/position", flattened(position), bodies, 3);
    file.write_matrix("bodies/velocity", flattened(velocity), bodies, 3);
    file.write_matrix("bodies/spin", flattened(spin), bodies, 3);
    file.write_matrix("bodies/orientation", orientation, bodies, 4);
    file.write_attribute("bodies", "names", names);
    file.write_attribute("bodies/orientation", "order", "w x y z (body -> world)");
  }
  file.write_attribute("/", "time", time);
  file.write_attribute("/", "step", state.step);
  file.write_attribute("/", "particles", static_cast<std::int64_t>(n));
  file.write_attribute("/", "spheres", scene.sphere_count);
  file.write_attribute("/", "bodies", static_cast<std::int64_t>(bodies));
  file.close();
}

std::string data_item(const std::string& h5_ref, const std::string& dataset,
                      const std::string& dimensions, const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + dimensions + "\" NumberType=\"" + number_type +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" +
         xml_escaped(h5_ref) + ":" + dataset + "</DataItem>";
}

std::string attribute(const std::string& pad, const std::string& name, const char* type,
                      const std::string& item) {
  return pad + "<Attribute Name=\"" + name + "\" AttributeType=\"" + type +
         "\" Center=\"Node\">\n" + pad + "  " + item + "\n" + pad + "</Attribute>\n";
}

// One Uniform grid: N unconnected vertices with their attributes.
std::string uniform_grid(const std::string& pad, const std::string& name,
                         const std::string& h5_ref, double time, std::size_t n,
                         bool velocity_vectors) {
  const std::string count = std::to_string(n);
  const std::string in = pad + "  ";
  std::string xml = pad + "<Grid Name=\"" + xml_escaped(name) + "\" GridType=\"Uniform\">\n";
  xml += in + "<Time Value=\"" + format_double(time) + "\"/>\n";
  xml += in + "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + count +
         "\" NodesPerElement=\"1\"/>\n";
  xml += in + "<Geometry GeometryType=\"XYZ\">\n" + in + "  " +
         data_item(h5_ref, "/particles/position", count + " 3", "Float", 8) + "\n" + in +
         "</Geometry>\n";
  xml += attribute(in, "radius", "Scalar",
                   data_item(h5_ref, "/particles/radius", count, "Float", 8));
  xml += attribute(in, "kind", "Scalar", data_item(h5_ref, "/particles/kind", count, "Int", 4));
  xml += attribute(in, "speed", "Scalar",
                   data_item(h5_ref, "/particles/speed", count, "Float", 8));
  xml += attribute(in, "elevation", "Scalar",
                   data_item(h5_ref, "/particles/elevation", count, "Float", 8));
  if (velocity_vectors) {
    xml += attribute(in, "velocity", "Vector",
                     data_item(h5_ref, "/particles/velocity", count + " 3", "Float", 8));
  }
  return xml + pad + "</Grid>\n";
}

std::string xdmf_document(const std::string& grids) {
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
         "  <Domain>\n" +
         grids + "  </Domain>\n</Xdmf>\n";
}

// a reader never sees half an index
using wheelsoil::write_file_atomically;

// How the XDMF at xdmf_path names h5_path: relative to its folder when possible.
std::string reference_from(const std::filesystem::path& xdmf_path,
                           const std::filesystem::path& h5_path) {
  const std::filesystem::path h5 = std::filesystem::absolute(h5_path).lexically_normal();
  const std::filesystem::path folder =
      std::filesystem::absolute(xdmf_path).lexically_normal().parent_path();
  const std::filesystem::path relative = h5.lexically_relative(folder);
  return (relative.empty() ? h5 : relative).generic_string();
}

}  // namespace

void write_snapshot(const std::string& h5_path, const std::string& xdmf_path,
                    const dem::Scene& scene, const dem::State& state, double time,
                    const SnapshotOptions& options) {
  const std::size_t n = write_snapshot_h5(h5_path, scene, state, time, options);
  const std::string grid = uniform_grid("    ", "particles", reference_from(xdmf_path, h5_path),
                                        time, n, options.velocity_vectors);
  write_file_atomically(xdmf_path, xdmf_document(grid));
}

SnapshotSeries::SnapshotSeries(std::filesystem::path directory, std::string stem,
                               SnapshotOptions options)
    : directory_(std::move(directory)),
      stem_(std::move(stem)),
      options_(options),
      index_path_(directory_ / (stem_ + ".xdmf")) {
  std::filesystem::create_directories(directory_);
}

std::string SnapshotSeries::file_name(std::size_t number) const {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%06zu", number);
  return stem_ + "_" + digits + ".h5";
}

std::filesystem::path SnapshotSeries::append(const dem::Scene& scene, const dem::State& state,
                                             double time) {
  const std::string name = file_name(entries_.size());
  const std::filesystem::path path = directory_ / name;
  const std::size_t n = write_snapshot_h5(path, scene, state, time, options_);
  entries_.push_back({name, time, n});
  write_index();
  return path;
}

void SnapshotSeries::resume(const std::vector<double>& times) {
  std::vector<Entry> entries;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string name = file_name(k);
    const std::filesystem::path path = directory_ / name;
    if (!std::filesystem::exists(path))
      throw std::runtime_error("cannot resume the snapshot series in " + directory_.string() + ": " +
                               name + " is missing");
    const dem::io::Hdf5File file = dem::io::Hdf5File::open_read(path);
    const double time = file.read_attribute<double>("/", "time");
    if (time != times[k])
      throw std::runtime_error("cannot resume the snapshot series in " + directory_.string() + ": " +
                               name + " is of time " + format_double(time) + ", not " +
                               format_double(times[k]));
    entries.push_back({name, time, static_cast<std::size_t>(file.read_attribute<std::int64_t>("/", "particles"))});
  }
  entries_ = std::move(entries);
  write_index();
}

std::vector<double> SnapshotSeries::times() const {
  std::vector<double> out;
  for (const Entry& e : entries_) out.push_back(e.time);
  return out;
}

void SnapshotSeries::write_index() const {
  std::string grids =
      "    <Grid Name=\"" + xml_escaped(stem_) +
      "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_) {
    grids += uniform_grid("      ", e.h5_name.substr(0, e.h5_name.size() - 3), e.h5_name, e.time,
                          e.particles, options_.velocity_vectors);
  }
  grids += "    </Grid>\n";
  write_file_atomically(index_path_, xdmf_document(grids));
}

}  // namespace terra
