#pragma once
// The subcommand factories, one per cli/<name>_command.cpp, listed in app.cpp.
#include "cli/app.hpp"

namespace campaign {

Subcommand add_run_one_command(CLI::App& parent, const CliStreams& streams);

}  // namespace campaign
