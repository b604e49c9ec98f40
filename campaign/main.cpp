// Thin main: everything lives in campaign_core so tests can drive it.
#include <exception>
#include <iostream>

#include "cli/app.hpp"
#include "cli/exit_codes.hpp"

int main(int argc, char** argv) {
  try {
    return campaign::run_cli(argc, argv);
  } catch (const std::exception& e) {
    return campaign::report_error("", e, std::cerr);
  } catch (...) {
    std::cerr << "campaign: internal error: unknown exception\n";
  }
  return campaign::kExitInternal;
}
