#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <array>
#include <dem/version.hpp>
#include <iostream>
#include <vector>
#include <wheelsoil/version.hpp>

namespace campaign {

namespace {

// One entry per subcommand file, in the order `campaign --help` lists them.
constexpr std::array<SubcommandFactory, 10> kSubcommands{
    &add_plan_command,   &add_run_command,  &add_status_command,  &add_query_command,
    &add_export_command, &add_plot_command, &add_run_one_command, &add_worker_command,
    &add_report_command, &add_cancel_command};

}  // namespace

std::string version_line() {
  return fmt::format("campaign {} (engine {}, commit {})", wheelsoil::kProjectVersion,
                     dem::kEngineVersion, wheelsoil::kGitCommit);
}

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"Runs wheel-soil DEM studies as campaigns: plans, runs, stores and reports.",
               "campaign"};
  app.set_version_flag("--version", version_line(), "Print the version and exit");
  const CliStreams streams{out, err};
  std::vector<Subcommand> subcommands;
  for (const SubcommandFactory add : kSubcommands) subcommands.push_back(add(app, streams));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here too, with code 0; a usage error is bad input
    return app.exit(e, out, err) == 0 ? kExitOk : kExitBadInput;
  }
  for (const Subcommand& subcommand : subcommands) {
    if (!subcommand.app->parsed()) continue;
    try {
      return subcommand.run();
    } catch (const std::exception& e) {  // every error ends here, mapped to its exit code
      return report_error(subcommand.app->get_name(), e, err);
    }
  }
  out << app.help();  // nothing to do without a subcommand
  return 0;
}

int run_cli(int argc, char** argv) { return run_cli(argc, argv, std::cout, std::cerr); }

}  // namespace campaign
