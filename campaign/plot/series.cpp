// The figures drawn from runs' series samples (table series_samples): Fig. 9 (one
// profile period of one run), Figs. 10, 11 (the wheel's path over the profile) and
// Fig. 7 (digging).
#include <algorithm>
#include <numbers>

#include "plot/data.hpp"
#include "plot/figures.hpp"

namespace campaign::plot {

namespace {

struct Profile {
  double amplitude, wavenumber, phase;
  [[nodiscard]] double height(double x) const { return amplitude * std::sin(wavenumber * x + phase); }
};

Profile profile_of(PlotContext& ctx, const std::string& run) {
  const double phase = run_param(ctx, run, "bed.phase");
  return {run_param(ctx, run, "bed.amplitude"), run_param(ctx, run, "bed.wavenumber"), std::isfinite(phase) ? phase : 0};
}

std::pair<double, double> window_of(PlotContext& ctx, const std::string& run) {
  Statement q = ctx.db.prepare("SELECT window_start, window_end FROM runs WHERE id = ?");
  q.bind(1, run);
  if (!q.step()) throw MissingData("no run " + run + " in the database");
  return {value_or_nan(q, 0), value_or_nan(q, 1)};
}

std::vector<std::string> column_texts(PlotContext& ctx, const std::string& select_from_where) {
  Statement q = ctx.db.prepare(select_from_where);
  q.bind(1, ctx.study).bind(2, ctx.preset);
  std::vector<std::string> out;
  for (Statement& r : q.rows()) out.push_back(r.column_text(0));
  return out;
}

// The distinct values of a run_results column over the study's rough runs, ascending.
std::vector<double> rough_values(PlotContext& ctx, const std::string& column) {
  Statement q = ctx.db.prepare("SELECT DISTINCT " + column +
                               " FROM run_results WHERE study = ? AND preset = ? AND amplitude > 0 ORDER BY 1");
  q.bind(1, ctx.study).bind(2, ctx.preset);
  std::vector<double> out;
  for (Statement& r : q.rows()) out.push_back(r.column_double(0));
  return out;
}

// The study's first run (in study order) with series samples in the database.
std::string first_run_with_series(PlotContext& ctx) {
  const auto ids = column_texts(ctx, "SELECT m.run_id FROM study_runs m WHERE m.study = ? AND m.preset = ? AND "
                                     "EXISTS (SELECT 1 FROM series_samples s WHERE s.run_id = m.run_id) "
                                     "ORDER BY m.position LIMIT 1");
  if (ids.empty()) missing(ctx, "run-series", "no run of the study has series samples in the database");
  return ids.front();
}

std::string label_of(PlotContext& ctx, const std::string& run) {
  Statement q = ctx.db.prepare("SELECT label FROM study_runs WHERE study = ? AND preset = ? AND run_id = ?");
  q.bind(1, ctx.study).bind(2, ctx.preset).bind(3, run);
  return q.step() ? q.column_text(0) : "";
}

}  // namespace

std::string applies_to_any_run(PlotContext& ctx) {
  return count_runs(ctx, "status = 'done'") > 0 ? "" : "the study has no done run";
}

Drawing run_series(PlotContext& ctx) {
  const char* figure = "run-series";
  const std::string run = ctx.run.empty() ? first_run_with_series(ctx) : ctx.run;
  const std::vector<Sample> samples = series_of(ctx, figure, run);
  // at most ~300 points a line, each the mean of consecutive samples: enough for a
  // 900-pixel figure, and an SVG small enough to inline once per run in a report
  const std::size_t group = std::max<std::size_t>(1, (samples.size() + 299) / 300);
  std::ofstream out = data_file(ctx, "run-series.dat",
                                fmt::format("time s, drawbar pull N, driving torque N m, sinkage mm (run {}; means of "
                                            "{} consecutive series samples)", run, group));
  bool any[3] = {false, false, false};
  for (std::size_t k = 0; k < samples.size(); k += group) {
    const std::size_t n = std::min(group, samples.size() - k);
    double mean[4] = {0, 0, 0, 0};
    for (std::size_t j = k; j < k + n; ++j) {
      const double v[4] = {samples[j].time, samples[j].drawbar_pull, samples[j].torque, 1e3 * samples[j].sinkage};
      for (int c = 0; c < 4; ++c) mean[c] += v[c] / static_cast<double>(n);
    }
    out << dat(mean[0]) << ' ' << dat(mean[1]) << ' ' << dat(mean[2]) << ' ' << dat(mean[3]) << '\n';
    for (int c = 0; c < 3; ++c) any[c] = any[c] || std::isfinite(mean[c + 1]);
  }
  const auto [start, end] = window_of(ctx, run);
  Drawing d;
  d.width = 900;
  d.height = 600;
  // the same margins in every panel, so that their time axes (and the window) line up
  d.body = fmt::format("set multiplot layout 3,1 title {}\nset grid ytics\nset key off\nset lmargin 10\nset rmargin 3\n",
                       quoted(fmt::format("{}: run {} ({}), averaging window shaded", ctx.study, run, label_of(ctx, run))));
  if (std::isfinite(start) && std::isfinite(end))
    d.body += fmt::format("set object 1 rect from {}, graph 0 to {}, graph 1 behind fc \"#dde6f0\" fs solid 1.0 noborder\n",
                          dat(start), dat(end));
  const std::pair<int, const char*> panels[] = {{2, "drawbar pull (N)"}, {3, "driving torque (N m)"}, {4, "sinkage (mm)"}};
  for (int k = 0; k < 3; ++k) {
    const auto [column, label] = panels[k];
    d.body += fmt::format("set ylabel \"{}\"\n{}", label, k == 2 ? "set xlabel \"time (s)\"\n" : "");
    d.body += any[k] ? fmt::format("plot \"run-series.dat\" using 1:{} with lines lw 1.2 lc \"#2166ac\"\n", column)
                     : "set label 2 \"no values\" at graph 0.5, 0.5 center\nplot NaN\nunset label 2\n";
  }
  d.notes.push_back(fmt::format("run-series: run {}, {} series samples from the database{}", run, samples.size(),
                                group > 1 ? fmt::format(", drawn as means of {} consecutive samples", group) : ""));
  return d;
}

std::string applies_to_digging(PlotContext& ctx) {
  return count_runs(ctx, "experiment = 'digging'") > 0 ? "" : "the study has no digging runs";
}

Drawing profile_period(PlotContext& ctx) {
  const char* figure = "profile-period";
  std::string run = ctx.run;
  if (run.empty()) {
    const auto ids = column_texts(ctx, "SELECT run_id FROM run_results WHERE study = ? AND preset = ? AND amplitude > 0 "
                                       "ORDER BY amplitude DESC, wavenumber, slip LIMIT 1");
    if (ids.empty()) missing(ctx, figure, "the study has no rough-profile run");
    run = ids.front();
  }
  const Profile p = profile_of(ctx, run);
  if (!(p.amplitude > 0)) throw MissingData(fmt::format("{}: run {} is not on a rough profile", figure, run));
  const std::vector<Sample> samples = series_of(ctx, figure, run);
  const double speed = run_param(ctx, run, "drive.forward_speed"), slip = run_param(ctx, run, "drive.slip");
  const double period = 2 * std::numbers::pi / p.wavenumber / speed;
  const double end = window_of(ctx, run).second;
  std::ofstream out = data_file(ctx, "profile-period.dat",
                                "x m, drawbar pull N, sinkage mm, torque N m, profile height mm (run " + run + ")");
  int rows = 0;
  for (const Sample& s : samples)
    if (s.time >= end - period && s.time <= end) {
      out << dat(s.x) << ' ' << dat(s.drawbar_pull) << ' ' << dat(1e3 * s.sinkage) << ' ' << dat(s.torque) << ' '
          << dat(1e3 * p.height(s.x)) << '\n';
      ++rows;
    }
  if (rows < 2) throw MissingData(fmt::format("{}: run {} has no series samples in its last profile period", figure, run));
  Drawing d;
  d.width = 800;
  d.height = 900;
  d.body = fmt::format(
      "set multiplot layout 3,1 title {}\nset key top left\nset grid\nset y2tics\nset ytics nomirror\n"
      "set y2label \"profile height (mm)\"\n",
      quoted(fmt::format("{}: last profile period of the averaging window, run {} (A {:g} mm, ωp {:g} rad/m, slip {:.2f})",
                         ctx.study, run, 1e3 * p.amplitude, p.wavenumber, slip)));
  for (const auto& [column, label] : {std::pair{2, "drawbar pull (N)"}, {3, "sinkage (mm)"}, {4, "torque (N m)"}}) {
    d.body += fmt::format("set ylabel \"{}\"\n{}plot \"profile-period.dat\" using 1:{} with lines lw 1.5 lc \"#2166ac\" "
                          "title \"{}\", \"\" using 1:5 axes x1y2 with lines dt 2 lc \"gray40\" title \"profile\"\n",
                          label, column == 4 ? "set xlabel \"wheel centre x (m)\"\n" : "", column, label);
  }
  d.notes.push_back(fmt::format("profile-period: run {} (--run ID to choose another)", run));
  return d;
}

Drawing wheel_path(PlotContext& ctx) {
  const char* figure = "wheel-path";
  const std::vector<double> slips = rough_values(ctx, "slip");
  if (slips.empty()) missing(ctx, figure, "the study has no rough-profile run");
  const double slip = slips[slips.size() / 2];  // the middle slip
  const std::vector<double> wavenumbers = rough_values(ctx, "wavenumber");
  std::ofstream out = data_file(ctx, "wheel-path.dat",
                                "x m, wheel bottom z_c - r mm (= profile - sinkage, eq. 7), profile mm; one block per run");
  Drawing d;
  d.width = 900;
  d.height = 260 * static_cast<int>(wavenumbers.size()) + 80;
  d.body = fmt::format("set multiplot layout {},1 title {}\nset key outside right\nset grid\nset ylabel \"height (mm)\"\n",
                       wavenumbers.size(),
                       quoted(fmt::format("{}: wheel bottom (centre height - r, solid) over the original profile "
                                          "(dashed) in the averaging window, slip {:.2f}", ctx.study, slip)));
  int block = 0;
  std::vector<std::string> without;
  for (const double w : wavenumbers) {
    Statement runs = ctx.db.prepare("SELECT run_id FROM run_results WHERE study = ? AND preset = ? AND amplitude > 0 "
                                    "AND wavenumber = ? AND slip = ? ORDER BY amplitude");
    runs.bind(1, ctx.study).bind(2, ctx.preset).bind(3, w).bind(4, slip);
    std::vector<std::string> plots;
    for (Statement& r : runs.rows()) {
      const std::string run = r.column_text(0);
      std::vector<Sample> samples;
      try {
        samples = series_of(ctx, figure, run);
      } catch (const MissingData&) {
        without.push_back(run);
        continue;
      }
      const Profile p = profile_of(ctx, run);
      const auto [start, end] = window_of(ctx, run);
      out << "\n\n# run " << run << '\n';
      for (const Sample& s : samples)
        if (s.time >= start && s.time <= end)
          out << dat(s.x) << ' ' << dat(1e3 * (p.height(s.x) - s.sinkage)) << ' ' << dat(1e3 * p.height(s.x)) << '\n';
      const int colour = static_cast<int>(plots.size() / 2) + 1;
      plots.push_back(fmt::format("\"wheel-path.dat\" index {} using 1:2 with lines lw 1.5 lc {} title \"A {:g} mm\"",
                                  block, colour, 1e3 * p.amplitude));
      plots.push_back(fmt::format("\"\" index {} using 1:3 with lines dt 2 lc {} notitle", block, colour));
      ++block;
    }
    d.body += fmt::format("set title \"ωp {:g} rad/m\"\n{}", w, w == wavenumbers.back() ? "set xlabel \"wheel centre x (m)\"\n" : "");
    d.body += plots.empty() ? "set label 1 \"no series\" at graph 0.5, 0.5 center\nplot NaN notitle\nunset label 1\n"
                            : "plot " + fmt::format("{}", fmt::join(plots, ", \\\n  ")) + "\n";
  }
  if (block == 0) missing(ctx, figure, fmt::format("no run at slip {:.2f} has series samples (runs without: {})", slip,
                                                   fmt::join(without, ", ")));
  if (!without.empty())
    d.notes.push_back(fmt::format("wheel-path: left out, no series samples: {}", fmt::join(without, ", ")));
  return d;
}

Drawing digging_series(PlotContext& ctx) {
  const char* figure = "digging";
  const auto runs = column_texts(ctx, "SELECT run_id FROM run_results WHERE study = ? AND preset = ? "
                                      "AND experiment = 'digging' AND status = 'done' ORDER BY run_id");
  if (runs.empty()) missing(ctx, figure, "no done digging run");
  std::ofstream out = data_file(ctx, "digging.dat", "time s, torque N m, sinkage mm; one block per run");
  std::vector<std::string> torque, sinkage;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    out << "\n\n# run " << runs[k] << '\n';
    for (const Sample& s : series_of(ctx, figure, runs[k]))
      out << dat(s.time) << ' ' << dat(s.torque) << ' ' << dat(1e3 * s.sinkage) << '\n';
    torque.push_back(fmt::format("\"digging.dat\" index {} using 1:2 with lines lw 1.5 title \"run {}\"", k, runs[k]));
    sinkage.push_back(fmt::format("\"digging.dat\" index {} using 1:3 with lines lw 1.5 title \"run {}\"", k, runs[k]));
  }
  Drawing d;
  d.width = 800;
  d.height = 700;
  d.body = fmt::format(
      "set multiplot layout 2,1 title {}\nset grid\nset key bottom right\n"
      "set ylabel \"driving torque (N m)\"\nplot {}\n"
      "set xlabel \"time (s)\"\nset ylabel \"sinkage (mm)\"\nplot {}\n",
      quoted(fmt::format("{}: wheel digging, torque and sinkage against time", ctx.study)),
      fmt::join(torque, ", "), fmt::join(sinkage, ", "));
  d.notes.push_back("digging: PAPER.md gives no numbers for Fig. 7 (torque about 2.5 N m below the Cornell "
                    "experiment, in words), so no published line");
  return d;
}

}  // namespace campaign::plot
