// libFuzzer target: terra::read_checkpoint, the resume reader (fuzz_hdf5_reader.hpp).
#include "fuzz_hdf5_reader.hpp"
#include "io/hdf5_file.hpp"
#include "terra/checkpoint_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::read_hdf5_input(
      data, size, "checkpoint",
      [](const std::string& path) {
        return dem::io::Hdf5File::open_read(path).read_attribute<std::string>("/", "fingerprint");
      },
      [](const std::string& path, const std::string& fingerprint) { (void)terra::read_checkpoint(path, fingerprint); });
}
