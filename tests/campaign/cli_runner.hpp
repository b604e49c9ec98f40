#pragma once
// Runs the campaign command line in-process and captures what it printed.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/app.hpp"

namespace test_cli {

struct Result {
  int code;
  std::string out, err;
};

inline Result run(std::vector<std::string> args) {
  args.insert(args.begin(), "campaign");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = campaign::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

// A file of this text in the tests' scratch folder; returns its path.
inline std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(WHEELSOIL_TEST_TMP) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace test_cli
