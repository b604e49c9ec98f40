#include "report/html/report_figures.hpp"

#include <stdlib.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "plot/figure.hpp"
#include "plot/render.hpp"
#include "report/html/inline_svg.hpp"

namespace campaign::html {

namespace {

constexpr const char* kRunFigure = "run-series";

std::filesystem::path make_scratch() {
  std::string pattern = (std::filesystem::temp_directory_path() / "campaign-report-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a scratch folder like " + pattern);
  return pattern;
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What the study's figures are drawn from: its runs' statuses (their notes name the runs
// not done) and when each finished.
std::string runs_key(const ReportModel& model) {
  std::string key;
  for (const RunRecord& r : model.runs) key += fmt::format("{}:{}@{:.3f};", r.id, status_text(r.status), r.finished_at);
  return key;
}

plot::RenderOptions svg_only(const std::string& gnuplot, const ReportModel& model) {
  return {gnuplot, model.in.command, {"svg"}};
}

}  // namespace

ReportFigures::ReportFigures(std::string gnuplot) : gnuplot_(std::move(gnuplot)), scratch_(make_scratch()) {}

ReportFigures::~ReportFigures() {
  std::error_code ignored;
  std::filesystem::remove_all(scratch_, ignored);
}

InlineFigure ReportFigures::inline_figure(const std::string& name, const std::string& description,
                                          const std::string& prefix, std::vector<std::string> notes) const {
  const std::string svg = read_file(scratch_ / (name + ".svg"));
  return {name, description, inline_svg(svg, prefix, description), std::move(notes)};
}

const StudyFigures& ReportFigures::study_figures(SqliteDb& db, const ReportModel& model) {
  const std::string key = runs_key(model);
  if (key == study_key_) return study_;
  study_ = {};
  plot::PlotContext ctx{db, model.in.study, model.in.preset, scratch_, ""};
  for (const plot::Figure& f : plot::figures()) {
    if (f.on_request) continue;
    const std::string name(f.name), description(f.description);
    plot::FigureOutcome got = plot::draw_figure(f, ctx, svg_only(gnuplot_, model));
    using Kind = plot::FigureOutcome::Kind;
    if (got.kind == Kind::kDrawn) try {
        study_.drawn.push_back(inline_figure(name, description, fmt::format("f{}-", study_.drawn.size()), std::move(got.notes)));
        continue;
      } catch (const std::exception& e) {
        got = {Kind::kFailed, e.what(), {}};
      }
    study_.not_drawn.push_back({name, got.why, got.kind == Kind::kFailed});
  }
  // a figure that failed (gnuplot killed by a Ctrl-C, say) is tried again next time
  const bool all_drawn = std::none_of(study_.not_drawn.begin(), study_.not_drawn.end(),
                                      [](const NotDrawn& n) { return n.failed; });
  study_key_ = all_drawn ? key : "";
  return study_;
}

const ReportFigures::RunFigure& ReportFigures::run_figure(SqliteDb& db, const ReportModel& model,
                                                          const RunRecord& run) {
  const std::string key = fmt::format("{}@{:.3f}", status_text(run.status), run.finished_at);
  auto& [drawn_from, cached] = runs_[run.id];
  if (drawn_from == key) return cached;
  cached = {};
  drawn_from = key;
  if (!run.has_series) {
    cached.why = run.status == RunStatus::kDone ? "no series samples in the database for this run"
                                                : fmt::format("no series: the run is {}", status_text(run.status));
    return cached;
  }
  const plot::Figure& f = *plot::find_figure(kRunFigure);
  plot::PlotContext ctx{db, model.in.study, model.in.preset, scratch_, run.id};
  plot::FigureOutcome got = plot::draw_figure(f, ctx, svg_only(gnuplot_, model));
  if (got.kind == plot::FigureOutcome::Kind::kDrawn) try {
      cached.figure = inline_figure(kRunFigure, fmt::format("run {}: {}", run.id, run.label), fmt::format("r{}-", run.id.substr(0, 8)),
                                    std::move(got.notes));
      cached.drawn = true;
      return cached;
    } catch (const std::exception& e) {
      got.why = e.what();
    }
  cached.why = got.why;
  drawn_from.clear();  // try again next time
  return cached;
}

}  // namespace campaign::html
