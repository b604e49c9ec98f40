// The figures `campaign plot` knows, in the order it draws them. A figure is one
// entry: its name, what it shows, when it applies, and its draw function.
#include <array>

#include "plot/figures.hpp"

namespace campaign::plot {

namespace {

Drawing dp_map(PlotContext& ctx) { return percent_change_map(ctx, kDrawbarPull); }
Drawing torque_map(PlotContext& ctx) { return percent_change_map(ctx, kTorque); }
Drawing dp_spread(PlotContext& ctx) { return spread_boxes(ctx, kDrawbarPull); }
Drawing torque_spread(PlotContext& ctx) { return spread_boxes(ctx, kTorque); }

constexpr std::array kFigures{
    Figure{"percent-change-drawbar-pull",
           "Fig. 12b: change of mean drawbar pull against the flat control, A x ωp, a panel per slip",
           &applies_to_rough, &dp_map},
    Figure{"percent-change-torque",
           "Fig. 13b: change of mean driving torque against the flat control, A x ωp, a panel per slip",
           &applies_to_rough, &torque_map},
    Figure{"spread-drawbar-pull", "Fig. 12a: box plots of drawbar pull per profile, a panel per slip (window statistics)",
           &applies_to_rough, &dp_spread},
    Figure{"spread-torque", "Fig. 13a: box plots of driving torque per profile, a panel per slip (window statistics)",
           &applies_to_rough, &torque_spread},
    Figure{"profile-period",
           "Fig. 9: drawbar pull, sinkage and torque over the last profile period of one run (--run; default the "
           "largest amplitude, lowest ωp and slip), with the profile",
           &applies_to_rough, &profile_period},
    Figure{"wheel-path", "Figs. 10, 11: the wheel's path over the original profile, each amplitude, a panel per ωp, "
                         "at the middle slip", &applies_to_rough, &wheel_path},
    Figure{"slip-curve",
           "Fig. 5: drawbar pull, sinkage and torque against slip on flat soil, with Smith & Peng's published "
           "flat-soil means where PAPER.md has them", &applies_to_flat_sweep, &slip_curve},
    Figure{"digging", "Fig. 7: driving torque and sinkage against time of the digging runs", &applies_to_digging,
           &digging_series},
    Figure{"accuracy-cost",
           "fidelity ladder: each level's difference from the finest run of its scene against its CPU cost",
           &applies_to_ladder, &accuracy_cost},
    Figure{"run-series",
           "one run's drawbar pull, driving torque and sinkage against time, the averaging window shaded (--run; "
           "default the study's first run with series); drawn only when named",
           &applies_to_any_run, &run_series, /*on_request=*/true},
};

}  // namespace

std::span<const Figure> figures() { return kFigures; }

const Figure* find_figure(std::string_view name) {
  for (const Figure& f : kFigures)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace campaign::plot
