#pragma once
// The figures' functions, one file each (plot/maps.cpp, spreads.cpp, series.cpp,
// slip_curve.cpp), entered in the registry in plot/registry.cpp.
#include <string>

#include "plot/figure.hpp"

namespace campaign::plot {

// A quantity of run_results / percent_change / spreads, for the figures drawn once per quantity.
struct Quantity {
  std::string slug, column, label, unit;
};
inline const Quantity kDrawbarPull{"drawbar-pull", "drawbar_pull", "drawbar pull", "N"};
inline const Quantity kTorque{"torque", "torque", "driving torque", "N m"};

std::string applies_to_rough(PlotContext& ctx);       // runs with bed.amplitude > 0
std::string applies_to_flat_sweep(PlotContext& ctx);  // flat slip_drive / rough_drive runs at 2+ slips
std::string applies_to_digging(PlotContext& ctx);     // digging runs
std::string applies_to_ladder(PlotContext& ctx);      // a scene at more than one grain size
std::string applies_to_any_run(PlotContext& ctx);     // a done run

Drawing percent_change_map(PlotContext& ctx, const Quantity& q);  // Figs. 12b, 13b
Drawing spread_boxes(PlotContext& ctx, const Quantity& q);        // Figs. 12a, 13a
Drawing profile_period(PlotContext& ctx);                         // Fig. 9
Drawing wheel_path(PlotContext& ctx);                             // Figs. 10, 11
Drawing slip_curve(PlotContext& ctx);                             // Fig. 5
Drawing digging_series(PlotContext& ctx);                         // Fig. 7
Drawing run_series(PlotContext& ctx);                             // one run's series (--run)
Drawing accuracy_cost(PlotContext& ctx);                          // issue #6: error against cost

}  // namespace campaign::plot
