#include "report/html/report_page.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <map>
#include <set>

#include "plot/published.hpp"
#include "report/html/html_table.hpp"

namespace campaign::html {

namespace {

// The page's look: readable tables, "~" cells hatched, figures as wide as the page.
constexpr const char* kStyle = R"css(
body { font: 14px/1.45 system-ui, "Segoe UI", "DejaVu Sans", Arial, sans-serif; color: #1a1a1a;
       max-width: 1280px; margin: 0 auto; padding: 0 20px 48px; }
header { border-bottom: 3px solid #2166ac; padding-bottom: 6px; }
h1 { font-size: 24px; margin: 18px 0 2px; }
h2 { font-size: 19px; margin: 30px 0 8px; border-bottom: 1px solid #c8c8c8; }
h3 { font-size: 15px; margin: 18px 0 6px; }
nav { margin: 8px 0; } nav a { margin-right: 14px; }
p.description { font-size: 15px; margin: 4px 0 10px; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 1px 18px; margin: 6px 0; }
dl.facts dt { font-weight: 600; color: #444; } dl.facts dd { margin: 0; }
table.data { border-collapse: collapse; margin: 6px 0 16px; font-variant-numeric: tabular-nums; }
table.data caption { text-align: left; font-weight: 600; padding: 4px 0; }
table.data th, table.data td { border: 1px solid #d0d0d0; padding: 3px 8px; text-align: right; vertical-align: top; }
table.data th { background: #eef2f7; text-align: center; }
table.data td:first-child { text-align: left; }
table.sortable th { cursor: pointer; user-select: none; }
table.sortable th:hover { background: #dde6f0; }
table.sortable th[aria-sort="ascending"]::after { content: " \25B2"; }
table.sortable th[aria-sort="descending"]::after { content: " \25BC"; }
table#runs td.label { text-align: left; max-width: 30em; }
td.within-2se, span.within-2se { color: #555;
  background: repeating-linear-gradient(45deg, #f4f4f4 0 4px, #d9d9d9 4px 6px); }
small.paper { color: #b2182b; }
.st-done { color: #1b7837; } .st-failed { color: #b2182b; font-weight: 600; }
.st-interrupted { color: #b35806; } .st-running { color: #2166ac; } .st-queued { color: #4393c3; } .st-pending { color: #777; }
figure.plot { margin: 10px 0 22px; }
figure.plot svg { display: block; max-width: 100%; height: auto; border: 1px solid #e2e2e2; }
figcaption { color: #444; font-size: 13px; max-width: 70em; }
pre.log { background: #f6f6f6; border: 1px solid #e2e2e2; padding: 6px; overflow-x: auto; font-size: 12px; }
section.run { border-top: 1px solid #e3e3e3; margin-top: 14px; }
p.note, ul.not-drawn { color: #444; font-size: 13px; max-width: 80em; }
)css";

// Sorting: a click on a header orders the body's rows by that column (numbers by
// their data-value, missing ones last), a second click reverses.
constexpr const char* kScript = R"js(
document.querySelectorAll("table.sortable").forEach(function (table) {
  var heads = table.tHead.rows[0].cells;
  Array.prototype.forEach.call(heads, function (th, column) {
    th.addEventListener("click", function () {
      var numeric = th.getAttribute("data-sort") === "num";
      var up = th.getAttribute("aria-sort") !== "ascending";
      var key = function (row) {
        var cell = row.cells[column];
        var v = cell.hasAttribute("data-value") ? cell.getAttribute("data-value") : cell.textContent;
        return numeric ? parseFloat(v) : v;
      };
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (numeric && (isNaN(x) || isNaN(y))) return isNaN(x) - isNaN(y);
        var order = numeric ? x - y : x.localeCompare(y);
        return up ? order : -order;
      });
      rows.forEach(function (row) { body.appendChild(row); });
      Array.prototype.forEach.call(heads, function (h) { h.removeAttribute("aria-sort"); });
      th.setAttribute("aria-sort", up ? "ascending" : "descending");
    });
  });
});
)js";

// The report loads nothing: no script, style, font or image from anywhere but itself.
constexpr const char* kPolicy =
    "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:";

std::string utc(double unix_seconds) {
  if (!std::isfinite(unix_seconds) || unix_seconds <= 0) return "-";
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::string duration(double seconds) {
  if (!std::isfinite(seconds)) return "-";
  if (seconds < 120) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200) return fmt::format("{:.1f} min", seconds / 60);
  return fmt::format("{:.2f} h", seconds / 3600);
}

std::string key_of(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }

std::string status_class(RunStatus status) { return fmt::format("st-{}", status_text(status)); }
std::string status_word(RunStatus status) { return std::string(status_text(status)); }

// "0.1.0 at 9eb315d2 (40 runs), ..." from a value per run
std::string counted(const std::vector<std::string>& values) {
  std::map<std::string, int> n;
  for (const std::string& v : values)
    if (!v.empty()) ++n[v];
  if (n.empty()) return "-";
  std::string out;
  for (const auto& [v, k] : n) out += fmt::format("{}{} ({} run{})", out.empty() ? "" : "; ", v, k, k == 1 ? "" : "s");
  return out;
}

Cell plain(std::string text) { return {std::move(text), "", "", "", ""}; }
Cell classed(std::string text, std::string css_class) { return {std::move(text), std::move(css_class), "", "", ""}; }
Cell sorted_by(std::string text, double key) { return {std::move(text), "", key_of(key), "", ""}; }
Cell link(std::string text, std::string href) { return {std::move(text), "", "", std::move(href), ""}; }

std::string fact(const std::string& name, const std::string& value_html) {
  return fmt::format("<dt>{}</dt><dd>{}</dd>\n", escape(name), value_html);
}

std::string figure_html(const InlineFigure& f, const std::string& id) {
  std::string caption = escape(f.description);
  for (const std::string& n : f.notes) caption += "<br>" + escape(n);
  return fmt::format("<figure class=\"plot\" id=\"{}\" data-figure=\"{}\">\n{}\n<figcaption>{}</figcaption></figure>\n",
                     escape(id), escape(f.name), f.svg, caption);
}

class Page {
 public:
  Page(const ReportModel& m, const StudyFigures& f, const std::vector<const ReportFigures::RunFigure*>& r)
      : m_(m), figures_(f), run_figures_(r) {}

  std::string html() {
    std::string body = header() + status() + change() + spread() + slip_curve() + accuracy_cost() + other_figures() +
                       runs_table() + run_sections();
    return fmt::format(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n{}\n"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"{}\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n{}<script>{}</script>\n</body>\n</html>\n",
        kReportMarker, kPolicy, escape(fmt::format("{} ({}): campaign report", m_.in.study, m_.in.preset)), kStyle,
        body, kScript);
  }

 private:
  // the figure of this name, once: the sections take theirs, other_figures() the rest
  std::string take_figure(const std::string& name) {
    for (const InlineFigure& f : figures_.drawn)
      if (f.name == name && shown_.insert(name).second) return figure_html(f, "fig-" + name);
    return "";
  }

  std::string header() {
    std::vector<std::string> engines, hosts;
    double first = INFINITY, last = 0, wall = 0, cpu = 0;
    for (const RunRecord& r : m_.runs) {
      if (!r.engine_version.empty()) engines.push_back(fmt::format("{} at commit {}", r.engine_version, r.git_commit));
      if (!r.host.empty()) hosts.push_back(fmt::format("{}, {} thread(s) a run", r.host, r.threads));
      if (std::isfinite(r.started_at)) first = std::min(first, r.started_at);
      if (std::isfinite(r.finished_at)) last = std::max(last, r.finished_at);
      if (std::isfinite(r.wall_seconds)) wall += r.wall_seconds;
      if (std::isfinite(r.cpu_seconds)) cpu += r.cpu_seconds;
    }
    std::string facts = fact("study file", escape(m_.file.empty() ? "-" : m_.file)) +
                        fact("database", escape(m_.db_path)) + fact("runs", counts_html()) +
                        fact("ran", escape(fmt::format("{} to {} (each run's times: table of runs)", utc(first), utc(last)))) +
                        fact("engine", escape(counted(engines))) + fact("machine", escape(counted(hosts))) +
                        fact("time of the runs", escape(fmt::format("{} wall, {} CPU (summed over runs and attempts)",
                                                                    duration(wall), duration(cpu)))) +
                        fact("generated", escape(fmt::format("{} by {}", utc(m_.generated_at), m_.in.generator))) +
                        fact("command", "<code>" + escape(m_.in.command) + "</code>");
    return fmt::format(
        "<header>\n<h1>Study {} &middot; preset {}</h1>\n<p class=\"description\">{}</p>\n<dl class=\"facts\">\n{}</dl>\n"
        "{}</header>\n{}",
        escape(m_.in.study), escape(m_.in.preset), escape(m_.description), facts, projection(), navigation());
  }

  std::string counts_html() const {
    std::string out = fmt::format("{} in all:", m_.runs.size());
    using S = RunStatus;
    for (const S s : {S::kDone, S::kFailed, S::kInterrupted, S::kRunning, S::kQueued, S::kPending}) {
      const auto it = m_.counts.find(s);
      const int n = it == m_.counts.end() ? 0 : it->second;
      // queued exists only with a scheduler: said when there are some
      if (n == 0 && s == S::kQueued) continue;
      out += n > 0 ? fmt::format(" <span class=\"{}\">{} {}</span>", status_class(s), n, status_text(s))
                   : fmt::format(" 0 {}", status_text(s));
    }
    return out;
  }

  std::string projection() const {
    if (m_.in.presets.empty())
      return "<p class=\"note\">No cost projection: give the study file (not its name) to project the presets "
             "not yet run.</p>\n";
    if (m_.projection.empty()) return "<p class=\"note\">Every preset of the study is done.</p>\n";
    HtmlTable t;
    t.id = "projection";
    t.caption = "Cost projection of the presets not yet run (as campaign plan estimates it)";
    t.header = {"preset", "runs", "done", "to run", "core-hours~", fmt::format("wall on {} core(s) here~", m_.cores)};
    for (const PresetCost& p : m_.projection)
      t.rows.push_back({plain(p.preset), plain(std::to_string(p.runs)), plain(std::to_string(p.done)),
                        plain(std::to_string(p.runs - p.done)), plain(fmt::format("{:.2f}", p.core_seconds_left / 3600)),
                        plain(duration(estimated_wall_seconds(p, m_.cores)))});
    return render(t) + fmt::format("<p class=\"note\">Beds not included; {}.</p>\n", escape(m_.cost_source));
  }

  std::string navigation() const {
    std::string links = "<a href=\"#status\">status</a>";
    if (m_.rough) links += "<a href=\"#change\">change against flat</a><a href=\"#spread\">spread</a>";
    if (!m_.slip_curve.empty()) links += "<a href=\"#slip-curve\">slip curve</a>";
    if (m_.ladder) links += "<a href=\"#accuracy-cost\">accuracy and cost</a>";
    links += "<a href=\"#figures\">other figures</a><a href=\"#runs\">every run</a>";
    return "<nav>" + links + "</nav>\n";
  }

  std::string status() const {
    std::string out = "<h2 id=\"status\">Status</h2>\n<p>" + counts_html() + "</p>\n";
    HtmlTable t;
    t.id = "problems";
    t.header = {"run", "label", "status", "attempts", "reason"};
    std::string logs;
    for (const RunRecord& r : m_.runs) {
      if (r.status == RunStatus::kDone || r.status == RunStatus::kPending) continue;
      t.rows.push_back({link(r.id, "#run-" + r.id), plain(r.label), classed(status_word(r.status), status_class(r.status)),
                        plain(std::to_string(r.attempts)), plain(reason(r))});
      if (r.status == RunStatus::kFailed || r.status == RunStatus::kInterrupted) logs += log_tail(r);
    }
    if (t.rows.empty()) return out + "<p class=\"note\">No run has failed or been interrupted; none is running or queued.</p>\n";
    return out + render(t) + logs;
  }

  // The status table's last column: why a run failed or stopped, or where it is now.
  static std::string reason(const RunRecord& r) {
    const std::string job = r.job_id.empty() ? "" : " as job " + r.job_id;
    if (r.status == RunStatus::kRunning) return "running since " + utc(r.started_at) + job;
    if (r.status == RunStatus::kQueued) return "queued" + job + " since " + utc(r.started_at);
    return r.error.empty() ? "-" : r.error;
  }

  static std::string log_tail(const RunRecord& r) {
    if (r.log_tail.empty())
      return fmt::format("<p class=\"note\">Run {}: no log at {} (the work folder is elsewhere? pass --work-dir)</p>\n",
                         escape(r.id), escape(r.log_file.string()));
    std::string log;
    for (const std::string& line : r.log_tail) log += escape(line) + "\n";
    return fmt::format("<details class=\"log\" open><summary>run {}: the last lines of {}</summary>\n"
                       "<pre class=\"log\">{}</pre></details>\n", escape(r.id), escape(r.log_file.string()), log);
  }

  std::string change() {
    if (!m_.rough) return "";
    std::string out = "<h2 id=\"change\">Change against the flat control (Figs. 12b, 13b)</h2>\n";
    if (!m_.percent_change_error.empty())
      return out + "<p class=\"note\">No table: " + escape(m_.percent_change_error) + "</p>\n";
    if (m_.percent_change.by_slip.empty())
      out += "<p class=\"note\">No rough run has a done flat control of its slip yet.</p>\n";
    const std::vector<double> amplitudes(m_.percent_change.amplitudes.begin(), m_.percent_change.amplitudes.end());
    const std::vector<double> wavenumbers(m_.percent_change.wavenumbers.begin(), m_.percent_change.wavenumbers.end());
    for (const PercentChangeTable& pt : percent_change_tables(m_.percent_change, TableFormat::kMarkdown)) {
      HtmlTable t = html_table(pt.table, fmt::format("change-{}-{:.2f}", pt.torque ? "torque" : "drawbar-pull", pt.slip),
                               pt.title);
      const auto& cells = m_.percent_change.by_slip.at(pt.slip);
      for (std::size_t row = 0; row < t.rows.size(); ++row)
        for (std::size_t col = 1; col < t.rows[row].size(); ++col)
          mark_change(t.rows[row][col], cells, pt, amplitudes[row], wavenumbers[col - 1]);
      out += render(t);
    }
    out += "<p class=\"note\">" + escape(kPercentChangeNote) +
           " Hatched cells: <span class=\"within-2se\">within two standard errors</span>. In red: the values "
           "PAPER.md §7 gives from Smith &amp; Peng (2013), the extremes of their figures.</p>\n";
    return out + take_figure("percent-change-drawbar-pull") + take_figure("percent-change-torque");
  }

  static void mark_change(Cell& cell, const std::map<std::pair<double, double>, PercentChangeCell>& cells,
                          const PercentChangeTable& pt, double amplitude, double wavenumber) {
    const auto it = cells.find({amplitude, wavenumber});
    if (it != cells.end()) {
      const double v = pt.torque ? it->second.torque : it->second.drawbar_pull;
      const double se = pt.torque ? it->second.torque_se : it->second.drawbar_pull_se;
      if (within_two_standard_errors(v, se)) cell.css_class = "within-2se";
      cell.sort_key = key_of(v);
    }
    if (const plot::PublishedChange* p =
            plot::published_change(pt.torque ? "torque" : "drawbar_pull", pt.slip, amplitude, wavenumber))
      cell.note = fmt::format("paper: {}", p->words);
  }

  std::string spread() {
    if (!m_.rough) return "";
    return "<h2 id=\"spread\">Spread (Figs. 12a, 13a)</h2>\n<p class=\"note\">Min, quartiles and max of every "
           "sample of each run's averaging window (view spreads, as campaign export --table spread).</p>\n" +
           render(html_table(m_.spread, "spread-table")) + take_figure("spread-drawbar-pull") + take_figure("spread-torque");
  }

  std::string slip_curve() {
    if (m_.slip_curve.empty()) return "";
    HtmlTable t = html_table(slip_curve_table(m_.slip_curve), "slip-curve-table");
    bool published = false;
    for (std::size_t k = 0; k < m_.slip_curve.size(); ++k) {
      const SlipCurveRow& r = m_.slip_curve[k];
      // PAPER.md's flat means are the MER wheel's: the flat controls of a rough drive
      const plot::PublishedPoint* p = r.experiment == "rough_drive" ? plot::published_flat_mer(r.slip) : nullptr;
      published = published || p;
      t.rows[k].push_back(classed(p ? fmt::format("{:.2f}", p->drawbar_pull) : "-", "paper"));
      t.rows[k].push_back(classed(p ? fmt::format("{:.2f}", p->torque) : "-", "paper"));
    }
    t.header.push_back("paper: drawbar pull (N)");
    t.header.push_back("paper: torque (N m)");
    return "<h2 id=\"slip-curve\">Slip curve (Fig. 5)</h2>\n<p class=\"note\">Flat-soil means over the averaging "
           "window ± one standard error (as campaign export --table slip-curve). " +
           std::string(published ? "Paper: Smith &amp; Peng (2013), MER wheel, flat soil, 0.1 m/s (PAPER.md §7)."
                                 : "PAPER.md gives no published numbers for these runs.") +
           "</p>\n" + render(t) + take_figure("slip-curve");
  }

  std::string accuracy_cost() {
    if (!m_.ladder) return "";
    return "<h2 id=\"accuracy-cost\">Accuracy and cost (fidelity ladder)</h2>\n" +
           render(html_table(accuracy_cost_table(m_.accuracy_cost, TableFormat::kMarkdown), "accuracy-cost-table")) +
           "<p class=\"note\">Grains and members: sizes as multiples of the paper's; core-h: the worker's CPU time. "
           "Δ: the run minus the finest run of its scene ± the standard error of the difference; ~ marks a "
           "difference within two standard errors of zero (as campaign export --table accuracy-cost).</p>\n" +
           take_figure("accuracy-cost");
  }

  std::string other_figures() {
    std::string out = "<h2 id=\"figures\">Other figures</h2>\n";
    for (const InlineFigure& f : figures_.drawn) out += take_figure(f.name);
    if (!figures_.not_drawn.empty()) {
      out += "<p class=\"note\">Figures of campaign plot not drawn:</p>\n<ul class=\"not-drawn\">\n";
      for (const NotDrawn& n : figures_.not_drawn)
        out += fmt::format("<li{}><b>{}</b>: {}</li>\n", n.failed ? " class=\"st-failed\"" : "", escape(n.name),
                           escape(n.why));
      out += "</ul>\n";
    }
    return out;
  }

  std::string runs_table() const {
    HtmlTable t;
    t.id = "runs";
    t.sortable = true;
    t.header = {"run", "label", "status", "drawbar pull (N)", "torque (N m)", "sinkage (mm)", "held slip",
                "tracking", "CPU (s)", "wall (s)", "finished"};
    t.numeric = {false, false, false, true, true, true, true, false, true, true, true};
    for (const RunRecord& r : m_.runs) {
      const std::string tracking = r.tracking_ok < 0 ? "-" : r.tracking_ok ? "held" : "did not hold";
      t.rows.push_back({link(r.id, "#run-" + r.id), classed(r.label, "label"),
                        classed(status_word(r.status), status_class(r.status)),
                        sorted_by(error_cell(r.drawbar_pull.mean, r.drawbar_pull.std_error, 2), r.drawbar_pull.mean),
                        sorted_by(error_cell(r.torque.mean, r.torque.std_error, 3), r.torque.mean),
                        sorted_by(error_cell(1e3 * r.sinkage.mean, 1e3 * r.sinkage.std_error, 2), r.sinkage.mean),
                        sorted_by(number_cell(r.held_slip, 4), r.held_slip),
                        classed(tracking, r.tracking_ok == 0 ? "st-failed" : ""),
                        sorted_by(number_cell(r.cpu_seconds, 0), r.cpu_seconds),
                        sorted_by(number_cell(r.wall_seconds, 0), r.wall_seconds),
                        sorted_by(utc(r.finished_at), r.finished_at)});
      t.row_keys.push_back(r.id);
    }
    return "<h2 id=\"runs-table\">Every run</h2>\n<p class=\"note\">Means over each run's averaging window ± "
           "batch-means standard error. Click a column's header to sort by it (again to reverse); a run's id "
           "leads to its section.</p>\n" + render(t);
  }

  std::string run_sections() const {
    std::string out = "<h2 id=\"run-sections\">The runs one by one</h2>\n";
    for (std::size_t k = 0; k < m_.runs.size(); ++k) out += run_section(m_.runs[k], *run_figures_[k]);
    return out;
  }

  static std::string run_section(const RunRecord& r, const ReportFigures::RunFigure& figure) {
    std::string facts = fact("label", escape(r.label)) +
                        fact("status", fmt::format("<span class=\"{}\">{}</span>{}", status_class(r.status),
                                                   status_text(r.status), r.error.empty() ? "" : ": " + escape(r.error))) +
                        fact("attempts", std::to_string(r.attempts)) +
                        fact("ran", escape(fmt::format("{} to {}, {} wall, {} CPU, {} thread(s) on {}", utc(r.started_at),
                                                       utc(r.finished_at), duration(r.wall_seconds),
                                                       duration(r.cpu_seconds), r.threads, r.host.empty() ? "-" : r.host)));
    if (r.status == RunStatus::kDone)
      facts += fact("engine", escape(fmt::format("{} at commit {}", r.engine_version, r.git_commit))) +
               fact("simulated", escape(fmt::format("{:.3f} s; averaging window {:.3f} to {:.3f} s{}", r.simulated_time,
                                                    r.window_start, r.window_end,
                                                    r.resumed_from_step ? fmt::format("; resumed at step {}",
                                                                                      r.resumed_from_step) : ""))) +
               fact("spheres", escape(fmt::format("{} soil, {} wheel members", r.soil_particles, r.wheel_members))) +
               fact("tracking", escape(r.tracking_message.empty() ? "-" : r.tracking_message)) +
               fact("effects", escape(r.effects));
    std::string out = fmt::format("<section class=\"run\" id=\"run-{}\">\n<h3>run {}</h3>\n<dl class=\"facts\">\n{}</dl>\n",
                                  escape(r.id), escape(r.id), facts);
    out += figure.drawn ? figure_html(figure.figure, "series-" + r.id)
                        : "<p class=\"note\">No series figure: " + escape(figure.why) + "</p>\n";
    HtmlTable params;
    params.header = {"physics field", "value"};
    for (const auto& [name, text] : r.params) params.rows.push_back({plain(name), plain(text)});
    out += "<details><summary>physics fields (what the id hashes)</summary>\n" + render(params) + "</details>\n";
    return out + "<p><a href=\"#runs-table\">back to every run</a></p>\n</section>\n";
  }

  const ReportModel& m_;
  const StudyFigures& figures_;
  const std::vector<const ReportFigures::RunFigure*>& run_figures_;
  std::set<std::string> shown_;
};

}  // namespace

std::string report_page(const ReportModel& model, const StudyFigures& figures,
                        const std::vector<const ReportFigures::RunFigure*>& run_figures) {
  return Page(model, figures, run_figures).html();
}

}  // namespace campaign::html
