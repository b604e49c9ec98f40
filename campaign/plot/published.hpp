#pragma once
// Numbers Smith & Peng (2013) publish, as PAPER.md §7 gives them, for the figures to
// draw beside ours. PAPER.md has no numbers for the smooth sweep (Fig. 5, Ding wheel)
// or for digging (Fig. 7): only how they compare with experiments, in words.
#include <array>

namespace campaign::plot {

struct PublishedPoint {
  double slip, drawbar_pull, torque;  // N, N m
};

// Flat soil, MER wheel, v = 0.1 m/s: the flat controls of the rough-terrain study.
inline constexpr std::array<PublishedPoint, 3> kFlatMer{{{0.05, -11.02, -1.17}, {0.30, 8.56, 3.45}, {0.55, 20.84, 5.17}}};

}  // namespace campaign::plot
