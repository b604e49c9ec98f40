// campaign plot <study> [--figure NAME] [--out DIR]: the paper's figures from the
// database (registry in plot/registry.cpp), each a gnuplot script with its data
// files, drawn as PNG and SVG. Series samples missing from the database are stored
// first from the work folder's series files (store/series_samples.hpp).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <memory>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "plot/figure.hpp"
#include "plot/render.hpp"
#include "store/campaign_store.hpp"
#include "store/series_samples.hpp"

namespace campaign {

namespace {

struct PlotOptions {
  std::string study, preset, figure, out, db = kDefaultDatabase, work_dir = ".campaign", run, gnuplot = "gnuplot";
  bool list = false;
};

void list_figures(std::ostream& out) {
  for (const plot::Figure& f : plot::figures()) fmt::print(out, "{:<28} {}\n", f.name, f.description);
}

int plot_figures(PlotOptions o, const CliStreams& io) {
  if (o.list) {
    list_figures(io.out);
    return 0;
  }
  if (o.study.empty()) {
    fmt::print(io.err, "campaign plot: give a study file or name (or --list)\n");
    return 2;
  }
  const plot::Figure* only = nullptr;
  if (!o.figure.empty() && !(only = plot::find_figure(o.figure))) {
    fmt::print(io.err, "campaign plot: no figure '{}'; campaign plot --list names them\n", o.figure);
    return 2;
  }
  if (!std::filesystem::exists(o.db)) {
    fmt::print(io.err, "campaign plot: no database {} (pass --db)\n", o.db);
    return 2;
  }
  const std::optional<std::string> study = study_name_or_report("plot", o.study, o.preset, io.err);
  if (!study) return 2;
  if (o.out.empty()) o.out = "figures/" + *study;
  try {
    CampaignStore store = CampaignStore::open(o.db);  // brings an older schema up to series_samples
    SqliteDb& db = store.db();
    if (store.statuses(*study, o.preset).empty()) {
      fmt::print(io.err, "campaign plot: study {} preset {} has no runs in {} (campaign run it first)\n", *study,
                 o.preset, o.db);
      return 2;
    }
    if (const int stored = backfill_series_samples(db, *study, o.preset, o.work_dir); stored > 0)
      fmt::print(io.out, "stored the series samples of {} run(s) from {} in {}\n", stored, o.work_dir, o.db);
    std::filesystem::create_directories(o.out);
    plot::PlotContext ctx{db, *study, o.preset, o.out, o.run};
    const plot::RenderOptions render{
        o.gnuplot, fmt::format("campaign plot {} --preset {} --db {} --out {}{}", o.study, o.preset, o.db, o.out,
                               only ? " --figure " + o.figure : "")};
    int drawn = 0, failed = 0;
    using Kind = plot::FigureOutcome::Kind;
    for (const plot::Figure& f : plot::figures()) {
      if (only ? only != &f : f.on_request) continue;
      const plot::FigureOutcome got = plot::draw_figure(f, ctx, render);
      if (got.kind == Kind::kDrawn) {
        fmt::print(io.out, "drew {0}: {1}/{0}.png, {1}/{0}.svg (script {1}/{0}.gp)\n", f.name, o.out);
        for (const std::string& note : got.notes) fmt::print(io.out, "  {}\n", note);
        ++drawn;
      } else if (got.kind == Kind::kFailed) {
        fmt::print(io.err, "campaign plot: {}: {}\n", f.name, got.why);
        ++failed;
      } else if (only) {
        if (got.kind == Kind::kNotApplicable)
          fmt::print(io.err, "campaign plot: {} does not apply to {} preset {}: {}\n", f.name, *study, o.preset, got.why);
        else fmt::print(io.err, "campaign plot: cannot draw {}\n", got.why);
        return 3;
      } else if (got.kind == Kind::kNotApplicable) {
        fmt::print(io.out, "skipped {}: {}\n", f.name, got.why);
      } else {
        fmt::print(io.out, "skipped {}\n", got.why);  // MissingData names the figure
      }
    }
    if (failed > 0) return 2;
    if (drawn == 0) {
      fmt::print(io.err, "campaign plot: no figure of {} preset {} has its data\n", *study, o.preset);
      return 3;
    }
  } catch (const std::exception& e) {
    fmt::print(io.err, "campaign plot: {}\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

Subcommand add_plot_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand("plot", "Draw the paper's figures for a study from the database (gnuplot; PNG and SVG)");
  auto o = std::make_shared<PlotOptions>();
  std::string names;
  for (const plot::Figure& f : plot::figures()) names += (names.empty() ? "" : ", ") + std::string(f.name);
  cmd->add_option("study", o->study, "study file or name");
  cmd->add_option("--figure", o->figure, "one figure (default: every figure the study's data supports): " + names);
  cmd->add_flag("--list", o->list, "list the figures and what each shows");
  cmd->add_option("--preset", o->preset, "preset (default: the study's default_preset)");
  cmd->add_option("--out", o->out, "folder for the figures, their gnuplot scripts and data (default: figures/<study>)");
  add_store_options(*cmd, o->db);
  cmd->add_option("--work-dir", o->work_dir, "where runs' series files are, to store missing series samples from")
      ->capture_default_str();
  cmd->add_option("--run", o->run, "the run of a one-run figure (profile-period)");
  cmd->add_option("--gnuplot", o->gnuplot, "the gnuplot program")->capture_default_str();
  return {cmd, [o, &streams]() { return plot_figures(*o, streams); }};
}

}  // namespace campaign
