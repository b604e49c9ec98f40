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

#include "dem/candidate_filter.hpp"
#include "dem/checkpoint.hpp"
#include "dem/scene.hpp"

namespace dem {

// Compressed rows of partners. Each pair's tangential history is in the State
// (ContactHistory), in this list's pair order.
struct PairList {
  std::vector<int> row_particle;  // [row]: particle index of the row
  std::vector<int> offsets;       // [row + 1]
  std::vector<int> partner;       // [pair]: sphere index, ascending within a row
  // periodic image of the partner, fixed at the build (positions wrap only then):
  // the kernel adds PeriodicWrap::image_shift[image[k]] instead of rounding per contact
  std::vector<std::uint8_t> image;
  // [pair], derived from the above for the vectorised evaluator (contact_batch.hpp): the
  // row particle of every pair, and 3 * image (the first component of its shift)
  std::vector<int> pair_particle;
  std::vector<int> image_offset;
  // [sphere + 1], [pair] and [sphere], derived too, for threads that share a step's
  // forces (forces.hpp, PartnerShares): the pairs each sphere is the partner of, in list
  // order, and the row particle of the first (INT_MAX for none)
  std::vector<int> incoming_offsets;
  std::vector<int> incoming;
  std::vector<int> first_incoming_row;
  void index_pairs(int spheres);

  int rows() const { return static_cast<int>(row_particle.size()); }
  int pair_count() const { return static_cast<int>(partner.size()); }
};

// Shortest periodic image of a separation vector.
struct PeriodicWrap {
  std::array<bool, 3> periodic{false, false, false};
  Vec3 length = Vec3::Ones();
  Vec3 inv_length = Vec3::Ones();
  std::array<Vec3, 27> image_shift{};  // code (sx+1) + 3 (sy+1) + 9 (sz+1) -> -s * length

  // Shortest image of one component. Wrapped positions are less than a box apart, so
  // one shift usually does, taken without a branch: the neighbour search's candidates
  // cross the box's edge in no order a branch predictor could learn. Rounding (slow
  // without SSE4.1) is the fallback.
  static inline double wrap_component(double v, double length, double inv_length) {
    const double half = 0.5 * length;
    v -= v > half ? length : 0.0;
    v += v < -half ? length : 0.0;  // never both: v - length > -half when v > half
    if (v > half || v < -half) v -= length * std::floor(v * inv_length + 0.5);
    return v;
  }
  // Squared shortest-image distance, in scalars: writing single components of an
  // Eigen vector then reading it whole stalls on store forwarding in a hot loop.
  inline double distance_sq(const Vec3& a, const Vec3& b) const {
    double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
    if (periodic[0]) dx = wrap_component(dx, length[0], inv_length[0]);
    if (periodic[1]) dy = wrap_component(dy, length[1], inv_length[1]);
    if (periodic[2]) dz = wrap_component(dz, length[2], inv_length[2]);
    return dx * dx + dy * dy + dz * dz;
  }
  // The image code that turns x_i - x_j into its shortest periodic image.
  std::uint8_t image_code(const Vec3& dx) const {
    int code = 0, stride = 1;
    for (int a = 0; a < 3; ++a, stride *= 3) {
      const int s = periodic[a] ? static_cast<int>(std::lround((dx[a] - wrap_component(dx[a], length[a], inv_length[a])) * inv_length[a])) : 0;
      code += (s + 1) * stride;
    }
    return static_cast<std::uint8_t>(code);
  }
};

class NeighborSearch {
 public:
  void init(const Scene& scene);

  // Rebuilds both lists at the current state: wraps periodic positions, moves every
  // member to its body's pose, picks the active members, carries the pairs' histories
  // (State::history) over to the new lists' order.
  void build(const Scene& scene, State& state, int threads);

  // True when a sphere moved more than half the skin (max_sphere_shift_sq is the
  // largest squared displacement since the last build) or a body may have.
  bool needs_rebuild(const Scene& scene, const State& state, double max_sphere_shift_sq) const;

  // The lists' topology (pairs, images) and the references of the last build, into a
  // checkpoint and back (the histories travel in its State); restore throws SceneError
  // on lists that do not fit the scene or the checkpoint's histories.
  void save(Checkpoint& c) const;
  void restore(const Scene& scene, const Checkpoint& c);

  PairList sphere_pairs;
  PairList member_pairs;
  std::vector<Vec3> reference_position;  // spheres, at the last build
  std::vector<std::vector<int>> active_members;  // per body, particle indices
  // Spheres free and awake at the last build, and held ones with a listed pair: the only
  // ones that move or take a force until the next build (a sphere wakes only with a
  // rebuild), so integration and force clearing pass over these, not over a bed asleep.
  std::vector<int> active_spheres;
  std::vector<int> busy_sphere_rows;  // rows of sphere_pairs with partners, ascending
  // From the lists and State::motion (and the busy rows from the sphere list); zeroes the
  // force of the spheres left out.
  void collect_active_spheres(const Scene& scene, State& state);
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
  Vec3 inv_cell_size_ = Vec3::Ones();
  std::array<int, 3> dims_{1, 1, 1};
  // binned_[cell_start_[c], cell_start_[c + 1]) are cell c's spheres, its held ones first,
  // up to cell_held_end_[c]
  std::vector<int> cell_start_, cell_held_end_;
  // the spheres in cell order, structure of arrays, each column kCandidatePadding longer
  // (candidate_filter.hpp): the candidate loops stream through these
  struct BinnedSpheres {
    std::vector<double> x, y, z, radius;
    std::vector<std::int64_t> index;
    CandidateColumns columns() const { return {x.data(), y.data(), z.data(), radius.data(), index.data()}; }
  } binned_;
  // per chunk of cells: its pairs (lo << 32 | hi), the first `count` of `keys`, reused
  struct FoundPairs {
    std::vector<std::uint64_t> keys;
    size_t count = 0;
  };
  std::vector<FoundPairs> found_;
  double cutoff_cell_ = 0.0;  // at least the largest reach of any pair
  Vec3 sphere_lo_ = Vec3::Zero(), sphere_hi_ = Vec3::Zero();  // the spheres' bounds at the build

  void collect_active_members(const Scene& scene);  // from the member rows
  void bin_spheres(const Scene& scene, const State& state);
  std::array<int, 3> cell_coords(const Vec3& p) const;
  int cell_index(const std::array<int, 3>& c) const { return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0]; }
  std::array<int, 3> cell_coords_of(int cell) const {
    return {cell % dims_[0], (cell / dims_[0]) % dims_[1], cell / (dims_[0] * dims_[1])};
  }
  // The distinct cells of the 3 x 3 x 3 stencil around a cell (fewer when an axis ends
  // there, or is periodic with fewer than 3 cells), in z, y, x order.
  struct CellsNear {
    std::array<int, 27> cell{};
    int count = 0;
  };
  CellsNear cells_near(const std::array<int, 3>& c) const;
  // Ranges of binned_ to scan, adjacent ones merged, and how many spheres they hold.
  struct Stencil {
    std::array<std::array<int, 2>, 28> ranges{};
    int count = 0;
    int items = 0;
    void add(int begin, int end);
  };
  Stencil stencil_near(const Vec3& p) const;  // every sphere of the cells near p
  // Appends to `out` the index of every sphere of the stencil around p for which
  // hit(position, radius) is true, in cell order.
  template <class Hit>
  void append_near(const Vec3& p, std::vector<int>& out, Hit&& hit) const;
  // Every sphere-sphere pair within reach with at least one awake sphere, found once:
  // from the lower of the two cells, or the earlier item of one cell, by the awake one
  // when the other is held (held spheres do not search).
  void find_sphere_pairs(double skin, int threads, PairList& list);
  void append_pairs_of_cell(int cell, double skin, FoundPairs& out) const;
};

}  // namespace dem
