#pragma once
// A seal over a whole HDF5 file: every file Hdf5File::create makes reserves a
// 512-byte user block (which HDF5 skips), and seal_file() writes into it, after the
// file is closed, what the file is (its kind and identity: a bed key, a run's
// fingerprint) and the byte count and FNV-1a 64 of everything after the block,
// datasets, attributes and HDF5's own metadata alike. verify_seal() checks all of it
// before HDF5 parses a byte, so a truncated, flipped, edited or foreign file is named
// and refused, never half-read (and a damaged file never reaches HDF5's parser).
//
//   wheelsoil sealed file 1
//   kind: bed
//   identity: 50846695d6e3dfca
//   bytes: 1234567
//   fnv1a64: 0123456789abcdef
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace dem::io {

inline constexpr std::size_t kSealBytes = 512;  // the user block Hdf5File::create reserves

struct Seal {
  std::string kind;      // "bed", "checkpoint", "series", ...
  std::string identity;  // what the file belongs to (bed key, run fingerprint)
  std::size_t bytes = 0; // after the seal block
  std::string checksum;  // 16 hex digits
};

// Seals a closed file made by Hdf5File::create. Throws wheelsoil::Error (I/O).
void seal_file(const std::filesystem::path& path, std::string_view kind, std::string_view identity);

// The seal of a file of `kind`, with its content checked. Throws wheelsoil::IntegrityError
// naming the file and what is wrong: missing, not sealed (written before seals
// existed, or by another program), of another kind, truncated or extended, or content
// that does not match its checksum.
Seal verify_seal(const std::filesystem::path& path, std::string_view kind);

// True when the file starts with a seal (whether or not its content still matches).
[[nodiscard]] bool is_sealed(const std::filesystem::path& path);

}  // namespace dem::io
