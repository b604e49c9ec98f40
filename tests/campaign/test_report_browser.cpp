// The study report in a real browser (label `browser`): Debian's chromium, headless,
// with networking disabled (`unshare -n`), opens the page `campaign report` writes and
// browser/check_report.py checks its DOM, that it requests no URL and logs no error,
// and that clicking a header of the runs table sorts the rows. The same checks fail on
// a page whose sorting script is broken or that refers to a URL, and pass on the
// committed report of results/. Needs chromium: WHEELSOIL_WITH_BROWSER=1
// scripts/install-deps.sh (what .ci/run does), and root for the network namespace.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "report_fixture.hpp"
#include "store/sqlite_db.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

struct Checked {
  int code;
  std::string output;
};

// check_report.py on this page, in a network namespace of its own (loopback only, down).
Checked check_in_browser(const fs::path& page, int runs, int figures, const std::string& extra = "") {
  const std::string command = fmt::format(
      "unshare -n python3 '{}/tests/campaign/browser/check_report.py' '{}' --runs {} --figures {} {} 2>&1",
      WHEELSOIL_SOURCE_DIR, page.string(), runs, figures, extra);
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The page with `from` replaced by `to` (once), as another file.
fs::path altered(const fs::path& page, const std::string& from, const std::string& to, const std::string& name) {
  std::string text = read(page);
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  const fs::path out = page.parent_path() / name;
  std::ofstream(out, std::ios::binary) << text;
  return out;
}

constexpr int kFigures = report_fixture::kStudyFigures + report_fixture::kRunFigures;
constexpr const char* kTables =
    "--tables runs projection problems change-drawbar-pull-0.05 change-torque-0.30 spread-table slip-curve-table";

fs::path fixture_report(const std::string& name) {
  const report_fixture::Files f = report_fixture::make(name);
  const fs::path out = f.dir / "report.html";
  const test_cli::Result r = test_cli::run({"report", f.study.string(), "--db", f.db.string(), "--out", out.string(),
                                            "--work-dir", f.work.string()});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  return out;
}

}  // namespace

TEST_CASE("the report in headless chromium: its DOM, no request, no error, and sorting by a click", "[browser]") {
  const fs::path page = fixture_report("browser_report");
  const Checked c = check_in_browser(page, report_fixture::kRuns, kFigures, kTables);
  INFO(c.output);
  CHECK(c.code == 0);
  CHECK_THAT(c.output, Contains("all checks passed"));
  CHECK_THAT(c.output, Contains("ok    a click on the header changed the order of the rows"));
}

TEST_CASE("the browser checks fail on a broken sort, a URL, and a wrong count", "[browser]") {
  const fs::path page = fixture_report("browser_broken");
  {
    const Checked c = check_in_browser(altered(page, "rows.sort(", "rows.sortt(", "broken_sort.html"),
                                       report_fixture::kRuns, kFigures);
    INFO(c.output);
    CHECK(c.code == 1);
    CHECK_THAT(c.output, Contains("FAIL  a click on the header changed the order of the rows"));
    CHECK_THAT(c.output, Contains("FAIL  still no console error after the clicks"));
  }
  {
    const Checked c = check_in_browser(
        altered(page, "<body>", "<body><img src=\"http://192.0.2.1/logo.png\" alt=\"\">", "with_url.html"),
        report_fixture::kRuns, kFigures);
    INFO(c.output);
    CHECK(c.code == 1);
    CHECK_THAT(c.output, Contains("FAIL  dump-dom: no reference to any URL"));
    CHECK_THAT(c.output, Contains("FAIL  loading requested no URL but the page; requested ['http://192.0.2.1/logo.png']"));
    CHECK_THAT(c.output, Contains("FAIL  no console error or exception"));
  }
  {
    const Checked c = check_in_browser(page, report_fixture::kRuns + 1, kFigures - 1);
    INFO(c.output);
    CHECK(c.code == 1);
    CHECK_THAT(c.output, Contains(fmt::format("FAIL  dump-dom: {} rows in the table of runs", report_fixture::kRuns)));
    CHECK_THAT(c.output, Contains(fmt::format("FAIL  dump-dom: {} figures", kFigures)));
  }
}

TEST_CASE("the committed report of results/ passes the same checks", "[browser]") {
  const fs::path page = fs::path(WHEELSOIL_SOURCE_DIR) / "results" / "rough_terrain.html";
  REQUIRE(fs::exists(page));
  // what the page must show, counted in the committed database (opened read-only)
  campaign::SqliteDb db = campaign::SqliteDb::open(fs::path(WHEELSOIL_SOURCE_DIR) / "results" / "campaign.db",
                                                   campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(
      "SELECT COUNT(*), SUM(EXISTS (SELECT 1 FROM series_samples s WHERE s.run_id = m.run_id)) FROM study_runs m "
      "WHERE m.study = 'rough_terrain' AND m.preset = 'default'");
  REQUIRE(q.step());
  const int runs = static_cast<int>(q.column_int64(0)), with_series = static_cast<int>(q.column_int64(1));
  CHECK(runs == 63);
  // the rough-terrain study's 7 figures (as report_fixture's) and one series figure a run
  const Checked c = check_in_browser(page, runs, report_fixture::kStudyFigures + with_series,
                                     "--tables runs projection change-drawbar-pull-0.05 spread-table slip-curve-table");
  INFO(c.output);
  CHECK(c.code == 0);
  CHECK_THAT(c.output, Contains("all checks passed"));
}
