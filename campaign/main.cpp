// Thin main: everything lives in campaign_core so tests can drive it.
#include <exception>
#include <iostream>

#include "cli/app.hpp"

int main(int argc, char** argv) {
  try {
    return campaign::run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "campaign: error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "campaign: error: unknown exception\n";
  }
  return 1;
}
