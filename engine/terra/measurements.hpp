#pragma once
// The paper's definitions of the measured quantities (PAPER.md §5).
#include "terra/profile.hpp"

namespace terra {

// eq. 7: sinkage against the ORIGINAL profile, wheel centre (x_c, z_c), radius r
// without grousers. Negative when the wheel rides above the surface (over crests).
inline double sinkage(const TerrainProfile& profile, double x_c, double z_c, double r) {
  return profile.height(x_c) - (z_c - r);
}

// eq. 8: s = (r w - v_x) / (r w).
inline double slip(double r, double spin, double v_x) { return (r * spin - v_x) / (r * spin); }

// eq. 8 solved for the spin a wanted slip needs at forward speed v_x.
inline double spin_for_slip(double r, double slip_wanted, double v_x) {
  return v_x / (r * (1.0 - slip_wanted));
}

// PAPER.md §5: drawbar pull is the controller's longitudinal force with the sign
// flipped: at low slip the controller pushes (the wheel lacks traction), so the
// drawbar pull is negative.
inline double drawbar_pull(double controller_force_x) { return -controller_force_x; }

}  // namespace terra
