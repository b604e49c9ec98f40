#pragma once
// The two ways a cached HDF5 file reaches a reader, chosen by the input's first byte:
//  - even: the bytes are the file as found on disk (the seal must refuse damage);
//  - odd:  the bytes are the HDF5 content after the seal block, which the target
//          seals first, so HDF5's parser and the reader's own checks see them (a
//          file that a broken writer sealed).
// A refusal must be a wheelsoil::Error; anything else is a finding.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/error.hpp"
#include "fuzz_input_file.hpp"
#include "io/sealed_file.hpp"

namespace fuzz {

// `identity(path)`: what the reader is asked to expect of the unsealed file (e.g. the
// fingerprint it holds), so that the resealed input gets past the identity check.
template <class Identity, class Read>
int read_hdf5_input(const std::uint8_t* data, std::size_t size, const char* kind, Identity identity, Read read) {
  if (size == 0) return 0;
  const bool reseal = (data[0] & 1) != 0;
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  if (reseal) bytes.insert(0, dem::io::kSealBytes, '\0');
  const InputFile file(bytes, ".h5");
  try {
    std::string expected = "fuzz";
    if (reseal) {
      expected = identity(file.path());
      dem::io::seal_file(file.path(), kind, expected);
    } else if (dem::io::is_sealed(file.path())) {
      expected = dem::io::verify_seal(file.path(), kind).identity;
    }
    read(file.path(), expected);
  } catch (const wheelsoil::Error&) {
  }
  // whether it read or refused, the reader must have closed every HDF5 identifier it
  // opened: one left open keeps the file, and its metadata, in HDF5's cache
  if (const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); open != 0) {
    std::fprintf(stderr, "%zd HDF5 identifiers left open by the %s reader\n", open, kind);
    std::abort();
  }
  return 0;
}

}  // namespace fuzz
