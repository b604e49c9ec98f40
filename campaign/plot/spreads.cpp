// Figs. 12a, 13a: box plots of drawbar pull or torque per profile, one panel per slip,
// from the window statistics of each run (view spreads: min, quartiles, max of every
// sample of the averaging window, as `campaign export --table spread`).
#include <map>

#include "plot/data.hpp"
#include "plot/figures.hpp"

namespace campaign::plot {

Drawing spread_boxes(PlotContext& ctx, const Quantity& q) {
  const std::string figure = "spread-" + q.slug;
  Statement rows = ctx.db.prepare(
      "SELECT slip, amplitude, wavenumber, min, p25, median, p75, max FROM spreads "
      "WHERE study = ? AND preset = ? AND quantity = ? ORDER BY slip, amplitude, wavenumber");
  rows.bind(1, ctx.study).bind(2, ctx.preset).bind(3, q.column);
  std::map<double, std::vector<std::string>> by_slip;  // data lines
  int rough = 0;
  for (Statement& r : rows.rows()) {
    const double a = value_or_nan(r, 1), w = value_or_nan(r, 2);
    const bool flat = !(a > 0);
    rough += flat ? 0 : 1;
    std::vector<std::string>& lines = by_slip[r.column_double(0)];
    lines.push_back(fmt::format("{} {} {} {} {} {} {}", lines.size(),
                                quoted(flat ? "flat" : fmt::format("{:g}/{:g}", 1e3 * a, w)), dat(value_or_nan(r, 3)),
                                dat(value_or_nan(r, 4)), dat(value_or_nan(r, 5)), dat(value_or_nan(r, 6)),
                                dat(value_or_nan(r, 7))));
  }
  if (rough == 0) missing(ctx, figure, "no done rough-profile run (view spreads has none)");
  std::ofstream out = data_file(ctx, figure + ".dat",
                                "index, profile (A mm/ωp rad/m), min, p25, median, p75, max of the averaging "
                                "window's samples; one block per slip");
  for (const auto& [slip, lines] : by_slip) {
    out << "\n\n# slip " << slip << '\n';
    for (const std::string& l : lines) out << l << '\n';
  }
  Drawing d;
  d.width = 1100;
  d.height = 300 * static_cast<int>(by_slip.size()) + 80;
  d.body = fmt::format(
      "set multiplot layout {},1 title {}\n"
      "set style fill solid 0.4 border lc \"black\"\nset boxwidth 0.6\nset key off\nset grid ytics\n"
      "set xtics rotate by 45 right\nset ylabel \"{} ({})\"\n",
      by_slip.size(),
      quoted(fmt::format("{}: {} per profile (A mm/ωp rad/m): box p25–p75, line median, whiskers min–max "
                         "of the averaging window's samples",
                         ctx.study, q.label)),
      q.label, q.unit);
  int block = 0;
  for (const auto& [slip, lines] : by_slip) {
    d.body += fmt::format(
        "set title \"slip {:.2f}\"\nset xrange [-0.7:{}.7]\n"
        "plot \"{}.dat\" index {} using 1:4:3:7:6:xticlabels(2) with candlesticks whiskerbars lc \"#2166ac\", \\\n"
        "  \"\" index {} using 1:5:5:5:5 with candlesticks lc \"black\" lw 2\n",
        slip, lines.size() - 1, figure, block, block);
    ++block;
  }
  d.notes.push_back(figure + ": boxes from each run's window statistics (min, quartiles, max of every series "
                             "sample in its averaging window; view spreads), not from the downsampled series");
  if (const std::string n = not_done_note(ctx); !n.empty()) d.notes.push_back(figure + ": " + n);
  return d;
}

}  // namespace campaign::plot
