#pragma once
// Neighbour search: a cell grid plus Verlet lists with a skin. Lists are rebuilt
// when some particle may have moved more than half the skin; the tangential
// history travels with its pair across rebuilds.
//
// Two lists: sphere-sphere pairs (row i, partners j > i) and member-sphere pairs
// (one row per *active* body member). A member is active when a sphere lies within
// reach of it at the rebuild; only active members are moved and evaluated every
// step, so a wheel of 90,000 members costs what its few thousand near-soil members do.
#include <cstdint>
#include <vector>

#include "dem/scene.hpp"

namespace dem {

// Compressed rows of partners, each with its tangential history.
struct PairList {
  std::vector<int> row_particle;  // particle index of each row
  std::vector<int> offsets;       // rows + 1
  std::vector<int> partner;       // sphere index, ascending within a row
  std::vector<Vec3> shear;        // tangential history (PAPER.md eq. 3, delta s_t)

  int rows() const { return static_cast<int>(row_particle.size()); }
  int pair_count() const { return static_cast<int>(partner.size()); }
};

// Shortest periodic image of a separation vector.
struct PeriodicWrap {
  std::array<bool, 3> periodic{false, false, false};
  Vec3 length = Vec3::Ones();
  Vec3 inv_length = Vec3::Ones();
  inline void minimum_image(Vec3& dx) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) dx[a] -= length[a] * std::floor(dx[a] * inv_length[a] + 0.5);
  }
};

class NeighborSearch {
 public:
  void init(const Scene& scene);

  // Rebuilds both lists at the current state: wraps periodic positions, moves every
  // member to its body's pose, picks the active members, carries the history over.
  void build(const Scene& scene, State& state, int threads);

  // True when a sphere moved more than half the skin (max_sphere_shift_sq is the
  // largest squared displacement since the last build) or a body may have.
  bool needs_rebuild(const Scene& scene, const State& state, double max_sphere_shift_sq) const;

  PairList sphere_pairs;
  PairList member_pairs;
  std::vector<Vec3> reference_position;  // spheres, at the last build
  std::vector<std::vector<int>> active_members;  // per body, particle indices
  PeriodicWrap wrap;
  std::int64_t builds = 0;

 private:
  struct Pose {
    Vec3 position;
    Quat orientation;
  };
  std::vector<Pose> body_reference_;
  // cell grid over the spheres' bounding box
  Vec3 origin_ = Vec3::Zero();
  Vec3 cell_size_ = Vec3::Ones();
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> cell_start_, cell_items_;
  double cutoff_cell_ = 0.0;

  void bin_spheres(const Scene& scene, const State& state);
  std::array<int, 3> cell_coords(const Vec3& p) const;
  template <class Visit>
  void for_each_sphere_near(const Vec3& p, Visit&& visit) const;
};

}  // namespace dem
