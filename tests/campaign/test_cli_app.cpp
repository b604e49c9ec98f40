#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <dem/version.hpp>
#include <sstream>
#include <string>
#include <vector>
#include <wheelsoil/version.hpp>

#include "cli/app.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

struct CliResult {
  int code;
  std::string out;
  std::string err;
};

CliResult run(std::vector<const char*> args) {
  args.insert(args.begin(), "campaign");
  std::ostringstream out;
  std::ostringstream err;
  const int code = campaign::run_cli(static_cast<int>(args.size()), args.data(), out, err);
  return {code, out.str(), err.str()};
}

// Runs the built executable through the shell; returns its exit status and combined output.
CliResult run_executable(const std::string& arguments) {
  const std::string command = std::string(CAMPAIGN_EXE) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  REQUIRE(WIFEXITED(status));
  return {WEXITSTATUS(status), output, ""};
}

}  // namespace

TEST_CASE("the version flag prints the project version, the engine version and the commit",
          "[cli]") {
  const CliResult result = run({"--version"});
  CHECK(result.code == 0);
  CHECK(result.err.empty());
  CHECK(result.out == std::string("campaign ") + wheelsoil::kProjectVersion + " (engine " +
                          dem::kEngineVersion + ", commit " + wheelsoil::kGitCommit + ")\n");
  // The generated header must agree with project(VERSION) in CMakeLists.txt.
  CHECK_THAT(result.out, StartsWith(std::string("campaign ") + PROJECT_VERSION_FROM_CMAKE + " "));
}

TEST_CASE("the help flag describes the program and its options", "[cli]") {
  const CliResult result = run({"--help"});
  CHECK(result.code == 0);
  CHECK_THAT(result.out, Contains("wheel-soil") && Contains("--version") && Contains("--help"));
}

TEST_CASE("an unknown option is a usage error on stderr", "[cli]") {
  const CliResult result = run({"--no-such-option"});
  CHECK(result.code != 0);
  CHECK(result.out.empty());
  CHECK_THAT(result.err, Contains("--no-such-option"));
}

TEST_CASE("the executable's exit codes follow run_cli", "[cli]") {
  const CliResult version = run_executable("--version");
  CHECK(version.code == 0);
  CHECK(version.out == campaign::version_line() + "\n");
  CHECK(run_executable("--no-such-option").code != 0);
}
