// The accuracy-cost figure of a fidelity ladder (issue #6): each run's difference
// from the finest run of its scene against what it cost, one panel per quantity,
// from the same rows as `campaign export --table accuracy-cost`.
#include <algorithm>
#include <map>
#include <vector>

#include "plot/data.hpp"
#include "plot/figures.hpp"
#include "report/accuracy_cost.hpp"

namespace campaign::plot {

std::string applies_to_ladder(PlotContext& ctx) {
  // a ladder: some scene run at more than one grain scale
  Statement q = ctx.db.prepare(
      "SELECT COUNT(*) FROM (SELECT r.slip, r.amplitude, COUNT(DISTINCT p.value) AS levels FROM run_results r "
      "JOIN run_params p ON p.run_id = r.run_id AND p.name = 'bed.min_diameter' "
      "WHERE r.study = ? AND r.preset = ? GROUP BY r.slip, r.amplitude, r.wavenumber) WHERE levels > 1");
  q.bind(1, ctx.study).bind(2, ctx.preset);
  q.step();
  return q.column_int64(0) > 0 ? "" : "no scene of the study is run at more than one grain size (not a ladder)";
}

Drawing accuracy_cost(PlotContext& ctx) {
  const std::vector<AccuracyCostRow> rows = accuracy_cost_rows(ctx.db, ctx.study, ctx.preset);
  if (rows.empty()) missing(ctx, "accuracy-cost", "no done run");
  // one data block per scene and kind of bed: the ladder's one-resolution levels are
  // joined by a line, the two-resolution beds beside them are points of their own
  struct Block {
    std::string scene;
    bool two_resolution;
    int colour;
    std::vector<const AccuracyCostRow*> rows;
  };
  std::vector<Block> blocks;
  std::map<std::string, int> colour_of;
  for (const AccuracyCostRow& r : rows) {
    const bool two = r.fine_layer > 0;
    const int colour = colour_of.emplace(r.scene, static_cast<int>(colour_of.size())).first->second;
    auto it = std::find_if(blocks.begin(), blocks.end(),
                           [&](const Block& b) { return b.scene == r.scene && b.two_resolution == two; });
    if (it == blocks.end()) it = blocks.insert(blocks.end(), Block{r.scene, two, colour, {}});
    it->rows.push_back(&r);
  }
  {
    std::ofstream out = data_file(ctx, "accuracy-cost.dat",
                                  "one block per scene and kind of bed (one resolution, two): core-hours, Δ drawbar "
                                  "pull N, SE, Δ torque N m, SE, Δ sinkage mm, SE, grain scale, depth m, fine layer m "
                                  "(0: one resolution), coarse scale (Δ: minus the scene's finest run)");
    for (const Block& b : blocks) {
      if (&b != &blocks.front()) out << "\n\n";
      out << "# " << b.scene << (b.two_resolution ? ", two-resolution beds" : "") << "\n";
      for (const AccuracyCostRow* r : b.rows)
        out << dat(r->cpu_seconds / 3600) << ' ' << dat(r->drawbar_pull_diff.mean) << ' '
            << dat(r->drawbar_pull_diff.std_error) << ' ' << dat(r->torque_diff.mean) << ' '
            << dat(r->torque_diff.std_error) << ' ' << dat(1e3 * r->sinkage_diff.mean) << ' '
            << dat(1e3 * r->sinkage_diff.std_error) << ' ' << dat(r->grain_scale) << ' ' << dat(r->depth) << ' '
            << dat(r->fine_layer) << ' ' << dat(r->coarse_scale) << '\n';
    }
  }
  const std::array<const char*, 3> colours{"#2166ac", "#b2182b", "#1b7837"};
  const auto panel = [&](const char* label, int column) {
    std::string plot = fmt::format("set ylabel \"{}\"\nplot 0 with lines lc \"#888888\" dt 2 notitle", label);
    for (std::size_t index = 0; index < blocks.size(); ++index) {
      const Block& b = blocks[index];
      const char* colour = colours[static_cast<size_t>(b.colour) % colours.size()];
      plot += fmt::format(
          ", \"accuracy-cost.dat\" index {0} using 1:{1}:{2} with {3} lw 1.5 pt {4} ps 1.3 lc \"{5}\" title {6}, "
          "\"accuracy-cost.dat\" index {0} using 1:{1}:($10 > 0 ? sprintf(\"%gx on %gx below %g mm\", $8, $8 * $11, "
          "1e3 * $10) : sprintf(\"%gx, %g m\", $8, $9)) with labels offset 0,1 font \",8\" tc \"{5}\" notitle",
          index, column, column + 1, b.two_resolution ? "yerrorbars" : "yerrorlines", b.two_resolution ? 6 : 7, colour,
          quoted(b.two_resolution ? b.scene + ", two resolutions" : b.scene));
    }
    return plot + "\n";
  };
  Drawing d;
  d.width = 1500;
  d.height = 480;
  d.body = fmt::format(
      "set multiplot layout 1,3 title {}\nset grid\nset logscale x\nset xlabel \"cost (core-hours, log scale)\"\n"
      "set key top right\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n{}{}{}unset multiplot\n",
      quoted(fmt::format("{}: each level minus the finest of its scene, against its cost (labels: grain scale, bed "
                         "depth; error bars: one standard error of the difference)", ctx.study)),
      panel("Δ drawbar pull (N)", 2), panel("Δ driving torque (N m)", 4), panel("Δ sinkage (mm)", 6));
  if (const std::string note = not_done_note(ctx); !note.empty()) d.notes.push_back("accuracy-cost: " + note);
  return d;
}

}  // namespace campaign::plot
