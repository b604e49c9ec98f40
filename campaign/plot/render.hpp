#pragma once
// A figure's gnuplot script and its run: <out>/<name>.gp draws <name>.png (pngcairo)
// and <name>.svg from the data files beside it, so a researcher can edit it and run
// `gnuplot <name>.gp` in that folder again. gnuplot's output goes to <name>.gnuplot.log.
#include <filesystem>
#include <string>
#include <vector>

#include "plot/figure.hpp"

namespace campaign::plot {

struct RenderOptions {
  std::string gnuplot = "gnuplot";  // the program, found on PATH
  std::string made_by;              // the command line, written at the top of the script
  std::vector<std::string> formats{"png", "svg"};  // the images to draw (campaign report needs SVG only)
};

// Writes the script and runs gnuplot in the out folder. Throws std::runtime_error naming
// the script (and gnuplot's last messages) when gnuplot is missing, fails, or leaves
// an image empty.
void render(const Figure& figure, const PlotContext& ctx, const Drawing& drawing, const RenderOptions& options);

// What became of one figure of a study: campaign plot prints it, campaign report
// inlines the SVG.
struct FigureOutcome {
  enum class Kind { kDrawn, kNotApplicable, kMissingData, kFailed };
  Kind kind;
  std::string why;                 // not drawn: the reason (not applicable, the missing runs, the error)
  std::vector<std::string> notes;  // drawn: the drawing's notes
};
// Whether the figure applies, its data files and gnuplot script in ctx.out_dir, and the images.
FigureOutcome draw_figure(const Figure& figure, PlotContext& ctx, const RenderOptions& options);

}  // namespace campaign::plot
