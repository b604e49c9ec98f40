#pragma once
// Numbers Smith & Peng (2013) publish, as PAPER.md §7 gives them, for the figures and
// the report to show beside ours. PAPER.md has no numbers for the smooth sweep (Fig. 5, Ding wheel)
// or for digging (Fig. 7): only how they compare with experiments, in words.
#include <array>
#include <cmath>
#include <string_view>

namespace campaign::plot {

struct PublishedPoint {
  double slip, drawbar_pull, torque;  // N, N m
};

// Flat soil, MER wheel, v = 0.1 m/s: the flat controls of the rough-terrain study.
inline constexpr std::array<PublishedPoint, 3> kFlatMer{{{0.05, -11.02, -1.17}, {0.30, 8.56, 3.45}, {0.55, 20.84, 5.17}}};

// The flat MER mean at this slip, or nullptr where PAPER.md gives none.
inline const PublishedPoint* published_flat_mer(double slip) {
  for (const PublishedPoint& p : kFlatMer)
    if (std::abs(p.slip - slip) < 1e-9) return &p;
  return nullptr;
}

// The extremes of the rough-minus-flat change PAPER.md §7 gives, each at one cell of
// Figs. 12b, 13b: "up to +15 %" is that cell's value and the largest of its figure.
struct PublishedChange {
  std::string_view quantity;  // "drawbar_pull" or "torque"
  double slip, amplitude, wavenumber;  // m, rad/m
  double percent;
  std::string_view words;  // how the paper puts it
};
inline constexpr std::array<PublishedChange, 4> kRoughChanges{{
    {"drawbar_pull", 0.05, 0.0195, 32.2, +15, "up to +15 %"},
    {"drawbar_pull", 0.30, 0.01625, 16.1, -15, "down to −15 %"},
    {"torque", 0.05, 0.0195, 32.2, +35, "up to +35 %"},
    {"torque", 0.05, 0.0065, 16.1, -5, "down to −5 %"},
}};

// The published change at this cell, or nullptr.
inline const PublishedChange* published_change(std::string_view quantity, double slip, double amplitude,
                                               double wavenumber) {
  for (const PublishedChange& c : kRoughChanges)
    if (c.quantity == quantity && std::abs(c.slip - slip) < 1e-9 && std::abs(c.amplitude - amplitude) < 1e-9 &&
        std::abs(c.wavenumber - wavenumber) < 1e-9)
      return &c;
  return nullptr;
}

}  // namespace campaign::plot
