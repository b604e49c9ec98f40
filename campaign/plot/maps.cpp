// Figs. 12b, 13b: the change of mean drawbar pull or torque of each rough profile
// against the flat control, amplitude x wavenumber, one panel per slip, from the
// numbers `campaign export --table percent-change` prints (percent_change_grid:
// replicates of a point combined).
#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "plot/data.hpp"
#include "plot/figures.hpp"
#include "report/paper_tables.hpp"

namespace campaign::plot {

namespace {

struct Cell {
  double amplitude, wavenumber, pct, se;
};

}  // namespace

std::string applies_to_rough(PlotContext& ctx) {
  if (count_runs(ctx, "amplitude > 0") == 0) return "the study has no rough-profile runs (bed.amplitude > 0)";
  // a fidelity ladder's runs of one profile differ in resolution: side by side as if they
  // were profiles they would mislead (its figure is accuracy-cost)
  if (applies_to_ladder(ctx).empty()) return "a fidelity ladder: its runs differ in resolution, not in profile";
  return "";
}

Drawing percent_change_map(PlotContext& ctx, const Quantity& q) {
  const std::string figure = "percent-change-" + q.slug;
  PercentChangeGrid grid;
  try {
    grid = percent_change_grid(ctx.db, ctx.study, ctx.preset);
  } catch (const std::runtime_error& e) {
    missing(ctx, figure, e.what());  // two runs for one cell: no map rather than a guess
  }
  const bool torque = q.column == "torque";
  std::map<double, std::vector<Cell>> by_slip;
  const std::set<double>& amplitudes = grid.amplitudes;
  const std::set<double>& wavenumbers = grid.wavenumbers;
  for (const auto& [slip, cells] : grid.by_slip)
    for (const auto& [profile, c] : cells)
      by_slip[slip].push_back({profile.first, profile.second, torque ? c.torque : c.drawbar_pull,
                               torque ? c.torque_se : c.drawbar_pull_se});
  if (by_slip.empty())
    missing(ctx, figure, "no rough run has a done flat control of the same slip");
  const auto index = [](const std::set<double>& s, double v) { return std::distance(s.begin(), s.find(v)); };

  std::ofstream out = data_file(ctx, figure + ".dat",
                                "wavenumber index, amplitude index, wavenumber rad/m, amplitude mm, change %, "
                                "standard error %, 1 if |change| >= 2 SE (distinguishable from zero); one block per slip");
  double largest = 5;
  for (const auto& [slip, cells] : by_slip) {
    out << "\n\n# slip " << slip << '\n';
    for (const Cell& c : cells) {
      const bool clear = !within_two_standard_errors(c.pct, c.se);
      out << index(wavenumbers, c.wavenumber) << ' ' << index(amplitudes, c.amplitude) << ' ' << dat(c.wavenumber)
          << ' ' << dat(1e3 * c.amplitude) << ' ' << dat(c.pct) << ' ' << dat(c.se) << ' ' << (clear ? 1 : 0) << '\n';
      if (std::isfinite(c.pct)) largest = std::max(largest, std::abs(c.pct));
    }
  }
  const double range = 5 * std::ceil(largest / 5);

  Drawing d;
  d.width = 380 * static_cast<int>(by_slip.size()) + 120;
  d.height = 460;
  std::string xtics, ytics;
  for (double w : wavenumbers) xtics += fmt::format("{}\"{:g}\" {}", xtics.empty() ? "" : ", ", w, index(wavenumbers, w));
  for (double a : amplitudes) ytics += fmt::format("{}\"{:g}\" {}", ytics.empty() ? "" : ", ", 1e3 * a, index(amplitudes, a));
  d.body = fmt::format(
      "set multiplot layout 1,{} title {}\n"
      "set palette defined (-1 \"#2166ac\", 0 \"#f7f7f7\", 1 \"#b2182b\")\n"
      "set cbrange [{}:{}]\nset cblabel \"change against flat (%)\"\n"
      "set xtics ({})\nset ytics ({})\nset xrange [-0.5:{}.5]\nset yrange [-0.5:{}.5]\n"
      "set xlabel \"ωp (rad/m; the paper's \\\"cycles/m\\\")\"\nset ylabel \"amplitude A (mm)\"\n"
      "set style fill solid 1.0 border lc \"gray40\"\nset key off\n",
      by_slip.size(),
      quoted(fmt::format("{}: mean {} of each rough run against the flat control of its slip, % "
                         "(hatched, ~: |change| < 2 standard errors)",
                         ctx.study, q.label)),
      -range, range, xtics, ytics, wavenumbers.size() - 1, amplitudes.size() - 1);
  int block = 0;
  for (const auto& [slip, cells] : by_slip) {
    d.body += fmt::format(
        "set title \"slip {:.2f}\"\n"
        "plot \"{}.dat\" index {} using 1:2:(0.5):(0.5):5 with boxxyerror lc palette, \\\n"
        "  \"\" index {} using 1:($7 == 0 ? $2 : NaN):(0.5):(0.5) with boxxyerror fs transparent pattern 4 noborder "
        "lc \"#777777\", \\\n"
        "  \"\" index {} using 1:2:(sprintf(\"%+.1f\\n±%.1f%s\", $5, $6, $7 == 1 ? \"\" : \" ~\")) with labels\n",
        slip, figure, block, block, block);
    ++block;
  }
  d.notes.push_back(fmt::format("{}: as campaign export --table percent-change (replicates of a point combined)", figure));
  if (const std::string n = not_done_note(ctx); !n.empty()) d.notes.push_back(figure + ": " + n);
  return d;
}

}  // namespace campaign::plot
