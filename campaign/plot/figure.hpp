#pragma once
// One figure of `campaign plot`: its name, what it shows, whether a study's runs
// call for it, and how it writes its data files and gnuplot commands. Figures are
// entries of the registry (plot/registry.cpp); plot/render.cpp turns what draw()
// returns into <out>/<name>.gp, runs gnuplot and checks the PNG and SVG.
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "store/sqlite_db.hpp"

namespace campaign::plot {

// A figure that cannot be drawn for want of data; what() names the missing runs.
struct MissingData : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PlotContext {
  SqliteDb& db;
  std::string study, preset;
  std::filesystem::path out_dir;
  std::string run;  // --run: the run of a one-run figure ("" = the figure's default)
};

// What draw() returns; its data files are already in out_dir.
struct Drawing {
  int width = 900, height = 600;   // pixels (the SVG uses the same size)
  std::string body;                // gnuplot commands, run once per terminal (PNG, then SVG)
  std::vector<std::string> notes;  // printed after drawing: runs left out, where values came from
};

struct Figure {
  std::string_view name, description;
  // "" when the study's runs call for this figure, else why not (the reason it is skipped)
  std::string (*applies)(PlotContext& ctx);
  Drawing (*draw)(PlotContext& ctx);  // throws MissingData
  // drawn only when named (campaign plot --figure; campaign report draws it for each run)
  bool on_request = false;
};

std::span<const Figure> figures();
const Figure* find_figure(std::string_view name);  // nullptr if unknown

}  // namespace campaign::plot
