#include "terra/bed_file.hpp"

#include <array>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/checksum.hpp"
#include "common/error.hpp"
#include "dem/version.hpp"
#include "io/hdf5_file.hpp"
#include "io/sealed_file.hpp"

namespace terra {

namespace {

using wheelsoil::fnv1a64;
std::string hex(std::uint64_t v) { return wheelsoil::hex16(v); }
constexpr std::string_view kSealKind = "bed";
LoadedBed read_bed(const std::string& path, const std::string& sealed_key);

std::string exact(double v) { return exact_text(v); }

// A two-resolution bed's layers (a one-resolution bed's file has none of these)
constexpr std::array<std::string_view, 5> kLayerFractions{"interface_height", "top_solid_fraction",
                                                          "base_solid_fraction", "interface_solid_fraction",
                                                          "deepest_top_grain"};
std::array<double*, 5> layer_fractions(LayerFigures& f) {
  return {&f.interface_height, &f.top_solid_fraction, &f.base_solid_fraction, &f.interface_solid_fraction,
          &f.deepest_top_grain};
}

void write_layers(dem::io::Hdf5File& file, const SoilBed& bed) {
  LayerFigures f = bed.figures.layers;
  file.write_attribute("/", "fine_layer", bed.params.fine_layer);
  file.write_attribute("/", "carved_fine_layer", bed.figures.fine_layer);
  for (std::size_t k = 0; k < kLayerFractions.size(); ++k)
    file.write_attribute("/", kLayerFractions[k], *layer_fractions(f)[k]);
  file.write_attribute("/", "top_grains", static_cast<std::int64_t>(f.top_grains));
  file.write_attribute("/", "base_grains", static_cast<std::int64_t>(f.base_grains));
  file.write_attribute("/", "sunk_top_grains", static_cast<std::int64_t>(f.sunk_top_grains));
}

void read_layers(const dem::io::Hdf5File& file, SoilBed& bed) {
  LayerFigures& f = bed.figures.layers;
  bed.figures.fine_layer = file.read_attribute<double>("/", "carved_fine_layer");
  for (std::size_t k = 0; k < kLayerFractions.size(); ++k)
    *layer_fractions(f)[k] = file.read_attribute<double>("/", kLayerFractions[k]);
  f.top_grains = static_cast<int>(file.read_attribute<std::int64_t>("/", "top_grains"));
  f.base_grains = static_cast<int>(file.read_attribute<std::int64_t>("/", "base_grains"));
  f.sunk_top_grains = static_cast<int>(file.read_attribute<std::int64_t>("/", "sunk_top_grains"));
}

void settle_fields(std::ostringstream& os, const std::string& stage, const SettleCriterion& c) {
  os << stage << ".energy_fraction=" << exact(c.energy_fraction) << "\n"
     << stage << ".hold_time=" << exact(c.hold_time) << "\n"
     << stage << ".min_time=" << exact(c.min_time) << "\n"
     << stage << ".max_time=" << exact(c.max_time) << "\n"
     << stage << ".check_interval=" << exact(c.check_interval) << "\n"
     << stage << ".servo_tolerance=" << exact(c.servo_tolerance) << "\n";
}

}  // namespace

std::string key_hash(std::string_view text) { return hex(fnv1a64(text.data(), text.size())); }

// %.17g round-trips a double exactly
std::string exact_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string bed_key_text(const BlockParams& b, const BedParams& bed) {
  std::ostringstream os;
  os << "engine_version=" << dem::kEngineVersion << "\n"
     << "block.side=" << exact(b.side) << "\nblock.height=" << exact(b.height)
     << "\nblock.overfill=" << exact(b.overfill) << "\nblock.min_diameter=" << exact(b.min_diameter)
     << "\nblock.max_diameter=" << exact(b.max_diameter) << "\nmaterial.density=" << exact(b.material.density)
     << "\nmaterial.shear_modulus=" << exact(b.material.shear_modulus)
     << "\nmaterial.poisson_ratio=" << exact(b.material.poisson_ratio) << "\nlaw.kn=" << exact(b.law.kn)
     << "\nlaw.kt=" << exact(b.law.kt) << "\nlaw.cn=" << exact(b.law.cn) << "\nlaw.ct=" << exact(b.law.ct)
     << "\nlaw.mu_c=" << exact(b.law.mu_c) << "\nlaw.mu_r=" << exact(b.law.mu_r) << "\nlaw.kc=" << exact(b.law.kc)
     << "\nlaw.damping=" << static_cast<int>(b.law.damping) << "\nlaw.restitution=" << exact(b.law.restitution)
     << "\nblock.compaction_pressure=" << exact(b.compaction_pressure) << "\nblock.lid_speed=" << exact(b.lid_speed)
     << "\nblock.dt=" << exact(b.dt) << "\nblock.seed=" << b.seed << "\n";
  settle_fields(os, "pour_settle", b.pour_settle);
  settle_fields(os, "compress_settle", b.compress_settle);
  settle_fields(os, "relax_settle", b.relax_settle);
  os << "bed.width=" << exact(bed.width) << "\nbed.length=" << exact(bed.length) << "\nbed.depth=" << exact(bed.depth)
     << "\nbed.profile.amplitude=" << exact(bed.profile.amplitude)
     << "\nbed.profile.wavenumber=" << exact(bed.profile.wavenumber)
     << "\nbed.profile.phase=" << exact(bed.profile.phase)
     << "\nbed.frozen_thickness=" << exact(bed.frozen_thickness) << "\n";
  if (b.base.enabled() || bed.fine_layer > 0)  // one resolution keeps the keys it had
    os << "block.base.scale=" << exact(b.base.scale) << "\nblock.base.top_height=" << exact(b.base.top_height)
       << "\nbed.fine_layer=" << exact(bed.fine_layer) << "\n";
  return os.str();
}

std::string bed_key(const BlockParams& block, const BedParams& bed) {
  return key_hash(bed_key_text(block, bed));
}

std::uint64_t bed_content_hash(const SoilBed& bed) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& s : bed.spheres) {
    h = fnv1a64(s.position.data(), 3 * sizeof(double), h);
    h = fnv1a64(&s.radius, sizeof(double), h);
    const unsigned char frozen = s.frozen ? 1 : 0;
    h = fnv1a64(&frozen, 1, h);
    h = fnv1a64(&s.material, sizeof(int), h);
  }
  return h;
}

void save_bed(const std::string& path, const SoilBed& bed, const std::string& key_text) {
  const std::size_t n = bed.spheres.size();
  std::vector<double> position(3 * n), radius(n);
  std::vector<std::uint8_t> frozen(n);
  std::vector<std::int32_t> material(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = bed.spheres[i];
    for (int a = 0; a < 3; ++a) position[3 * i + a] = s.position[a];
    radius[i] = s.radius;
    frozen[i] = s.frozen ? 1 : 0;
    material[i] = s.material;
  }
  // a crash never leaves a half bed under the real name; the seal covers every byte
  wheelsoil::AtomicFile out(path);
  {
    auto file = dem::io::Hdf5File::create(out.temp_path());
    file.write_matrix("/spheres/position", position, n, 3);
    file.write("/spheres/radius", radius);
    file.write("/spheres/frozen", frozen);
    file.write("/spheres/material", material);
    file.write_attribute("/", "key_text", key_text);
    file.write_attribute("/", "bed_key", key_hash(key_text));
    file.write_attribute("/", "content_hash", hex(bed_content_hash(bed)));
    file.write_attribute("/", "engine_version", dem::kEngineVersion);
    const BedParams& p = bed.params;
    file.write_attribute("/", "width", p.width);
    file.write_attribute("/", "length", p.length);
    file.write_attribute("/", "depth", p.depth);
    file.write_attribute("/", "profile_amplitude", p.profile.amplitude);
    file.write_attribute("/", "profile_wavenumber", p.profile.wavenumber);
    file.write_attribute("/", "profile_phase", p.profile.phase);
    file.write_attribute("/", "frozen_thickness", p.frozen_thickness);
    file.write_attribute("/", "material_density", bed.material.density);
    file.write_attribute("/", "material_shear_modulus", bed.material.shear_modulus);
    file.write_attribute("/", "material_poisson_ratio", bed.material.poisson_ratio);
    const BedFigures& f = bed.figures;
    file.write_attribute("/", "particles", static_cast<std::int64_t>(f.particles));
    file.write_attribute("/", "frozen", static_cast<std::int64_t>(f.frozen));
    file.write_attribute("/", "bulk_density", f.bulk_density);
    file.write_attribute("/", "solid_fraction", f.solid_fraction);
    file.write_attribute("/", "coordination", f.coordination);
    file.write_attribute("/", "build_seconds", f.build_seconds);
    if (f.layers.enabled()) write_layers(file, bed);
    file.close();
  }
  dem::io::seal_file(out.temp_path(), kSealKind, key_hash(key_text));
  out.commit();
}

LoadedBed load_bed(const std::string& path, const std::string& expected_key) {
  const dem::io::Seal seal = dem::io::verify_seal(path, kSealKind);
  if (!expected_key.empty() && seal.identity != expected_key)
    throw wheelsoil::IntegrityError(path + ": holds bed " + seal.identity + ", not bed " + expected_key);
  try {
    return read_bed(path, seal.identity);
  } catch (const dem::io::Hdf5Error& e) {  // sealed but unreadable: written by a broken build
    throw wheelsoil::IntegrityError(std::string(e.what()) + " (a sealed bed that HDF5 cannot read)");
  }
}

namespace {

LoadedBed read_bed(const std::string& path, const std::string& sealed_key) {
  auto file = dem::io::Hdf5File::open_read(path);
  LoadedBed out;
  SoilBed& bed = out.bed;
  const auto position = file.read_matrix<double>("/spheres/position");
  const auto radius = file.read<double>("/spheres/radius");
  const auto frozen = file.read<std::uint8_t>("/spheres/frozen");
  const auto material = file.read<std::int32_t>("/spheres/material");
  const std::size_t n = radius.size();
  if (position.rows != n || position.cols != 3 || frozen.size() != n || material.size() != n)
    throw wheelsoil::IntegrityError(path + ": the sphere datasets have inconsistent sizes");
  bed.spheres.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& s = bed.spheres[i];
    s.position = dem::Vec3(position.data[3 * i], position.data[3 * i + 1], position.data[3 * i + 2]);
    s.radius = radius[i];
    s.frozen = frozen[i] != 0;
    s.material = material[i];
  }
  BedParams& p = bed.params;
  p.width = file.read_attribute<double>("/", "width");
  p.length = file.read_attribute<double>("/", "length");
  p.depth = file.read_attribute<double>("/", "depth");
  p.profile.amplitude = file.read_attribute<double>("/", "profile_amplitude");
  p.profile.wavenumber = file.read_attribute<double>("/", "profile_wavenumber");
  p.profile.phase = file.read_attribute<double>("/", "profile_phase");
  p.frozen_thickness = file.read_attribute<double>("/", "frozen_thickness");
  bed.material.name = "soil";
  bed.material.density = file.read_attribute<double>("/", "material_density");
  bed.material.shear_modulus = file.read_attribute<double>("/", "material_shear_modulus");
  bed.material.poisson_ratio = file.read_attribute<double>("/", "material_poisson_ratio");
  BedFigures& f = bed.figures;
  f.particles = static_cast<int>(file.read_attribute<std::int64_t>("/", "particles"));
  f.frozen = static_cast<int>(file.read_attribute<std::int64_t>("/", "frozen"));
  f.bulk_density = file.read_attribute<double>("/", "bulk_density");
  f.solid_fraction = file.read_attribute<double>("/", "solid_fraction");
  f.coordination = file.read_attribute<double>("/", "coordination");
  f.build_seconds = file.read_attribute<double>("/", "build_seconds");
  p.fine_layer = file.has_attribute("/", "fine_layer") ? file.read_attribute<double>("/", "fine_layer") : 0.0;
  if (p.fine_layer > 0) read_layers(file, bed);
  out.key_text = file.read_attribute<std::string>("/", "key_text");
  out.key = file.read_attribute<std::string>("/", "bed_key");
  const std::string stored = file.read_attribute<std::string>("/", "content_hash");
  if (stored != hex(bed_content_hash(bed)))
    throw wheelsoil::IntegrityError(path + ": content hash " + hex(bed_content_hash(bed)) +
                                    " does not match the stored " + stored + " (corrupt or edited file)");
  if (out.key != sealed_key || key_hash(out.key_text) != out.key)
    throw wheelsoil::IntegrityError(path + ": its key attributes (" + out.key + ") disagree with its seal (" +
                                    sealed_key + ")");
  return out;
}

}  // namespace

}  // namespace terra
