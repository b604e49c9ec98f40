#pragma once
// Fresh paths in the test binary's tmp folder, so a test never reads what an earlier
// run of it left behind.
#include <filesystem>
#include <string>

namespace fixtures {

// WHEELSOIL_TEST_TMP/name, with whatever file or folder was there removed.
inline std::filesystem::path temp_path(const std::string& name) {
  const std::filesystem::path dir = WHEELSOIL_TEST_TMP;
  std::filesystem::create_directories(dir);
  std::filesystem::remove_all(dir / name);
  return dir / name;
}

}  // namespace fixtures
