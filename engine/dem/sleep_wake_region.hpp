#pragma once
// Where moving bodies keep sleeping soil awake (Sleeping::wake_region; the rules are in
// scene_desc.hpp): the box around each moving body's active members grown by a distance,
// and, for WakeRegion::kLoadBulb, the pressure bulb under its contact patch: the soil where
// the patch's load, spread as Boussinesq's elastic half-space spreads it, adds at least a
// given fraction of the patch's mean pressure.
#include <vector>

#include "dem/neighbors.hpp"
#include "dem/scene.hpp"

namespace dem {

// Vertical stress at depth z > 0 below the point (x, y), under a uniform pressure q on the
// rectangle [x0, x1] x [y0, y1] of an elastic half-space's surface, divided by q.
// Boussinesq's point-load solution integrated over a rectangle (Holl 1940; the influence
// factors of Newmark 1935): under a corner of an a x b rectangle,
//   I = (1 / 2 pi) [atan(a b / (z R)) + a b z / R (1 / (a^2 + z^2) + 1 / (b^2 + z^2))],
//   R = sqrt(a^2 + b^2 + z^2),
// and any point by superposing the four rectangles with a corner above it (signed).
double boussinesq_rectangle_stress(double x0, double x1, double y0, double y1, double x, double y, double z);

// The depth below the centre of the rectangle where that stress falls to `fraction` (in
// (0, 1)): the deepest point of the isobar, which is widest nowhere more than this depth
// beyond the rectangle's edges.
double boussinesq_bulb_depth(double x0, double x1, double y0, double y1, double fraction);

// How far a region reaches: a sleeper inside the trigger wakes, and with it every sleeper
// inside the slab (so a body advancing slowly wakes a slab every few checks, not a sliver
// at each: every wake costs a rebuild); no grain falls asleep inside the slab.
enum class WakeExtent {
  kTrigger,  // wake_distance from the members' box; the isobar of bulb_stress_fraction
  kSlab,     // 1.5 wake_distance; the isobar of half that fraction
};

class SleepWakeRegion {
 public:
  // The reach of every moving body (faster than still_speed, with active members) now.
  SleepWakeRegion(const Scene& scene, const State& state, const NeighborSearch& neighbors);

  bool empty() const { return reaches_.empty(); }
  bool reaches(int sphere, WakeExtent extent) const;

 private:
  struct Patch {
    double x0, x1, y0, y1;  // horizontal bounds of the soil's contact points on the body
    double base;            // the lowest contact point's height: the load's surface
    double reach;           // the slab's isobar depth: the bulb lies within this of the patch, sideways and down
  };
  struct Reach {
    Vec3 lo, hi;  // the active members' bounds
    bool touching = false;
    Patch patch{};
  };
  const Scene& scene_;
  const State& state_;
  bool load_bulb_ = false;
  std::vector<Reach> reaches_;

  // The soil spheres touching body b's members now; false when none does.
  bool find_contact_patch(const NeighborSearch& neighbors, int body, Patch& patch) const;
  bool in_box(const Reach& r, int sphere, double distance) const;
  bool in_bulb(const Patch& patch, int sphere, double fraction) const;
};

}  // namespace dem
