#pragma once
// The study report as one self-contained HTML page: inline CSS, inline SVG figures and a
// few lines of inline JavaScript that sort a table by the column clicked; a Content
// Security Policy that lets the page load nothing from anywhere.
#include <string>
#include <vector>

#include "report/html/report_figures.hpp"
#include "report/html/report_model.hpp"

namespace campaign::html {

// In every report's <head>: how a previous report is told from any other file (which
// --out must never replace).
inline constexpr const char* kReportMarker = "<meta name=\"generator\" content=\"campaign report\">";

// run_figures: one per model.runs, in its order.
std::string report_page(const ReportModel& model, const StudyFigures& figures,
                        const std::vector<const ReportFigures::RunFigure*>& run_figures);

}  // namespace campaign::html
