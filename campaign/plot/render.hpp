#pragma once
// A figure's gnuplot script and its run: <out>/<name>.gp draws <name>.png (pngcairo)
// and <name>.svg from the data files beside it, so a researcher can edit it and run
// `gnuplot <name>.gp` in that folder again. gnuplot's output goes to <name>.gnuplot.log.
#include <filesystem>
#include <string>

#include "plot/figure.hpp"

namespace campaign::plot {

struct RenderOptions {
  std::string gnuplot = "gnuplot";  // the program, found on PATH
  std::string made_by;              // the command line, written at the top of the script
};

// Writes the script and runs gnuplot in the out folder. Throws std::runtime_error naming
// the script (and gnuplot's last messages) when gnuplot is missing, fails, or leaves
// either image empty.
void render(const Figure& figure, const PlotContext& ctx, const Drawing& drawing, const RenderOptions& options);

}  // namespace campaign::plot
