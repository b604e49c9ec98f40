#pragma once
// The `campaign` command line. Subcommands are added one per file, each
// cli/<name>_command.cpp defining a SubcommandFactory listed in app.cpp, and
// only once the subcommand works.
#include <functional>
#include <iosfwd>
#include <string>

namespace CLI {
class App;
}

namespace campaign {

struct CliStreams {
  std::ostream& out;
  std::ostream& err;
};

// What a factory returns: the subcommand it added to the parent app, and what
// to run (returning the exit code) when the command line selects it.
struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};
using SubcommandFactory = Subcommand (*)(CLI::App& parent, const CliStreams& streams);

// "campaign 0.1.0 (engine 0.1.0, commit abc123)"
[[nodiscard]] std::string version_line();

// Parses and runs; returns the process exit code (cli/exit_codes.hpp). Usage errors
// and every exception a subcommand throws are reported on `err` with their code.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);
int run_cli(int argc, char** argv);  // on std::cout / std::cerr

}  // namespace campaign
