// Fig. 5: drawbar pull, sinkage and torque against slip on flat soil (the smooth
// sweep, or the flat controls of the rough-terrain study), with Smith & Peng's
// published flat-soil means where PAPER.md has them.
#include "plot/data.hpp"
#include "plot/figures.hpp"
#include "plot/published.hpp"
#include "report/paper_tables.hpp"

namespace campaign::plot {

std::string applies_to_flat_sweep(PlotContext& ctx) {
  Statement q = ctx.db.prepare(std::string("SELECT COUNT(DISTINCT slip) FROM run_results WHERE study = ? AND preset = ? AND ") + kFlatDriveRuns);
  q.bind(1, ctx.study).bind(2, ctx.preset);
  q.step();
  return q.column_int64(0) >= 2 ? "" : "the study has no flat-soil drive runs at two or more slips";
}

Drawing slip_curve(PlotContext& ctx) {
  const char* figure = "slip-curve";
  std::ofstream out = data_file(ctx, "slip-curve.dat",
                                "slip, drawbar pull N, its SE, sinkage mm, its SE, torque N m, its SE "
                                "(replicates of a point combined, as campaign export --table slip-curve)");
  int n = 0;
  bool mer_flat = false;
  for (const SlipCurveRow& r : slip_curve_rows(ctx.db, ctx.study, ctx.preset)) {
    out << dat(r.slip) << ' ' << dat(r.drawbar_pull.mean) << ' ' << dat(r.drawbar_pull.std_error) << ' '
        << dat(1e3 * r.sinkage.mean) << ' ' << dat(1e3 * r.sinkage.std_error) << ' ' << dat(r.torque.mean) << ' '
        << dat(r.torque.std_error) << '\n';
    mer_flat = mer_flat || r.experiment == "rough_drive";
    ++n;
  }
  if (n == 0) missing(ctx, figure, "no done flat-soil drive run");
  Drawing d;
  d.width = 1200;
  d.height = 420;
  if (mer_flat) {
    std::ofstream paper = data_file(ctx, "slip-curve-paper.dat", "slip, drawbar pull N, torque N m (PAPER.md §7)");
    for (const PublishedPoint& p : kFlatMer) paper << p.slip << ' ' << p.drawbar_pull << ' ' << p.torque << '\n';
  }
  const auto published = [&](int column) {
    return mer_flat ? fmt::format(", \"slip-curve-paper.dat\" using 1:{} with points pt 7 ps 1.5 lc \"#b2182b\" "
                                  "title \"Smith & Peng 2013\"", column)
                    : std::string();
  };
  d.body = fmt::format(
      "set multiplot layout 1,3 title {}\nset grid\nset key top left Left reverse\nset offsets graph 0.03, graph 0.03, graph 0.08, graph 0.08\nset xlabel \"slip\"\n"
      "set ylabel \"drawbar pull (N)\"\nplot \"slip-curve.dat\" using 1:2:3 with yerrorlines lw 1.5 pt 5 lc \"#2166ac\" title \"this study\"{}\n"
      "set ylabel \"sinkage (mm)\"\nplot \"slip-curve.dat\" using 1:4:5 with yerrorlines lw 1.5 pt 5 lc \"#2166ac\" title \"this study\"\n"
      "set ylabel \"driving torque (N m)\"\nplot \"slip-curve.dat\" using 1:6:7 with yerrorlines lw 1.5 pt 5 lc \"#2166ac\" title \"this study\"{}\n",
      quoted(fmt::format("{}: flat-soil means over the averaging window against slip (error bars: one standard "
                         "error){}", ctx.study, mer_flat ? "; Smith & Peng 2013: MER wheel, flat, 0.1 m/s (PAPER.md §7)" : "")),
      published(2), published(3));
  if (!mer_flat)
    d.notes.push_back("slip-curve: PAPER.md gives no numbers for the smooth sweep (Fig. 5), so no published points");
  if (const std::string note = not_done_note(ctx); !note.empty()) d.notes.push_back("slip-curve: " + note);
  return d;
}

}  // namespace campaign::plot
