// libFuzzer target: the study loader (YAML, units, presets, matrix expansion, the
// scene checks) on arbitrary bytes. Anything it cannot accept must be a YamlError
// (bad input); any other exception, a crash, a leak or undefined behaviour is a
// finding. The first line, when it parses as a quantity of some dimension, also
// exercises the units parser on its own.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "fuzz_input_file.hpp"
#include "study/study.hpp"
#include "study/units.hpp"

namespace {

void fuzz_units(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  const YAML::Node scalar(line);
  const campaign::YamlNode node(scalar, std::make_shared<const std::string>("units"), "value", YAML::Mark());
  for (int d = 0; d <= static_cast<int>(campaign::Dimension::kTorque); ++d) try {
      (void)campaign::quantity(node, static_cast<campaign::Dimension>(d));
    } catch (const campaign::YamlError&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz_units(text);
  const fuzz::InputFile file(text, ".yaml");
  try {
    (void)campaign::load_study(file.path());
  } catch (const campaign::YamlError&) {
  }
  return 0;
}
