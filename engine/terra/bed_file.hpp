#pragma once
// Soil beds saved and loaded as HDF5, with the parameters and hashes that made
// them, so the campaign layer can cache one bed for every run that needs it.
//
//   /spheres/position  N x 3 (m)      /spheres/radius  N (m)
//   /spheres/frozen    N (0/1)        /spheres/material N
//   attributes on /: bed_key, key_text, content_hash, engine_version, figures, params
#include <cstdint>
#include <string>
#include <string_view>

#include "terra/soil_bed.hpp"

namespace terra {

// The canonical text of every field that changes the bed's physics, one
// "name=value" per line (values printed exactly), and its hash: the bed's key.
std::string bed_key_text(const BlockParams& block, const BedParams& bed);
std::string bed_key(const BlockParams& block, const BedParams& bed);  // 16 hex digits

// The key helpers, shared with the campaign's run ids: FNV-1a 64 of a text as 16 hex
// digits, and a double printed so that it reads back exactly (%.17g).
std::string key_hash(std::string_view text);
std::string exact_text(double v);

// FNV-1a 64 of the spheres' bytes, an attribute of the file (the seal covers all of it).
std::uint64_t bed_content_hash(const SoilBed& bed);

void save_bed(const std::string& path, const SoilBed& bed, const std::string& key_text);

struct LoadedBed {
  SoilBed bed;
  std::string key_text;
  std::string key;
};
// The file is sealed (io/sealed_file.hpp: every byte under one checksum, with the bed
// key) and verified before HDF5 reads it. Throws wheelsoil::IntegrityError naming the
// file for a missing, truncated, damaged or edited file, one from before sealed beds
// (they are rebuilt, not migrated), or one of another bed than `expected_key` (when given).
LoadedBed load_bed(const std::string& path, const std::string& expected_key = "");

}  // namespace terra
