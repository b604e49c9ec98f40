// libFuzzer target: terra::load_bed, the soil-bed cache reader (fuzz_hdf5_reader.hpp).
#include "fuzz_hdf5_reader.hpp"
#include "io/hdf5_file.hpp"
#include "terra/bed_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::read_hdf5_input(
      data, size, "bed",
      [](const std::string& path) { return dem::io::Hdf5File::open_read(path).read_attribute<std::string>("/", "bed_key"); },
      [](const std::string& path, const std::string& key) { (void)terra::load_bed(path, key); });
}
