#include "report/html/study_report.hpp"

#include <fmt/format.h>

#include <fstream>

#include "report/atomic_file.hpp"
#include "report/html/report_page.hpp"

namespace campaign::html {

namespace {

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

bool is_report(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find(kReportMarker) != std::string::npos;
}

}  // namespace

std::string refuse_report_target(const std::filesystem::path& out, const std::filesystem::path& db,
                                 const std::filesystem::path& study_file) {
  if (out.empty() || out.filename().empty()) return fmt::format("--out '{}' names no file", out.string());
  const std::filesystem::path folder = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(folder))
    return fmt::format("the folder {} of --out {} does not exist (create it first)", folder.string(), out.string());
  for (const std::string suffix : {"", "-wal", "-shm", "-journal"})
    if (same_file(out, db.string() + suffix))
      return fmt::format("--out {} is the database {}{}; refusing to overwrite it", out.string(), db.string(), suffix);
  if (!study_file.empty() && same_file(out, study_file))
    return fmt::format("--out {} is the study file; refusing to overwrite it", out.string());
  if (std::filesystem::exists(out)) {
    if (!std::filesystem::is_regular_file(out)) return fmt::format("--out {} exists and is not a file", out.string());
    if (!is_report(out))
      return fmt::format("{} exists and is not a campaign report; refusing to replace it (remove it, or choose "
                         "another --out)", out.string());
  }
  return "";
}

StudyReport::StudyReport(ReportOptions options) : o_(std::move(options)), figures_(o_.gnuplot) {}

WrittenReport StudyReport::write() {
  SqliteDb db = SqliteDb::open(o_.db, OpenMode::ReadOnly);
  const ReportModel model = read_report_model(db, o_.inputs);
  const StudyFigures& study = figures_.study_figures(db, model);
  WrittenReport written;
  written.runs = static_cast<int>(model.runs.size());
  written.figures = static_cast<int>(study.drawn.size());
  for (const NotDrawn& n : study.not_drawn)
    if (n.failed) written.failed_figures.push_back(n.name + ": " + n.why);
  std::vector<const ReportFigures::RunFigure*> runs;
  for (const RunRecord& r : model.runs) {
    const ReportFigures::RunFigure& f = figures_.run_figure(db, model, r);
    written.figures += f.drawn ? 1 : 0;
    if (!f.drawn && r.has_series) written.failed_figures.push_back("run-series of " + r.id + ": " + f.why);
    runs.push_back(&f);
  }
  write_file_atomically(o_.out, report_page(model, study, runs));
  return written;
}

}  // namespace campaign::html
