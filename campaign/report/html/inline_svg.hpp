#pragma once
// An SVG file as gnuplot writes it, made an element of an HTML page: its XML prolog
// dropped, and its ids, with every reference to them, prefixed. gnuplot names the same
// things in every file (gnuplot_canvas, gpPt6, and gpPat1 for a different fill in each
// figure), and on one page the first definition of an id would win for all figures.
#include <string>
#include <string_view>

namespace campaign::html {

// Throws std::runtime_error when `svg` has no <svg ...> ... </svg> element.
std::string inline_svg(std::string_view svg, std::string_view id_prefix, std::string_view title);

}  // namespace campaign::html
