#include "cli/exit_codes.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ostream>

namespace campaign {

int exit_code(wheelsoil::ErrorCategory category) {
  switch (category) {
    case wheelsoil::ErrorCategory::kBadInput: return kExitBadInput;
    case wheelsoil::ErrorCategory::kBadPhysics: return kExitBadPhysics;
    case wheelsoil::ErrorCategory::kIo: return kExitIo;
    case wheelsoil::ErrorCategory::kInternal: return kExitInternal;
  }
  return kExitInternal;
}

int report_error(const std::string& command, const std::exception& e, std::ostream& err) {
  const auto* known = dynamic_cast<const wheelsoil::Error*>(&e);
  const std::string prefix = command.empty() ? "campaign" : "campaign " + command;
  if (known != nullptr) {
    fmt::print(err, "{}: {}\n", prefix, e.what());
    return exit_code(known->category());
  }
  fmt::print(err, "{}: internal error: {}\n", prefix, e.what());
  return kExitInternal;
}

}  // namespace campaign
