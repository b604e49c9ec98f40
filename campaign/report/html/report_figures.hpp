#pragma once
// The figures of `campaign plot` for a study report, drawn by the plot registry's own
// functions and gnuplot (SVG only) in a scratch folder, and inlined. Kept between
// rewrites of a live report: the study's figures until a run finishes, a run's series
// figure for as long as the run stays as it was.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/html/report_model.hpp"
#include "store/sqlite_db.hpp"

namespace campaign::html {

struct InlineFigure {
  std::string name, description;
  std::string svg;  // an <svg> element, ids prefixed
  std::vector<std::string> notes;
};

struct NotDrawn {
  std::string name, why;
  bool failed = false;  // gnuplot or the figure's code failed (rather than the figure not applying)
};

struct StudyFigures {
  std::vector<InlineFigure> drawn;
  std::vector<NotDrawn> not_drawn;
};

class ReportFigures {
 public:
  explicit ReportFigures(std::string gnuplot = "gnuplot");
  ~ReportFigures();  // removes the scratch folder
  ReportFigures(const ReportFigures&) = delete;
  ReportFigures& operator=(const ReportFigures&) = delete;

  // Every figure of the registry that is not drawn only on request, in its order.
  const StudyFigures& study_figures(SqliteDb& db, const ReportModel& model);
  // The run's series figure (figure run-series), or why there is none.
  struct RunFigure {
    bool drawn = false;
    InlineFigure figure;
    std::string why;
  };
  const RunFigure& run_figure(SqliteDb& db, const ReportModel& model, const RunRecord& run);

 private:
  InlineFigure inline_figure(const std::string& name, const std::string& description, const std::string& prefix,
                             std::vector<std::string> notes) const;

  std::string gnuplot_;
  std::filesystem::path scratch_;
  std::string study_key_;  // what the cached study figures were drawn from
  StudyFigures study_;
  std::map<std::string, std::pair<std::string, RunFigure>> runs_;  // id -> (what it was drawn from, figure)
};

}  // namespace campaign::html
