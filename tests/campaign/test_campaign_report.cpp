// `campaign report` on a database of known rows (report_fixture.hpp): every table's
// cells are those `campaign export` prints, the "~" cells are marked, the paper's values
// stand beside ours, failed runs show their reasons and logs, each figure is one inline
// SVG; a study without runs gives a clear message and exit code 3; --out is refused
// where it would replace anything but a report. Needs gnuplot, as campaign plot does.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "cli_runner.hpp"
#include "report/atomic_file.hpp"
#include "report/html/inline_svg.hpp"
#include "report_fixture.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

namespace {

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\n"), b = s.find_last_not_of(" \t\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::string unescape(std::string s) {
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}})
    for (std::size_t at; (at = s.find(entity)) != std::string::npos;) s.replace(at, entity.size(), c);
  return s;
}

// The text of an HTML cell without its second line (the paper's value) and tags.
std::string cell_text(const std::string& html) {
  const std::string ours = std::regex_replace(html, std::regex("<br><small class=\"paper\">.*?</small>"), "");
  return trim(unescape(std::regex_replace(ours, std::regex("<[^>]*>"), "")));
}

// What is inside the page's table with this id ("" when there is none).
std::string table_body(const std::string& page, const std::string& id) {
  const std::size_t at = page.find("\" id=\"" + id + "\">");
  if (at == std::string::npos || page.rfind("<table", at) == std::string::npos) return "";
  return page.substr(at, page.find("</table>", at) - at);
}

// Header and rows of the page's table with this id; empty when there is none.
Rows html_table(const std::string& page, const std::string& id) {
  const std::string body = table_body(page, id);
  Rows rows;
  const std::regex row("<tr[^>]*>(.*?)</tr>"), cell("<t[hd][^>]*>(.*?)</t[hd]>");
  for (auto r = std::sregex_iterator(body.begin(), body.end(), row); r != std::sregex_iterator(); ++r) {
    const std::string cells = (*r)[1];
    std::vector<std::string> out;
    for (auto c = std::sregex_iterator(cells.begin(), cells.end(), cell); c != std::sregex_iterator(); ++c)
      out.push_back(cell_text((*c)[1]));
    rows.push_back(out);
  }
  return rows;
}

// "<attributes> | <text>" of each <td> of the table with this id, in order.
std::vector<std::string> html_cell_tags(const std::string& page, const std::string& id) {
  const std::string body = table_body(page, id);
  REQUIRE(!body.empty());
  std::vector<std::string> out;
  const std::regex td("<td([^>]*)>(.*?)</td>");
  for (auto c = std::sregex_iterator(body.begin(), body.end(), td); c != std::sregex_iterator(); ++c)
    out.push_back(std::string((*c)[1]) + " | " + cell_text((*c)[2]));
  return out;
}

// The Markdown tables of `campaign export`, in order: header and rows of each.
std::vector<Rows> markdown_tables(const std::string& text) {
  std::vector<Rows> tables;
  bool in_table = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|", 0) != 0) {
      in_table = false;
      continue;
    }
    if (line.rfind("|-", 0) == 0) continue;
    if (!in_table) tables.emplace_back();
    in_table = true;
    std::vector<std::string> cells;
    std::size_t from = 1;
    for (std::size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1)
      cells.push_back(trim(line.substr(from, bar - from)));
    tables.back().push_back(cells);
  }
  return tables;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

test_cli::Result report(const report_fixture::Files& f, const fs::path& out, std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"report", f.study.string(), "--db", f.db.string(), "--out", out.string(),
                                   "--work-dir", f.work.string()};
  args.insert(args.end(), more.begin(), more.end());
  return test_cli::run(args);
}

// The fixture's report, written without a complaint; its page.
std::string written_report(const report_fixture::Files& f) {
  const fs::path out = f.dir / "report.html";
  const test_cli::Result r = report(f, out);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("10 runs, 14 figures"));
  return read(out);
}

test_cli::Result export_md(const report_fixture::Files& f, const std::string& table) {
  return test_cli::run({"export", f.study.string(), "--table", table, "--db", f.db.string()});
}

}  // namespace

TEST_CASE("campaign report: every table's cells are the ones campaign export prints", "[report]") {
  const report_fixture::Files f = report_fixture::make("report_tables");
  const std::string page = written_report(f);

  const std::vector<Rows> change = markdown_tables(export_md(f, "percent-change").out);
  REQUIRE(change.size() == 4);  // 2 slips x drawbar pull, torque
  const char* ids[] = {"change-drawbar-pull-0.05", "change-torque-0.05", "change-drawbar-pull-0.30",
                       "change-torque-0.30"};
  for (int k = 0; k < 4; ++k) {
    INFO(ids[k]);
    CHECK(html_table(page, ids[k]) == change[static_cast<std::size_t>(k)]);
  }
  const std::vector<Rows> spread = markdown_tables(export_md(f, "spread").out);
  REQUIRE(spread.size() == 1);
  CHECK(spread[0].size() == 1 + 2 * report_fixture::kDone);  // header; each done run, pull and torque
  CHECK(html_table(page, "spread-table") == spread[0]);

  const std::vector<Rows> slip = markdown_tables(export_md(f, "slip-curve").out);
  REQUIRE(slip.size() == 1);
  const Rows html_slip = html_table(page, "slip-curve-table");
  REQUIRE(html_slip.size() == slip[0].size());
  for (std::size_t k = 0; k < slip[0].size(); ++k) {
    // ours first, as export prints them; then the paper's flat MER means (PAPER.md §7)
    const std::vector<std::string> ours(html_slip[k].begin(), html_slip[k].begin() + slip[0][k].size());
    CHECK(ours == slip[0][k]);
  }
  CHECK(html_slip[1][6] == "-11.02");  // slip 0.05: drawbar pull, torque
  CHECK(html_slip[1][7] == "-1.17");
  CHECK(html_slip[2][6] == "8.56");
  CHECK(html_slip[2][7] == "3.45");
}

TEST_CASE("campaign report marks the cells within two standard errors and shows the paper's values", "[report]") {
  const std::string page = written_report(report_fixture::make("report_marks"));
  int marked = 0, clear = 0;
  for (const char* id : {"change-drawbar-pull-0.05", "change-torque-0.05", "change-drawbar-pull-0.30",
                         "change-torque-0.30"})
    for (const std::string& td : html_cell_tags(page, id)) {
      INFO(id << ": " << td);
      const std::string text = td.substr(td.find(" | ") + 3);
      if (td.find(" | ") == 0 || text == "-") continue;  // the amplitude column, a missing cell
      const bool tilde = text.find(" ~") != std::string::npos;
      CHECK(tilde == (td.find("class=\"within-2se\"") != std::string::npos));
      (tilde ? marked : clear) += 1;
    }
  // the drawbar pull at ω_p 16.1 (errors of 3 N) is within 2 SE, the rest is clear
  CHECK(marked == 3);
  CHECK(clear == 9);
  // PAPER.md §7's changes at their cells: +15 % pull and +35 % torque at slip 0.05, A 19.5
  // mm, ω_p 32.2; -5 % torque at slip 0.05, A 6.5 mm, ω_p 16.1
  const Rows pull = html_table(page, "change-drawbar-pull-0.05");
  REQUIRE(pull.size() == 3);
  CHECK_THAT(page, Contains("paper: up to +15 %"));
  CHECK_THAT(page, Contains("paper: up to +35 %"));
  CHECK_THAT(page, Contains("paper: down to −5 %"));
  const std::vector<std::string> tags = html_cell_tags(page, "change-drawbar-pull-0.05");
  // row 19.5 mm, column 32.2 rad/m holds the published value; nothing else in that table does
  CHECK(count(page.substr(page.find("id=\"change-drawbar-pull-0.05\"")), "paper: up to +15 %") == 1);
  CHECK(count(page, "small class=\"paper\"") == 3);
  CHECK(tags.size() == 6);
}

TEST_CASE("campaign report: the header, failed runs with their logs, every run and its figure", "[report]") {
  const std::string page = written_report(report_fixture::make("report_runs"));
  // text from the study file and the database is text, never markup
  CHECK_THAT(page, Contains("Known rows for the report tests &lt;b&gt;&amp; a tag that must stay text&lt;/b&gt;"));
  CHECK_THAT(page, Contains("0.1.0 at commit abc1234 (8 runs)"));
  CHECK_THAT(page, Contains("testhost, 1 thread(s) a run (8 runs)"));
  // the other preset's 10 runs are not run: the plan's cost model projects them
  const Rows projection = html_table(page, "projection");
  REQUIRE(projection.size() == 3);  // header, default (2 runs left), deeper
  CHECK(projection[1][0] == "default");
  CHECK(projection[1][3] == "2");
  CHECK(projection[2][0] == "deeper");
  CHECK(projection[2][3] == "10");
  // the failed run: its reason and the last 20 lines of its log
  CHECK_THAT(page, Contains(report_fixture::kFailure));
  CHECK_THAT(page, Contains("log line 29"));
  CHECK_THAT(page, Contains("log line 10\n"));
  CHECK(page.find("log line 9\n") == std::string::npos);
  // every run: a row of the sortable table, linking to its section
  const Rows runs = html_table(page, "runs");
  REQUIRE(runs.size() == 1 + report_fixture::kRuns);
  CHECK(runs[0][3] == "drawbar pull (N)");
  CHECK(count(page, "<tr data-key=\"") == report_fixture::kRuns);
  CHECK(count(page, "<section class=\"run\" id=\"run-") == report_fixture::kRuns);
  CHECK(count(page, "<a href=\"#run-") >= report_fixture::kRuns);
  CHECK_THAT(page, Contains("<table class=\"data sortable\" id=\"runs\">"));
  CHECK_THAT(page, Contains("<th scope=\"col\" data-sort=\"num\" title=\"click to sort\">drawbar pull (N)</th>"));
  // figures: each one inline SVG, its XML prolog gone, its ids its own
  CHECK(count(page, "<figure class=\"plot\"") == report_fixture::kStudyFigures + report_fixture::kRunFigures);
  CHECK(count(page, "<svg") == report_fixture::kStudyFigures + report_fixture::kRunFigures);
  CHECK(page.find("<?xml") == std::string::npos);
  CHECK_THAT(page, Contains("no series samples in the database for this run"));
  CHECK_THAT(page, Contains("no series: the run is pending"));
  std::set<std::string> ids;
  const std::regex id(" id=[\"']([^\"']+)[\"']");
  for (auto m = std::sregex_iterator(page.begin(), page.end(), id); m != std::sregex_iterator(); ++m) {
    INFO((*m)[1]);
    CHECK(ids.insert((*m)[1]).second);
  }
  // nothing the page would load: a policy that forbids it, no external reference
  CHECK_THAT(page, Contains("Content-Security-Policy\" content=\"default-src 'none'"));
  CHECK(page.find("src=") == std::string::npos);
  CHECK(page.find("<link") == std::string::npos);
  CHECK(page.find("href=\"http") == std::string::npos);
}

TEST_CASE("campaign report of a ladder shows the accuracy-cost table as export prints it", "[report]") {
  const fs::path dir = fs::path(WHEELSOIL_TEST_TMP) / "report_ladder";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path study_file = dir / "ladder.yaml", db = dir / "campaign.db";
  std::ofstream(study_file) << known_runs::kLadderStudy;
  {
    campaign::CampaignStore store = campaign::CampaignStore::open(db);
    const campaign::Study study = campaign::load_study(study_file.string());
    store.register_study(study);
    for (int k = 0; k < 3; ++k) {
      campaign::RunOutcome o = known_runs::outcome(10.0 + k, 2.0 + k);
      o.soil_particles = 80000 >> (3 * k);
      o.cpu_seconds = 3600.0 / (k + 1);
      store.record_outcome(study.runs[static_cast<std::size_t>(k)].id, o, 1);
    }
  }
  const fs::path out = dir / "report.html";
  const test_cli::Result r = test_cli::run({"report", study_file.string(), "--db", db.string(), "--out", out.string()});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const std::string page = read(out);
  const std::vector<Rows> md = markdown_tables(
      test_cli::run({"export", study_file.string(), "--table", "accuracy-cost", "--db", db.string()}).out);
  REQUIRE(md.size() == 1);
  CHECK(md[0].size() == 4);
  CHECK(html_table(page, "accuracy-cost-table") == md[0]);
  CHECK_THAT(page, Contains("id=\"fig-accuracy-cost\""));
  CHECK(page.find("id=\"change-") == std::string::npos);  // a ladder's runs are not profiles
}

TEST_CASE("campaign report: no runs, no database and a bad --out are refused without a page", "[report]") {
  const report_fixture::Files f = report_fixture::make("report_refuse");
  const std::string db_bytes = read(f.db), study_bytes = read(f.study);

  // a study the database has never seen: a clear message, exit 3, nothing written
  const fs::path other = f.dir / "other.yaml";
  std::ofstream(other) << "study: never_run\nscene:\n  experiment: slip_drive\n  wheel: {type: ding}\n"
                           "  drive: {slip: 0.1}\n";
  const fs::path none = f.dir / "none.html";
  const test_cli::Result empty = test_cli::run({"report", other.string(), "--db", f.db.string(), "--out", none.string()});
  CHECK(empty.code == 3);
  CHECK_THAT(empty.err, Contains("study never_run preset base has no runs in " + f.db.string()));
  CHECK_THAT(empty.err, Contains("no report written"));
  CHECK_FALSE(fs::exists(none));
  const test_cli::Result no_db = test_cli::run({"report", f.study.string(), "--db", (f.dir / "nope.db").string()});
  CHECK(no_db.code == 2);
  CHECK_THAT(no_db.err, Contains("no database"));
  CHECK_FALSE(fs::exists(f.dir / "nope.db"));

  const fs::path missing_folder = f.dir / "no" / "such" / "report.html";
  const test_cli::Result folder = report(f, missing_folder);
  CHECK(folder.code == 2);
  CHECK_THAT(folder.err, Contains("the folder " + (f.dir / "no" / "such").string() + " of --out"));
  CHECK_FALSE(fs::exists(f.dir / "no"));

  // the database itself, by its name, another spelling of it and a link to it
  fs::create_symlink(f.db, f.dir / "link.html");
  for (const fs::path& target : {f.db, f.dir / "." / "campaign.db", f.dir / "link.html"}) {
    INFO(target);
    const test_cli::Result db = report(f, target);
    CHECK(db.code == 2);
    CHECK_THAT(db.err, Contains("is the database"));
  }
  const test_cli::Result study = report(f, f.study);
  CHECK(study.code == 2);
  CHECK_THAT(study.err, Contains("is the study file"));
  const fs::path notes = f.dir / "notes.html";
  std::ofstream(notes) << "<html>my own notes</html>\n";
  const test_cli::Result mine = report(f, notes);
  CHECK(mine.code == 2);
  CHECK_THAT(mine.err, Contains("exists and is not a campaign report; refusing to replace it"));
  CHECK(read(notes) == "<html>my own notes</html>\n");
  CHECK(read(f.db) == db_bytes);
  CHECK(read(f.study) == study_bytes);

  // a previous report is replaced, whole
  const fs::path out = f.dir / "report.html";
  REQUIRE(report(f, out).code == 0);
  const test_cli::Result again = report(f, out);
  CHECK(again.code == 0);
  CHECK(read(out).find("</html>") != std::string::npos);
  for (const auto& e : fs::directory_iterator(f.dir)) CHECK(e.path().extension() != ".tmp");  // no leftovers
  CHECK(read(f.db) == db_bytes);  // the report only reads
}

TEST_CASE("campaign report: a figure gnuplot cannot draw is named, and the page still written", "[report]") {
  const report_fixture::Files f = report_fixture::make("report_gnuplot");
  const fs::path out = f.dir / "report.html";
  const test_cli::Result r = report(f, out, {"--gnuplot", "/nonexistent/gnuplot"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("not drawn: percent-change-drawbar-pull: could not run /nonexistent/gnuplot"));
  const std::string page = read(out);
  CHECK(count(page, "<svg") == 0);
  CHECK_THAT(page, Contains("could not run /nonexistent/gnuplot"));
  CHECK(html_table(page, "runs").size() == 1 + report_fixture::kRuns);
}

TEST_CASE("inline_svg: prolog dropped, ids and references prefixed, empty groups gone", "[report]") {
  const std::string svg = R"(<?xml version="1.0" encoding="utf-8"  standalone="no"?>
<svg width="10" height="10" xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink">
<title>Gnuplot</title>
<g id="gnuplot_canvas">
<defs><circle id='gpPt5' r='1'/><use xlink:href='#gpPt5' id='gpPt6'/>
<pattern id='gpPat1' width='8' height='8'><path d='M0,0'/></pattern></defs>
<g fill="none" color="black">
</g>
<polygon fill = 'url(#gpPat1)' points = '0,0 1,1'/><use xlink:href='#gpPt6' color='#2166ac'/>
</g>
</svg>
)";
  const std::string out = campaign::html::inline_svg(svg, "f1-", "a <figure>");
  CHECK(out.rfind("<svg", 0) == 0);
  CHECK(out.find("<?xml") == std::string::npos);
  CHECK_THAT(out, Contains("<title>a &lt;figure&gt;</title>"));
  CHECK_THAT(out, Contains("<g id=\"f1-gnuplot_canvas\">"));
  CHECK_THAT(out, Contains("<circle id='f1-gpPt5' r='1'/><use xlink:href='#f1-gpPt5' id='f1-gpPt6'/>"));
  CHECK_THAT(out, Contains("fill = 'url(#f1-gpPat1)'"));
  CHECK_THAT(out, Contains("xlink:href='#f1-gpPt6' color='#2166ac'"));  // a colour is not an id
  CHECK(out.find("<g fill=\"none\"") == std::string::npos);
  CHECK(out.size() > 0);
  CHECK(out.substr(out.size() - 6) == "</svg>");
  CHECK_THROWS_WITH(campaign::html::inline_svg("<html></html>", "x", "y"), Contains("not an SVG image"));
}

TEST_CASE("write_file_atomically replaces a file whole and leaves nothing behind", "[report]") {
  const fs::path dir = fs::path(WHEELSOIL_TEST_TMP) / "atomic_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "page.html";
  campaign::write_file_atomically(file, "first\n");
  campaign::write_file_atomically(file, "second\n");
  CHECK(read(file) == "second\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.exists() ? 1 : 0;
  CHECK(entries == 1);
  CHECK_THROWS_WITH(campaign::write_file_atomically(dir / "missing" / "x.html", "x"),
                    Contains("cannot create " + (dir / "missing").string()));
}
