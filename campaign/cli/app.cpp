#include "cli/app.hpp"
#include "cli/commands.hpp"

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
    return app.exit(e, out, err);  // --help and --version arrive here too, with code 0
  }
  for (const Subcommand& subcommand : subcommands) {
    if (subcommand.app->parsed()) return subcommand.run();
  }
  out << app.help();  // nothing to do without a subcommand
  return 0;
}

int run_cli(int argc, char** argv) { return run_cli(argc, argv, std::cout, std::cerr); }

}  // namespace campaign
