#pragma once
// The subcommand factories, one per cli/<name>_command.cpp, listed in app.cpp.
#include <iosfwd>
#include <optional>
#include <string>

#include "cli/app.hpp"
#include "study/study.hpp"

namespace campaign {

namespace html {
struct ReportOptions;
}

Subcommand add_plan_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_run_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_status_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_query_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_export_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_plot_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_report_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_run_one_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_worker_command(CLI::App& parent, const CliStreams& streams);
Subcommand add_cancel_command(CLI::App& parent, const CliStreams& streams);

// The study of `file` at `preset` ("" for its default preset), or nothing after
// printing "campaign <command>: file:line:column: ..." on err.
std::optional<Study> load_study_or_report(const std::string& command, const std::string& file,
                                          const std::string& preset, std::ostream& err);

// A study argument (a file, or a name in the database) as its name; sets preset to the
// file's default preset (or "default" for a name) when empty. Nothing after reporting
// a bad file on err.
std::optional<std::string> study_name_or_report(const std::string& command, const std::string& study,
                                                std::string& preset, std::ostream& err);

// For `campaign report` and `campaign run --report`: false after printing why on err when
// o.out must not be written (html::refuse_report_target); else loads the study file's
// presets into o for the cost projection (study: nullptr when given by name).
bool prepare_report_or_report(const std::string& command, const Study* study, html::ReportOptions& o,
                              std::ostream& err);

struct SlurmSettings;
// The sbatch pass-through options of `campaign run` and `campaign plan --executor slurm`.
void add_slurm_options(CLI::App& cmd, SlurmSettings& settings);

// --db with its default (campaign.db in the working folder), for every command that reads it.
void add_store_options(CLI::App& cmd, std::string& db);

}  // namespace campaign
