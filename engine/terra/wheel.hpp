#pragma once
// The paper's wheels (PAPER.md §4, Table 3) as rigid clumps of overlapping spheres.
//
//   terra::WheelParams p = terra::WheelParams::mer(11.0);   // the digging test's 11 kg
//   terra::WheelGeometry g = terra::build_wheel(p);          // wheel frame, ~93k members
//   dem::BodyDesc b = terra::wheel_body(g, p, centre, material, /*lock_x=*/true);
//
// Wheel frame: origin at the wheel centre (the axis point at mid-width), y along the axle,
// x forward, z up, the same axes as the world (wheel_body only translates). Positive spin
// about +y rolls the wheel towards +x.
//
// The construction, and the readings it rests on (the paper gives the parts' sizes, not
// its packing; the choices below are ours):
//  - tread: one layer of tread spheres (10 mm) whose outer envelope is the rolling surface.
//    Ding: a cylinder, sphere centres at r - R_t, r = 0.157 m the largest radius.
//    MER, "concave, tread radius 0.219 m": across the width the tread surface is a circular
//    arc of radius 0.219 m curving in towards the axle (a shallow trough), the edges highest
//    at r = 0.125 m and mid-width 12.9 mm lower. r is taken at the edges, not mid-width,
//    because r is the wheel's largest radius without grousers: PAPER.md §6 uses r + 5 mm
//    as the maximum radius with grousers, and eq. 7's sinkage measures from z_c - r, the
//    wheel's lowest point. The sphere centres lie on the concentric arc of radius
//    0.219 m + R_t, whose sphere-swept envelope is exactly the 0.219 m arc; the edge rings
//    sit at |y| = W/2 - R_t so the envelope spans the width W.
//  - closed sides: flat discs of tread spheres in the plane of the tread's edge ring
//    (|y| = W/2 - R_t), concentric rings down to one sphere on the axis. Ding: both
//    faces; MER: one face, the -y face (so the MER centre of mass is off-centre towards -y).
//  - sidewall (MER 2.5 mm, Ding 0): read as the open face's partial side wall, a lip: an
//    annulus in the open face's plane that reaches sidewall_height further in towards the
//    axle than the tread's inner surface (r - 2 R_t), made of the fine (grouser-size)
//    spheres because 2.5 mm is a quarter of a tread sphere. Ding has two full discs, hence
//    no partial wall (0). It leaves the outer surface, and so r, unchanged.
//  - grousers: grouser_count plates evenly spaced around (grouser 0 pointing -z), running
//    the whole width, of the fine spheres (2 mm), grouser_layers columns thick: the tip row's
//    envelope h above the local tread surface (so the tips are at r + h; at mid-width of
//    the MER trough 12.9 mm lower), rows one spacing apart down to the surface (the base row
//    up to one spacing into the tread: MER's 5.55 mm is not a whole number of spacings).
//  - spacing: neighbours within a part sit spacing_fraction x (their radius) apart, i.e.
//    3.75 mm between tread spheres and 0.75 mm between grouser spheres. Parts of different
//    sizes meet where they touch (grouser bases rest on the tread envelope), not at
//    0.75 x 1 mm, which would bury the grouser in the tread.
//
// Member counts against the paper's 92,055 (Ding) and 93,557 (MER). The default packing
// (hex tread, ring discs, 2-column grouser plates): Ding 88,083 (-4.3 %), MER 92,341 (-1.3 %).
//                 Ding                              MER
//   tread        12,495 (hex; square 10,710)       8,592 (hex; square 7,852)
//   sides        10,188 (two discs)                3,118 (one disc)
//   grousers     65,400 (30 x 2 x 5 rows x 218)   77,760 (30 x 2 x 6 rows x 216)
//   sidewall          0                            2,871 (3 rings of 2 mm spheres)
// Packings tried: with one-column grouser sheets (exactly 2 mm thick) Ding has 55,383
// (-40 %) and MER 53,461 (-43 %): the grousers must hold ~2/3 of the paper's members, so
// its grousers are (at least) two sphere columns thick. Two columns 0.75 mm apart make a
// 2.75 mm thick plate against the stated 2 / 2.1 mm; no packing of 2 mm spheres at that
// spacing gives 2.1 mm (one column is 2.0 mm, two are 2.75 mm). Height, tip radius and
// spacing, which set the grouser's bite in 4-8 mm grains, are exact. Square instead of hex
// tread: Ding 86,298 (-6.3 %), MER 91,601 (-2.1 %). We keep hex + 2 columns, the closest;
// the remaining 1-4 % (how rings are rounded, where grousers end, whether hidden members
// are filled in) the paper does not say. Every member's nearest other member is within
// 0.96-1.03 x the spacing (the integer member counts of the smallest disc rings).
//
// Mass: spread uniformly over the member spheres' volumes (mass of a member proportional to
// radius^3, overlaps counted twice; a modelling choice: equal mass per member would put
// 74-87 % of the mass in the 2 mm grouser and lip spheres). So the tread and sides carry
// 98 % (Ding) and 95 % (MER) of it.
// Ding, 8.155 kg: I_xx = I_zz = 0.1044, I_yy = 0.1466 kg m^2 (about the centre).
// MER, 8.155 kg: centre of mass 18.8 mm towards the closed -y face, I_xx = I_zz = 0.0666,
// I_yy = 0.0912 kg m^2 about it (11 kg: x 11/8.155).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/scene_desc.hpp"
#include "dem/types.hpp"

namespace terra {

enum class TreadProfile { flat, concave };
// square: rings across the width one spacing apart, members one spacing apart in each ring;
// hex: rings sqrt(3)/2 spacing apart, alternate rings offset half a pitch (a close-packed
// sheet: every neighbour still one spacing away, 15 % more members).
enum class TreadPacking { square, hex };

struct WheelParams {
  std::string name = "wheel";
  // Table 3
  double radius = 0.157;            // m, without grousers: the tread's largest radius (r, eqs. 7-8)
  double width = 0.165;             // m, the tread's full width (member envelope)
  double tread_diameter = 0.010;    // m, tread (and side) spheres
  double grouser_diameter = 0.002;  // m, grouser (and sidewall lip) spheres
  TreadProfile profile = TreadProfile::flat;
  double tread_radius = 0.0;        // m, radius of the concave tread arc across the width (MER 0.219)
  int grouser_count = 30;
  double grouser_height = 0.005;    // m, above the local tread surface
  double grouser_width = 0.002;     // m, as stated (see grouser_layers: not used to build)
  int closed_sides = 2;             // 2: both faces, 1: the -y face only, 0: none
  double sidewall_height = 0.0;     // m, the lip on each open face (MER 2.5 mm)
  double spacing_fraction = 0.75;   // neighbour centre spacing / the smaller radius
  double mass = 8.155;              // kg
  // Resolution knob (not in the paper): multiplies the tread and grouser sphere diameters
  // and so every spacing; the envelope (radius, width, grouser height, sidewall height)
  // stays. Member counts fall about as 1/member_scale^2 (surfaces) and the grousers a bit
  // faster (fewer rows fit in their height; at 2.5 or more one row is left, keeping the
  // tip at r + h). For cheap reduced runs only: the paper's wheel is member_scale 1.
  double member_scale = 1.0;
  // Packing choices (not in the paper; defaults chosen against its member counts).
  TreadPacking tread_packing = TreadPacking::hex;
  int grouser_layers = 2;           // sphere columns across a grouser's thickness
  double grouser_phase = 0.0;       // rad; grouser 0 points straight down (-z) at phase 0

  static WheelParams ding();                     // Ding et al.'s wheel, 8.155 kg
  static WheelParams mer(double mass = 8.155);   // MER wheel; the digging test uses 11.0 kg
};

enum class WheelPart : std::uint8_t { tread = 0, grouser = 1, side = 2, sidewall = 3 };

struct WheelPartCounts {
  int tread = 0, grousers = 0, sides = 0, sidewall = 0;
  int total() const { return tread + grousers + sides + sidewall; }
};

struct WheelGeometry {
  std::vector<dem::Vec3> positions;  // wheel frame (see top), m
  std::vector<double> radii;         // m
  std::vector<WheelPart> parts;      // which part each member belongs to
  std::vector<int> grouser_index;    // 0..grouser_count-1 for grouser members, -1 otherwise
  std::vector<double> grouser_angles;  // rad, each grouser's direction in the x-z plane: (cos, sin)
  WheelPartCounts counts;
  // Centre of mass in the wheel frame, with mass spread uniformly over the member spheres'
  // volumes (each member's mass proportional to radius^3; overlaps counted twice). On the
  // axis; off mid-width in y when the sides differ (MER: towards the closed -y face).
  dem::Vec3 centroid = dem::Vec3::Zero();
  std::size_t size() const { return positions.size(); }
};

// Throws std::invalid_argument on a wheel that cannot be built.
WheelGeometry build_wheel(const WheelParams& p);

// Inertia about the centroid, wheel axes, for a wheel of total mass `mass` spread as above:
// member i has m_i = mass r_i^3 / sum r^3 and adds its point-mass term plus 2/5 m_i r_i^2.
dem::Mat3 wheel_inertia(const WheelGeometry& g, double mass);

// The wheel as a rigid body, wheel centre (axis point at mid-width) at `centre`, axes as the
// world's. center_of_mass = centre + g.centroid (kept where the members put it: the engine
// places the body at its centre of mass). Locks: no y translation, rotation about y only;
// lock_x also holds x (the digging test). mass = p.mass.
dem::BodyDesc wheel_body(const WheelGeometry& g, const WheelParams& p, const dem::Vec3& centre,
                         int material, bool lock_x = false);

// The wheel centre (axis point at mid-width, the centre of eqs. 7-8) from the body's
// centre of mass: the offset g.centroid lies along the axle (x, z ~ 1e-18 round-off), and a
// wheel turning about y only carries it unchanged. (BodyState::orientation starts at the
// principal frame, not at identity, so do not rotate g.centroid by it.)
inline dem::Vec3 wheel_centre(const dem::Vec3& center_of_mass, const WheelGeometry& g) {
  return center_of_mass - g.centroid;
}

// Radius to the grouser tips, r + grouser height (slip and sinkage use r = p.radius).
inline double outer_radius(const WheelParams& p) { return p.radius + p.grouser_height; }

}  // namespace terra
