// campaign report <study> [--preset P] [--db FILE] [--out FILE]: the study's report as
// one self-contained HTML page (report/html/), from the database alone.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "report/html/study_report.hpp"
#include "store/campaign_store.hpp"

namespace campaign {

namespace {

struct ReportCommandOptions {
  std::string study, preset, db = kDefaultDatabase, out, work_dir = ".campaign", gnuplot = "gnuplot";
};

// Exit codes (README): 0 written; 2 bad input, a refused --out, or a figure gnuplot
// could not draw (the page is written, naming it); 3 no runs of the study in the database.
int write_report(ReportCommandOptions o, const CliStreams& io) {
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign report: no database {} (pass --db)\n", o.db);
    return 2;
  }
  std::optional<Study> file;
  std::string name = o.study;
  if (std::filesystem::is_regular_file(o.study)) {
    if (!(file = load_study_or_report("report", o.study, o.preset, io.err))) return 2;
    name = file->name;
    o.preset = file->preset;
  } else if (o.preset.empty()) {
    o.preset = "default";
  }
  if (o.out.empty()) o.out = name + ".html";
  html::ReportOptions options;
  options.db = o.db;
  options.out = o.out;
  options.gnuplot = o.gnuplot;
  options.inputs = {name, o.preset, {}, o.work_dir, version_line(),
                    fmt::format("campaign report {} --preset {} --db {} --out {}", o.study, o.preset, o.db, o.out)};
  if (!prepare_report_or_report("report", file ? &*file : nullptr, options, io.err)) return 2;
  try {
    html::StudyReport report(options);
    const html::WrittenReport written = report.write();
    fmt::print(io.out, "wrote {}: study {} preset {}, {} runs, {} figures\n", o.out, name, o.preset, written.runs,
               written.figures);
    for (const std::string& f : written.failed_figures) fmt::print(io.err, "campaign report: not drawn: {}\n", f);
    return written.failed_figures.empty() ? 0 : 2;
  } catch (const html::NoRuns& e) {
    fmt::print(io.err, "campaign report: {}; no report written\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(io.err, "campaign report: {}\n", e.what());
    return 2;
  }
}

}  // namespace

bool prepare_report_or_report(const std::string& command, const Study* study, html::ReportOptions& o,
                              std::ostream& err) {
  const std::string refused = html::refuse_report_target(o.out, o.db, study ? study->file : "");
  if (!refused.empty()) {
    fmt::print(err, "campaign {}: {}\n", command, refused);
    return false;
  }
  if (!study) return true;
  o.study_file = study->file;
  // every preset, for the cost projection of those not yet run
  if (study->presets.empty()) o.inputs.presets.push_back(*study);  // the base scene is its only one
  for (const std::string& p : study->presets) {
    std::optional<Study> s = load_study_or_report(command, study->file, p, err);
    if (!s) return false;
    o.inputs.presets.push_back(std::move(*s));
  }
  return true;
}

Subcommand add_report_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "report", "Write a study's report as one self-contained HTML page (tables, figures, every run)");
  auto o = std::make_shared<ReportCommandOptions>();
  cmd->add_option("study", o->study, "study file (for the cost projection of its presets) or name")->required();
  cmd->add_option("--preset", o->preset, "preset (default: the study's default_preset)");
  add_store_options(*cmd, o->db);
  cmd->add_option("--out", o->out, "the HTML file (default: <study>.html); only a previous report is replaced");
  cmd->add_option("--work-dir", o->work_dir, "where the runs' logs are, for the last lines of failed runs")
      ->capture_default_str();
  cmd->add_option("--gnuplot", o->gnuplot, "the gnuplot program that draws the figures")->capture_default_str();
  return {cmd, [o, &streams]() { return write_report(*o, streams); }};
}

}  // namespace campaign
