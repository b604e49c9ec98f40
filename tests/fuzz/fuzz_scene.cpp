// libFuzzer target: the scene-file reader (what `campaign run-one` and every worker
// read) on arbitrary bytes. A refusal must be a YamlError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.hpp"
#include "scene/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(std::string(reinterpret_cast<const char*>(data), size), ".yaml");
  try {
    const campaign::SceneFile s = campaign::load_scene_file(file.path());
    (void)campaign::resolved_scene_yaml(s);  // a scene it accepts can be written back
  } catch (const campaign::YamlError&) {
  }
  return 0;
}
