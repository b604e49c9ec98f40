#pragma once
// What the figures share: data files in the out folder, the study's runs from the
// views, numbers for gnuplot, and errors that name missing runs.
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <vector>

#include "plot/figure.hpp"

namespace campaign::plot {

// <out>/<file>, opened for writing, starting with a comment on what it holds.
std::ofstream data_file(const PlotContext& ctx, const std::string& file, const std::string& columns);

// A value for a data file: "NaN" (gnuplot skips it) when not finite.
inline std::string dat(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }
// A string as a gnuplot double-quoted literal.
std::string quoted(const std::string& s);
// Column c of a row, NaN for NULL.
double value_or_nan(Statement& row, int c);

// How many runs of the study's preset (run_results) match `where` (an SQL condition).
int count_runs(PlotContext& ctx, const std::string& where);

// Throws MissingData: "<figure>: <what>; runs of <study> preset <p> not done: ...".
[[noreturn]] void missing(PlotContext& ctx, std::string_view figure, const std::string& what);
// The runs not done, for a note on a figure drawn from part of its runs ("" if all are done).
std::string not_done_note(PlotContext& ctx);

// One run's series samples (store/series_samples.hpp), in time order.
struct Sample {
  double time, x, z, drawbar_pull, torque, sinkage, slip;
};
std::vector<Sample> series_of(PlotContext& ctx, std::string_view figure, const std::string& run_id);
// A run parameter (run_params.value), NaN if absent.
double run_param(PlotContext& ctx, const std::string& run_id, const std::string& name);

}  // namespace campaign::plot
