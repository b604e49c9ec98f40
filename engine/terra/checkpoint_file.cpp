#include "terra/checkpoint_file.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.hpp"
#include "dem/version.hpp"
#include "io/hdf5_file.hpp"
#include "io/sealed_file.hpp"

namespace terra {

namespace {

using dem::io::Hdf5File;

// 2: what each sphere does as one motion code per particle, and the histories from the
// State (1 listed retired and sleeping spheres instead; it is refused, naming both)
constexpr const char* kFormat = "wheelsoil dem checkpoint 2";
constexpr std::string_view kSealKind = "checkpoint";

using ParticleVectors = std::vector<dem::Vec3> dem::State::*;
const std::pair<const char*, ParticleVectors> kParticleVectors[] = {
    {"position", &dem::State::position}, {"velocity", &dem::State::velocity},
    {"spin", &dem::State::spin},         {"force", &dem::State::force},
    {"torque", &dem::State::torque},
};

using BodyVector = dem::Vec3 dem::BodyState::*;
const std::pair<const char*, BodyVector> kBodyVectors[] = {
    {"position", &dem::BodyState::position},
    {"velocity", &dem::BodyState::velocity},
    {"spin", &dem::BodyState::spin},
    {"angular_momentum", &dem::BodyState::angular_momentum},
    {"force", &dem::BodyState::force},
    {"torque", &dem::BodyState::torque},
    {"contact_force", &dem::BodyState::contact_force},
    {"contact_torque", &dem::BodyState::contact_torque},
    {"external_force", &dem::BodyState::external_force},
    {"external_torque", &dem::BodyState::external_torque},
};

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// n x 3 and n x 4 (w x y z) row-major doubles
std::vector<double> flat(const std::vector<dem::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const dem::Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}
std::vector<double> flat(const std::vector<dem::Quat>& v) {
  std::vector<double> out;
  out.reserve(4 * v.size());
  for (const dem::Quat& q : v) out.insert(out.end(), {q.w(), q.x(), q.y(), q.z()});
  return out;
}

void write_vectors(Hdf5File& f, const std::string& name, const std::vector<dem::Vec3>& v) {
  f.write_matrix(name, flat(v), v.size(), 3);
}
void write_quats(Hdf5File& f, const std::string& name, const std::vector<dem::Quat>& v) {
  f.write_matrix(name, flat(v), v.size(), 4);
}

template <class Field, class Get>
std::vector<Field> gather(const std::vector<dem::BodyState>& bodies, Get get) {
  std::vector<Field> out;
  for (const dem::BodyState& b : bodies) out.push_back(get(b));
  return out;
}

void write_pairs(Hdf5File& f, const std::string& group, const dem::CheckpointPairs& p,
                 const std::vector<dem::Vec3>& history) {
  f.write(group + "/particle", p.particle);
  f.write(group + "/partner", p.partner);
  f.write(group + "/image", p.image);
  write_vectors(f, group + "/shear", history);
}

// Reading, with every size checked against what the file says elsewhere.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path), file_(Hdf5File::open_read(path)) {}
  const Hdf5File& file() const { return file_; }

  [[noreturn]] void fail(const std::string& why) const {
    throw CheckpointError(path_.string() + ": not a usable checkpoint: " + why);
  }
  std::vector<dem::Vec3> vectors(const std::string& name, std::optional<std::size_t> rows) const {
    const auto m = read_rows(name, 3, rows);
    std::vector<dem::Vec3> out(m.rows);
    for (std::size_t r = 0; r < m.rows; ++r) out[r] = dem::Vec3(m.data[3 * r], m.data[3 * r + 1], m.data[3 * r + 2]);
    return out;
  }
  std::vector<dem::Quat> quats(const std::string& name, std::size_t rows) const {
    const auto m = read_rows(name, 4, rows);
    std::vector<dem::Quat> out;
    for (std::size_t r = 0; r < m.rows; ++r)
      out.emplace_back(m.data[4 * r], m.data[4 * r + 1], m.data[4 * r + 2], m.data[4 * r + 3]);
    return out;
  }
  template <class T>
  std::vector<T> values(const std::string& name, std::optional<std::size_t> rows) const {
    std::vector<T> v = file_.read<T>(name);
    if (rows && v.size() != *rows)
      fail("'" + name + "' has " + std::to_string(v.size()) + " entries, expected " + std::to_string(*rows));
    return v;
  }
  dem::CheckpointPairs pairs(const std::string& group, std::vector<dem::Vec3>& history) const {
    dem::CheckpointPairs p;
    p.partner = values<std::int32_t>(group + "/partner", std::nullopt);
    const std::size_t n = p.partner.size();
    p.particle = values<std::int32_t>(group + "/particle", n);
    p.image = values<std::uint8_t>(group + "/image", n);
    history = vectors(group + "/shear", n);
    return p;
  }
  template <class T>
  T attribute(const char* key) const { return file_.read_attribute<T>("/", key); }

 private:
  dem::io::Matrix<double> read_rows(const std::string& name, std::size_t cols,
                                    std::optional<std::size_t> rows) const {
    auto m = file_.read_matrix<double>(name);
    if (m.cols != cols || (rows && m.rows != *rows))
      fail("'" + name + "' is " + std::to_string(m.rows) + " x " + std::to_string(m.cols) + ", expected " +
           (rows ? std::to_string(*rows) : std::string("n")) + " x " + std::to_string(cols));
    return m;
  }
  std::filesystem::path path_;
  Hdf5File file_;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const dem::Checkpoint& c,
                      const std::string& fingerprint, const CheckpointExtras& extras) {
  for (const auto& [name, values] : extras)
    if (!valid_name(name))
      throw std::invalid_argument("checkpoint extra '" + name + "': names are letters, digits and '_'");
  const dem::State& st = c.state;
  wheelsoil::AtomicFile out(path);
  {
    Hdf5File f = Hdf5File::create(out.temp_path());
    for (const auto& [name, field] : kParticleVectors) write_vectors(f, std::string("/particles/") + name, st.*field);
    std::vector<std::uint8_t> motion(st.motion.size());
    std::transform(st.motion.begin(), st.motion.end(), motion.begin(),
                   [](dem::Motion m) { return static_cast<std::uint8_t>(m); });
    f.write("/particles/motion", motion);
    for (const auto& [name, field] : kBodyVectors)
      write_vectors(f, std::string("/bodies/") + name,
                    gather<dem::Vec3>(st.bodies, [member = field](const dem::BodyState& b) { return b.*member; }));
    write_quats(f, "/bodies/orientation",
                gather<dem::Quat>(st.bodies, [](const dem::BodyState& b) { return b.orientation; }));
    f.write("/bodies/contacts",
            gather<std::int32_t>(st.bodies, [](const dem::BodyState& b) { return b.contacts; }));
    write_vectors(f, "/bodies/reference_position", c.body_reference_position);
    write_quats(f, "/bodies/reference_orientation", c.body_reference_orientation);
    f.write("/bodies/last_contacts", c.contacts.body_contacts);
    std::vector<dem::Vec3> wall_point, wall_velocity;
    std::vector<double> normal_force, filtered_force;
    for (const dem::WallState& w : st.walls) {
      wall_point.push_back(w.point);
      wall_velocity.push_back(w.velocity);
      normal_force.push_back(w.normal_force);
      filtered_force.push_back(w.filtered_force);
    }
    write_vectors(f, "/walls/point", wall_point);
    write_vectors(f, "/walls/velocity", wall_velocity);
    f.write("/walls/normal_force", normal_force);
    f.write("/walls/filtered_force", filtered_force);
    write_vectors(f, "/walls/shear", st.history.walls);
    write_pairs(f, "/lists/spheres", c.sphere_pairs, st.history.sphere_pairs);
    write_pairs(f, "/lists/members", c.member_pairs, st.history.member_pairs);
    write_vectors(f, "/lists/reference_position", c.reference_position);
    const dem::SleepClocks& sleep = st.sleep;
    if (!sleep.still_time.empty()) {  // sleeping soil: only then
      f.write("/sleep/still_time", sleep.still_time);
      write_vectors(f, "/sleep/still_anchor", sleep.anchor);
      f.write("/sleep/tally", std::vector<double>{static_cast<double>(sleep.tally.fell_asleep),
                                                  static_cast<double>(sleep.tally.woke),
                                                  static_cast<double>(sleep.tally.checks),
                                                  sleep.tally.awake_fraction_sum});
    }
    if (st.energy.started) f.write("/energy/account", st.energy.values());  // the energy ledger: only when on
    for (const auto& [name, values] : extras) f.write("/extras/" + name, values);
    f.write_attribute("/", "fingerprint", fingerprint);
    f.write_attribute("/", "format", kFormat);
    f.write_attribute("/", "engine_version", dem::kEngineVersion);
    f.write_attribute("/", "sphere_count", c.sphere_count);
    f.write_attribute("/", "time", st.time);
    f.write_attribute("/", "step", st.step);
    f.write_attribute("/", "list_builds", c.list_builds);
    f.write_attribute("/", "contacts", c.contacts.contacts);
    f.write_attribute("/", "worst_overlap_ratio", c.contacts.worst_overlap_ratio);
    f.write_attribute("/", "worst_i", c.contacts.worst_i);
    f.write_attribute("/", "worst_j", c.contacts.worst_j);
    f.close();
  }
  dem::io::seal_file(out.temp_path(), kSealKind, fingerprint);
  out.commit();
}

namespace {
LoadedCheckpoint read_verified(const std::filesystem::path& path, const std::string& fingerprint);
}  // namespace

LoadedCheckpoint read_checkpoint(const std::filesystem::path& path, const std::string& fingerprint) {
  dem::io::Seal seal;
  try {
    seal = dem::io::verify_seal(path, kSealKind);
  } catch (const wheelsoil::IntegrityError& e) {
    throw CheckpointError(std::string(e.what()) + " (not resumed)");
  }
  if (seal.identity != fingerprint)
    throw CheckpointError(path.string() + ": checkpoint of another run: its fingerprint is '" + seal.identity +
                          "', this run's is '" + fingerprint + "'");
  try {
    return read_verified(path, fingerprint);
  } catch (const dem::io::Hdf5Error& e) {  // sealed, yet HDF5 cannot read it: a broken writer
    throw CheckpointError(std::string(e.what()) + " (a sealed checkpoint that HDF5 cannot read; not resumed)");
  }
}

namespace {

LoadedCheckpoint read_verified(const std::filesystem::path& path, const std::string& fingerprint) {
  const Reader in(path);
  const Hdf5File& f = in.file();
  if (!f.has_attribute("/", "format")) in.fail("no format attribute '" + std::string(kFormat) + "'");
  const std::string format = in.attribute<std::string>("format");
  if (format != kFormat) in.fail("its format is '" + format + "', this build reads '" + kFormat + "'");
  const std::string stored = in.attribute<std::string>("fingerprint");
  if (stored != fingerprint)
    throw CheckpointError(path.string() + ": checkpoint of another run: its fingerprint is '" + stored +
                          "', this run's is '" + fingerprint + "'");
  const std::string version = in.attribute<std::string>("engine_version");
  if (version != dem::kEngineVersion)
    throw CheckpointError(path.string() + ": checkpoint written by engine version " + version +
                          ", this is " + dem::kEngineVersion);

  LoadedCheckpoint out;
  dem::Checkpoint& c = out.world;
  dem::State& st = c.state;
  std::optional<std::size_t> particles;  // as many as the first dataset (positions) has
  for (const auto& [name, field] : kParticleVectors) {
    st.*field = in.vectors(std::string("/particles/") + name, particles);
    particles = (st.*field).size();
  }
  const std::vector<std::uint8_t> motion = in.values<std::uint8_t>("/particles/motion", particles);
  st.motion.resize(motion.size());
  for (std::size_t i = 0; i < motion.size(); ++i) {
    if (motion[i] > static_cast<std::uint8_t>(dem::Motion::kRetired))
      in.fail("particle " + std::to_string(i) + " has motion code " + std::to_string(motion[i]));
    st.motion[i] = static_cast<dem::Motion>(motion[i]);
  }
  st.contact_inv_mass.assign(motion.size(), 0.0);  // from the scene, when a World loads it
  std::optional<std::size_t> rows;
  for (const auto& [name, field] : kBodyVectors) {
    const std::vector<dem::Vec3> v = in.vectors(std::string("/bodies/") + name, rows);
    rows = v.size();
    st.bodies.resize(v.size());
    for (std::size_t b = 0; b < v.size(); ++b) st.bodies[b].*field = v[b];
  }
  const std::size_t bodies = st.bodies.size();
  const std::vector<dem::Quat> orientation = in.quats("/bodies/orientation", bodies);
  const std::vector<std::int32_t> body_contacts = in.values<std::int32_t>("/bodies/contacts", bodies);
  for (std::size_t b = 0; b < bodies; ++b) {
    st.bodies[b].orientation = orientation[b];
    st.bodies[b].contacts = body_contacts[b];
  }
  c.body_reference_position = in.vectors("/bodies/reference_position", bodies);
  c.body_reference_orientation = in.quats("/bodies/reference_orientation", bodies);
  c.contacts.body_contacts = in.values<std::int32_t>("/bodies/last_contacts", bodies);
  const std::vector<dem::Vec3> wall_point = in.vectors("/walls/point", std::nullopt);
  const std::size_t walls = wall_point.size();
  const std::vector<dem::Vec3> wall_velocity = in.vectors("/walls/velocity", walls);
  const std::vector<double> normal_force = in.values<double>("/walls/normal_force", walls);
  const std::vector<double> filtered_force = in.values<double>("/walls/filtered_force", walls);
  st.walls.resize(walls);
  for (std::size_t w = 0; w < walls; ++w)
    st.walls[w] = {wall_point[w], wall_velocity[w], normal_force[w], filtered_force[w]};
  c.sphere_count = static_cast<int>(in.attribute<std::int64_t>("sphere_count"));
  st.history.walls = in.vectors("/walls/shear", std::nullopt);
  c.sphere_pairs = in.pairs("/lists/spheres", st.history.sphere_pairs);
  c.member_pairs = in.pairs("/lists/members", st.history.member_pairs);
  c.reference_position = in.vectors("/lists/reference_position", std::nullopt);
  if (f.has("/sleep")) {
    dem::SleepClocks& sleep = st.sleep;
    sleep.still_time = in.values<double>("/sleep/still_time", std::nullopt);
    sleep.anchor = in.vectors("/sleep/still_anchor", sleep.still_time.size());
    const std::vector<double> tally = in.values<double>("/sleep/tally", 4);
    sleep.tally = {static_cast<std::int64_t>(tally[0]), static_cast<std::int64_t>(tally[1]),
                   static_cast<std::int64_t>(tally[2]), tally[3]};
  }
  if (f.has("/energy")) {
    try {
      st.energy = dem::EnergyAccount::from_values(in.values<double>("/energy/account", std::nullopt));
    } catch (const std::invalid_argument& e) {
      in.fail(std::string("'/energy/account': ") + e.what());
    }
  }
  st.time = in.attribute<double>("time");
  st.step = in.attribute<std::int64_t>("step");
  c.list_builds = in.attribute<std::int64_t>("list_builds");
  c.contacts.contacts = static_cast<int>(in.attribute<std::int64_t>("contacts"));
  c.contacts.worst_overlap_ratio = in.attribute<double>("worst_overlap_ratio");
  c.contacts.worst_i = static_cast<int>(in.attribute<std::int64_t>("worst_i"));
  c.contacts.worst_j = static_cast<int>(in.attribute<std::int64_t>("worst_j"));
  if (f.has("/extras"))
    for (const std::string& name : f.children("/extras")) out.extras[name] = f.read<double>("/extras/" + name);
  return out;
}

}  // namespace

}  // namespace terra
