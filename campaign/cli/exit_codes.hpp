#pragma once
// Every exit code of `campaign`, in one place (the README's table is this list).
// A command returns one of these; an error (wheelsoil::Error) maps to its category's.
#include <exception>
#include <iosfwd>
#include <string>

#include "common/error.hpp"

namespace campaign {

enum ExitCode : int {
  kExitOk = 0,
  kExitRunsFailed = 1,      // campaign run: some runs failed, or could not start
  kExitBadInput = 2,        // a study, scene, option, query, database or path refused
  kExitBadPhysics = 3,      // a stability guard stopped the run (run-one); a scene the engine refuses
  kExitNotHeld = 4,         // run-one: it ran, but the controllers did not hold the drive
  kExitIo = 5,              // a file could not be read or written (full disk, permissions, damage)
  kExitMissingResults = 6,  // plot, export: the runs a figure or table needs are not done
  kExitInternal = 70,       // a bug: an invariant broke (EX_SOFTWARE)
  kExitInterrupted = 130,   // campaign run: stopped by SIGINT / SIGTERM (128 + 2)
};

[[nodiscard]] int exit_code(wheelsoil::ErrorCategory category);

// Prints "campaign <command>: <what>" on err and returns the code for the exception:
// its category for a wheelsoil::Error, internal for anything else.
int report_error(const std::string& command, const std::exception& e, std::ostream& err);

}  // namespace campaign
