#pragma once
// Runs a program with its arguments as given (execvp, never a shell: an argument with
// spaces or quotes reaches the program as one argument) and collects its output.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace campaign {

struct ProgramResult {
  int exit_code = 0;  // 128 + signal when killed
  std::string out, err;
};

// Throws std::runtime_error when the program cannot be started at all.
ProgramResult run_program(const std::vector<std::string>& argv);

// The program's path on PATH (or the name itself when it has a slash and exists).
std::optional<std::filesystem::path> find_on_path(const std::string& name);

}  // namespace campaign
