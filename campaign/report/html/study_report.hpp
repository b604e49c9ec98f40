#pragma once
// `campaign report` and `campaign run --report`: the study report written from the
// database (opened read-only) to one HTML file, replaced atomically, so that the same
// object can rewrite it every minute of a campaign and keep the figures that did not
// change.
#include <filesystem>
#include <string>
#include <vector>

#include "report/html/report_figures.hpp"
#include "report/html/report_model.hpp"

namespace campaign::html {

struct ReportOptions {
  ReportInputs inputs;            // study, preset, presets, work dir, generator, command
  std::filesystem::path db, out;
  std::filesystem::path study_file;  // "" when the study was given by name
  std::string gnuplot = "gnuplot";
};

// "" when `out` may be written; else why not: its folder does not exist, it is the
// database (or its journal) or the study file, or it exists and is not a report that
// campaign wrote (a report is only ever replaced by a report).
std::string refuse_report_target(const std::filesystem::path& out, const std::filesystem::path& db,
                                 const std::filesystem::path& study_file);

struct WrittenReport {
  int runs = 0, figures = 0;                 // figures drawn, the runs' included
  std::vector<std::string> failed_figures;   // "name: why" of figures gnuplot could not draw
};

class StudyReport {
 public:
  explicit StudyReport(ReportOptions options);
  // Throws NoRuns, or std::runtime_error (naming the file) when the database cannot be
  // read or the page not written; the previous page then stays as it was.
  WrittenReport write();
  [[nodiscard]] const ReportOptions& options() const { return o_; }

 private:
  ReportOptions o_;
  ReportFigures figures_;
};

}  // namespace campaign::html
