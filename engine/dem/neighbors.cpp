#include "dem/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dem/bodies.hpp"

namespace dem {

namespace {

// Builds CSR rows (the member list's) in parallel, in chunks of rows taken by whichever
// thread is free (a wheel's members differ in cost by their height over the bed) and
// joined in row order, so the result is the same for any thread count. fill(row, out)
// appends partners.
template <class Fill>
void build_rows(int rows, int threads, PairList& list, Fill&& fill) {
  constexpr int kChunkRows = 512;
  const int chunks = (rows + kChunkRows - 1) / kChunkRows;
  std::vector<std::vector<int>> partners(chunks);
  std::vector<int> counts(rows, 0);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int c = 0; c < chunks; ++c) {
    std::vector<int>& out = partners[c];
    const int end = std::min(rows, (c + 1) * kChunkRows);
    for (int r = c * kChunkRows; r < end; ++r) {
      const size_t before = out.size();
      fill(r, out);
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
      counts[r] = static_cast<int>(out.size() - before);
    }
  }
  list.offsets.assign(rows + 1, 0);
  for (int r = 0; r < rows; ++r) list.offsets[r + 1] = list.offsets[r] + counts[r];
  list.partner.clear();
  list.partner.reserve(list.offsets[rows]);
  for (const auto& p : partners) list.partner.insert(list.partner.end(), p.begin(), p.end());
}

// The sphere list's rows (row r is sphere r) of ascending partners from pairs
// (lo << 32 | hi) found in any order: a counting sort by row, then each row's few
// partners sorted, so the list is the same however the search was split. (A template
// only because Found, NeighborSearch::FoundPairs, is private.)
template <class Found>
void rows_from_pairs(const std::vector<Found>& found, PairList& list, int threads) {
  const int rows = list.rows();
  list.offsets.assign(static_cast<size_t>(rows) + 1, 0);
  for (const Found& f : found)
    for (size_t k = 0; k < f.count; ++k) ++list.offsets[(f.keys[k] >> 32) + 1];
  for (int r = 0; r < rows; ++r) list.offsets[r + 1] += list.offsets[r];
  list.partner.resize(static_cast<size_t>(list.offsets[rows]));
  std::vector<int> next(list.offsets.begin(), list.offsets.end() - 1);
  for (const Found& f : found)
    for (size_t k = 0; k < f.count; ++k) list.partner[next[f.keys[k] >> 32]++] = static_cast<int>(f.keys[k] & 0xffffffffu);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < rows; ++r) std::sort(list.partner.begin() + list.offsets[r], list.partner.begin() + list.offsets[r + 1]);
}

// The histories of the fresh list's pairs: an old pair's where it is in both lists (rows
// and partners ascending), zero for a new one. Rows are independent, so they are shared
// among threads with no effect on the result.
std::vector<Vec3> carry_history(const PairList& old, const std::vector<Vec3>& old_history, const PairList& fresh,
                                int threads) {
  std::vector<Vec3> history(fresh.partner.size(), Vec3::Zero());
  const auto old_begin = old.row_particle.begin(), old_end = old.row_particle.end();
  const int old_rows = old.rows();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int rn = 0; rn < fresh.rows(); ++rn) {
    const int particle = fresh.row_particle[rn];
    int ro = rn;  // the sphere list has a row for every sphere: no search
    if (ro >= old_rows || old.row_particle[ro] != particle) {
      const auto found = std::lower_bound(old_begin, old_end, particle);
      if (found == old_end || *found != particle) continue;
      ro = static_cast<int>(found - old_begin);
    }
    int ko = old.offsets[ro];
    const int ko_end = old.offsets[ro + 1];
    for (int kn = fresh.offsets[rn]; kn < fresh.offsets[rn + 1] && ko < ko_end; ++kn) {
      while (ko < ko_end && old.partner[ko] < fresh.partner[kn]) ++ko;
      if (ko < ko_end && old.partner[ko] == fresh.partner[kn]) history[kn] = old_history[ko];
    }
  }
  return history;
}

// Records each pair's periodic image at the build (rows shared among threads, as above).
void assign_images(PairList& list, const State& state, const PeriodicWrap& wrap, int threads) {
  list.image.assign(list.partner.size(), 13);  // 13: no shift
  if (!(wrap.periodic[0] || wrap.periodic[1] || wrap.periodic[2])) return;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < list.rows(); ++r) {
    const Vec3& xi = state.position[list.row_particle[r]];
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k)
      list.image[k] = wrap.image_code(xi - state.position[list.partner[k]]);
  }
}

// Keeps only the rows that have partners.
void drop_empty_rows(PairList& list) {
  PairList kept;
  kept.offsets.push_back(0);
  for (int r = 0; r < list.rows(); ++r) {
    if (list.offsets[r + 1] == list.offsets[r]) continue;
    kept.row_particle.push_back(list.row_particle[r]);
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) kept.partner.push_back(list.partner[k]);
    kept.offsets.push_back(static_cast<int>(kept.partner.size()));
  }
  list = std::move(kept);
}

// A list as one entry per pair, in list order (a checkpoint's form).
CheckpointPairs flatten(const PairList& list) {
  CheckpointPairs out;
  out.particle.reserve(list.partner.size());
  for (int r = 0; r < list.rows(); ++r)
    out.particle.insert(out.particle.end(), list.offsets[r + 1] - list.offsets[r], list.row_particle[r]);
  out.partner = list.partner;
  out.image = list.image;
  return out;
}

// A list from its pairs. Rows cover the particles [first, end): every one of them
// (every_row: the sphere list) or only those with pairs (the member list). Throws
// SceneError when the pairs are not in list order or name particles the scene lacks.
PairList unflatten(const CheckpointPairs& pairs, size_t history_size, int first, int end, bool every_row,
                   int sphere_count, const char* what) {
  const auto fail = [what](const std::string& why) {
    throw SceneError(std::string("checkpoint ") + what + " pairs do not fit the scene: " + why);
  };
  const size_t count = pairs.partner.size();
  if (pairs.particle.size() != count || pairs.image.size() != count || history_size != count)
    fail("particle, partner, image and history have " + std::to_string(pairs.particle.size()) + ", " +
         std::to_string(count) + ", " + std::to_string(pairs.image.size()) + " and " +
         std::to_string(history_size) + " entries");
  PairList list;
  list.offsets.push_back(0);
  if (every_row)
    for (int p = first; p < end; ++p) list.row_particle.push_back(p);
  int row = -1;  // index in row_particle of pair k's row
  for (size_t k = 0; k < count; ++k) {
    const int i = pairs.particle[k], j = pairs.partner[k];
    const std::string at = "pair " + std::to_string(k) + " (" + std::to_string(i) + ", " + std::to_string(j) + ")";
    if (i < first || i >= end) fail(at + ": particle outside [" + std::to_string(first) + ", " + std::to_string(end) + ")");
    if (j < 0 || j >= sphere_count) fail(at + ": partner is not one of the " + std::to_string(sphere_count) + " spheres");
    if (pairs.image[k] >= 27) fail(at + ": image code " + std::to_string(pairs.image[k]));
    const bool same_row = k > 0 && pairs.particle[k - 1] == i;
    if (k > 0 && (i < pairs.particle[k - 1] || (same_row && j <= pairs.partner[k - 1])))
      fail(at + ": not in list order");
    if (same_row) continue;
    // close the rows up to pair k's
    const int target = every_row ? i - first : row + 1;
    while (static_cast<int>(list.offsets.size()) <= target) list.offsets.push_back(static_cast<int>(k));
    if (!every_row) list.row_particle.push_back(i);
    row = target;
  }
  const int rows = every_row ? end - first : row + 1;
  while (static_cast<int>(list.offsets.size()) <= rows) list.offsets.push_back(static_cast<int>(count));
  list.partner = pairs.partner;
  list.image = pairs.image;
  return list;
}

}  // namespace

void PairList::index_pairs(int spheres) {
  pair_particle.resize(partner.size());
  for (int r = 0; r < rows(); ++r)
    std::fill(pair_particle.begin() + offsets[r], pair_particle.begin() + offsets[r + 1], row_particle[r]);
  image_offset.resize(image.size());
  for (size_t k = 0; k < image.size(); ++k) image_offset[k] = 3 * image[k];
  // a counting sort of the pairs by partner, stable: each partner's pairs stay in list order
  incoming_offsets.assign(static_cast<size_t>(spheres) + 1, 0);
  for (const int j : partner) ++incoming_offsets[static_cast<size_t>(j) + 1];
  for (int j = 0; j < spheres; ++j) incoming_offsets[j + 1] += incoming_offsets[j];
  incoming.resize(partner.size());
  std::vector<int> next(incoming_offsets.begin(), incoming_offsets.end() - 1);
  for (int k = 0; k < pair_count(); ++k) incoming[next[partner[k]]++] = k;
  first_incoming_row.assign(static_cast<size_t>(spheres), std::numeric_limits<int>::max());
  for (int j = 0; j < spheres; ++j)
    if (incoming_offsets[j + 1] > incoming_offsets[j]) first_incoming_row[j] = pair_particle[incoming[incoming_offsets[j]]];
}

void NeighborSearch::init(const Scene& scene) {
  wrap.periodic = scene.effects.periodic;
  wrap.length = scene.domain.size();
  wrap.inv_length = wrap.length.cwiseInverse();
  for (int code = 0; code < 27; ++code) {
    const Vec3 s(code % 3 - 1, (code / 3) % 3 - 1, code / 9 - 1);
    wrap.image_shift[code] = -s.cwiseProduct(wrap.length);
  }
  double max_sphere_r = 0.0;
  for (int i = 0; i < scene.sphere_count; ++i) max_sphere_r = std::max(max_sphere_r, scene.radius[i]);
  cutoff_cell_ = std::max(2.0 * max_sphere_r, max_sphere_r + scene.max_member_radius) +
                 scene.numerics.skin;
  body_reference_.assign(scene.bodies.size(), {});
  active_members.assign(scene.bodies.size(), {});
  reference_position.clear();
}

std::array<int, 3> NeighborSearch::cell_coords(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    int v = static_cast<int>(std::floor((p[a] - origin_[a]) * inv_cell_size_[a]));
    if (wrap.periodic[a]) {
      // positions are wrapped at the build, so at most one box away
      if (v < 0) v += dims_[a];
      if (v >= dims_[a]) v -= dims_[a];
      v = std::clamp(v, 0, dims_[a] - 1);
    } else {
      v = std::clamp(v, 0, dims_[a] - 1);
    }
    c[a] = v;
  }
  return c;
}

void NeighborSearch::bin_spheres(const Scene& scene, const State& state) {
  const int n = scene.sphere_count;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(state.position[i]);
    hi = hi.cwiseMax(state.position[i]);
  }
  if (n == 0) lo = hi = scene.domain.lo;
  sphere_lo_ = lo;
  sphere_hi_ = hi;
  std::int64_t total = 1;
  for (int a = 0; a < 3; ++a) {
    double start = lo[a] - cutoff_cell_, extent = hi[a] - lo[a] + 2.0 * cutoff_cell_;
    if (wrap.periodic[a]) {
      start = scene.domain.lo[a];
      extent = wrap.length[a];
    }
    dims_[a] = std::max(1, static_cast<int>(extent / cutoff_cell_));
    // a sparse cloud must not allocate a huge grid
    while (static_cast<std::int64_t>(dims_[a]) * total > 8LL * n + 4096 && dims_[a] > 1 &&
           !wrap.periodic[a])
      dims_[a] = std::max(1, dims_[a] / 2);
    total *= dims_[a];
    origin_[a] = start;
    cell_size_[a] = extent / dims_[a];
    inv_cell_size_[a] = 1.0 / cell_size_[a];
  }
  // counting sort of spheres into cells, each cell's held spheres first
  std::vector<int> cell_of(n);
  std::vector<int> held_count(total, 0);
  cell_start_.assign(total + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell_of[i] = cell_index(cell_coords(state.position[i]));
    ++cell_start_[cell_of[i] + 1];
    held_count[cell_of[i]] += held(state.motion[i]) ? 1 : 0;
  }
  for (std::int64_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_held_end_.resize(total);
  std::vector<int> next_held(cell_start_.begin(), cell_start_.end() - 1), next_awake(total);
  for (std::int64_t c = 0; c < total; ++c) next_awake[c] = cell_held_end_[c] = cell_start_[c] + held_count[c];
  const size_t padded = static_cast<size_t>(n) + kCandidatePadding;
  for (auto* column : {&binned_.x, &binned_.y, &binned_.z, &binned_.radius}) column->assign(padded, 0.0);
  binned_.index.assign(padded, 0);
  for (int i = 0; i < n; ++i) {
    const int k = held(state.motion[i]) ? next_held[cell_of[i]]++ : next_awake[cell_of[i]]++;
    binned_.x[k] = state.position[i].x();
    binned_.y[k] = state.position[i].y();
    binned_.z[k] = state.position[i].z();
    binned_.radius[k] = scene.radius[i];
    binned_.index[k] = i;
  }
}

NeighborSearch::CellsNear NeighborSearch::cells_near(const std::array<int, 3>& c) const {
  std::array<std::array<int, 3>, 3> axis_cells{};
  std::array<int, 3> axis_count{};
  for (int a = 0; a < 3; ++a) {
    int count = 0;
    const int n = dims_[a];
    if (n < 3 && wrap.periodic[a]) {
      for (int v = 0; v < n; ++v) axis_cells[a][count++] = v;
    } else {
      for (int off = -1; off <= 1; ++off) {
        int v = c[a] + off;
        if (wrap.periodic[a]) {
          v = v < 0 ? v + n : (v >= n ? v - n : v);
        } else if (v < 0 || v >= n) {
          continue;
        }
        axis_cells[a][count++] = v;
      }
    }
    axis_count[a] = count;
  }
  CellsNear near;
  for (int iz = 0; iz < axis_count[2]; ++iz)
    for (int iy = 0; iy < axis_count[1]; ++iy)
      for (int ix = 0; ix < axis_count[0]; ++ix)
        near.cell[near.count++] = cell_index({axis_cells[0][ix], axis_cells[1][iy], axis_cells[2][iz]});
  return near;
}

// Neighbours along x are neighbours in binned_: one range, one loop exit fewer.
void NeighborSearch::Stencil::add(int begin, int end) {
  if (begin == end) return;
  if (count > 0 && ranges[count - 1][1] == begin) {
    ranges[count - 1][1] = end;
  } else {
    ranges[count++] = {begin, end};
  }
  items += end - begin;
}

NeighborSearch::Stencil NeighborSearch::stencil_near(const Vec3& p) const {
  const CellsNear near = cells_near(cell_coords(p));
  Stencil s;
  for (int c = 0; c < near.count; ++c) s.add(cell_start_[near.cell[c]], cell_start_[near.cell[c] + 1]);
  return s;
}

// Every candidate is written and the count advanced by hit's verdict, without a branch:
// most candidates of a stencil are rejected, in no order a branch predictor could learn.
template <class Hit>
void NeighborSearch::append_near(const Vec3& p, std::vector<int>& out, Hit&& hit) const {
  const Stencil s = stencil_near(p);
  const std::size_t before = out.size();
  out.resize(before + static_cast<std::size_t>(s.items));
  int* __restrict found = out.data() + before;
  const double *__restrict x = binned_.x.data(), *__restrict y = binned_.y.data(), *__restrict z = binned_.z.data();
  const double* __restrict radius = binned_.radius.data();
  const std::int64_t* __restrict index = binned_.index.data();
  int hits = 0;
  for (int c = 0; c < s.count; ++c)
    for (int k = s.ranges[c][0]; k < s.ranges[c][1]; ++k) {
      found[hits] = static_cast<int>(index[k]);
      hits += hit(Vec3(x[k], y[k], z[k]), radius[k]) ? 1 : 0;
    }
  out.resize(before + static_cast<std::size_t>(hits));
}

// The pairs of each awake sphere of one cell: with every sphere of a later cell near it,
// the later spheres of its own cell, and the held spheres of its own and earlier cells.
// The reach and distance are taken in the order of the pair's indices (lower first), as
// a search from the lower row would take them, so the pairs are the same to the last bit.
void NeighborSearch::append_pairs_of_cell(int cell, double skin, FoundPairs& out) const {
  const int begin = cell_held_end_[cell], end = cell_start_[cell + 1];
  if (begin == end) return;
  const CellsNear near = cells_near(cell_coords_of(cell));
  const CandidateColumns columns = binned_.columns();
  CandidateQuery query;
  query.skin = skin;
  query.periodic = wrap.periodic;
  for (int a = 0; a < 3; ++a) {
    query.length[a] = wrap.length[a];
    query.inv_length[a] = wrap.inv_length[a];
  }
  size_t count = out.count;
  for (int k = begin; k < end; ++k) {
    Stencil s;
    for (int c = 0; c < near.count; ++c) {
      const int other = near.cell[c];
      if (other > cell) {
        s.add(cell_start_[other], cell_start_[other + 1]);
      } else if (other < cell) {
        s.add(cell_start_[other], cell_held_end_[other]);
      } else {
        s.add(cell_start_[cell], begin);
        s.add(k + 1, end);
      }
    }
    const size_t room = count + static_cast<size_t>(s.items) + kCandidatePadding;
    if (out.keys.size() < room) out.keys.resize(2 * room);
    query.x = columns.x[k];
    query.y = columns.y[k];
    query.z = columns.z[k];
    query.radius = columns.radius[k];
    query.index = columns.index[k];
    count += static_cast<size_t>(filter_candidates(columns, s.ranges.data(), s.count, query, out.keys.data() + count));
  }
  out.count = count;  // once: neighbouring chunks' counts share a cache line
}

// Cells in chunks taken by whichever thread is free (a settling bed's cells differ in
// cost by its height); the pairs are sorted into rows after, so the split does not matter.
void NeighborSearch::find_sphere_pairs(double skin, int threads, PairList& list) {
  constexpr int kChunkCells = 64;
  const int cells = static_cast<int>(cell_held_end_.size());
  const int chunks = (cells + kChunkCells - 1) / kChunkCells;
  found_.resize(static_cast<size_t>(chunks));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    FoundPairs& out = found_[chunk];
    out.count = 0;
    const int end = std::min(cells, (chunk + 1) * kChunkCells);
    for (int cell = chunk * kChunkCells; cell < end; ++cell) append_pairs_of_cell(cell, skin, out);
  }
  rows_from_pairs(found_, list, threads);
}

void NeighborSearch::build(const Scene& scene, State& state, int threads) {
  const int n = scene.sphere_count;
  const double skin = scene.numerics.skin;

  // wrap free spheres back into the periodic box
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      if (wrap.periodic[a]) {
        const double rel = state.position[i][a] - scene.domain.lo[a];
        state.position[i][a] -= wrap.length[a] * std::floor(rel * wrap.inv_length[a]);
      }
  bin_spheres(scene, state);

  // sphere-sphere pairs, j > i, never two held (frozen or asleep) spheres
  PairList spheres;
  spheres.row_particle.resize(n);
  for (int i = 0; i < n; ++i) spheres.row_particle[i] = i;
  find_sphere_pairs(skin, threads, spheres);
  state.history.sphere_pairs = carry_history(sphere_pairs, state.history.sphere_pairs, spheres, threads);
  assign_images(spheres, state, wrap, threads);
  spheres.index_pairs(n);
  sphere_pairs = std::move(spheres);

  // members: move all to their body's pose, keep those with a sphere within reach
  const int first_member = n;
  const Vec3* __restrict pos = state.position.data();
  const double* __restrict radius = scene.radius.data();
  const int members = scene.particle_count() - n;
  for (size_t b = 0; b < scene.bodies.size(); ++b) sync_members(scene, state, static_cast<int>(b));
  PairList member_list;
  member_list.row_particle.resize(members);
  for (int m = 0; m < members; ++m) member_list.row_particle[m] = first_member + m;
  build_rows(members, threads, member_list, [&](int row, std::vector<int>& out) {
    const int m = first_member + row;
    const Vec3 xm = pos[m];
    // a member beyond the spheres' bounds by more than any reach (most of a wheel above
    // the bed) has no partner: skip its search
    for (int a = 0; a < 3; ++a)
      if (!wrap.periodic[a] && (xm[a] < sphere_lo_[a] - cutoff_cell_ || xm[a] > sphere_hi_[a] + cutoff_cell_)) return;
    const double rm_skin = radius[m] + skin;
    append_near(xm, out, [=, &w = wrap](const Vec3& b_position, double b_radius) {
      const double reach = rm_skin + b_radius;
      return w.distance_sq(xm, b_position) < reach * reach;
    });
  });
  drop_empty_rows(member_list);
  state.history.member_pairs = carry_history(member_pairs, state.history.member_pairs, member_list, threads);
  assign_images(member_list, state, wrap, threads);
  member_list.index_pairs(n);
  member_pairs = std::move(member_list);
  collect_active_members(scene);
  collect_active_spheres(scene, state);

  // references for the next rebuild check
  reference_position.assign(state.position.begin(), state.position.begin() + n);
  for (size_t b = 0; b < scene.bodies.size(); ++b)
    body_reference_[b] = {state.bodies[b].position, state.bodies[b].orientation};
  ++builds;
}

bool NeighborSearch::needs_rebuild(const Scene& scene, const State& state,
                                   double max_sphere_shift_sq) const {
  const double half_skin = 0.5 * scene.numerics.skin;
  if (max_sphere_shift_sq > half_skin * half_skin) return true;
  for (size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodyState& bs = state.bodies[b];
    const Pose& ref = body_reference_[b];
    const Quat rel = bs.orientation * ref.orientation.conjugate();
    const double angle = 2.0 * std::atan2(rel.vec().norm(), std::abs(rel.w()));
    const double shift = (bs.position - ref.position).norm() + angle * scene.bodies[b].reach;
    if (shift > half_skin) return true;
  }
  return false;
}

void NeighborSearch::collect_active_members(const Scene& scene) {
  for (auto& active : active_members) active.clear();
  for (int r = 0; r < member_pairs.rows(); ++r) {
    const int m = member_pairs.row_particle[r];
    active_members[scene.body[m]].push_back(m);
  }
}

void NeighborSearch::collect_active_spheres(const Scene& scene, State& state) {
  const int n = scene.sphere_count;
  std::vector<unsigned char> active(n, 0);
  for (int i = 0; i < n; ++i) active[i] = state.motion[i] == Motion::kFree;
  busy_sphere_rows.clear();
  for (int r = 0; r < sphere_pairs.rows(); ++r)
    if (sphere_pairs.offsets[r + 1] > sphere_pairs.offsets[r]) {
      busy_sphere_rows.push_back(r);
      active[sphere_pairs.row_particle[r]] = 1;
    }
  for (const PairList* list : {&sphere_pairs, &member_pairs})  // member rows are members, not spheres
    for (const int j : list->partner) active[j] = 1;
  active_spheres.clear();
  for (int i = 0; i < n; ++i) {
    if (active[i]) {
      active_spheres.push_back(i);
    } else {  // held and unlisted: nothing acts on it until it is listed again
      state.force[i].setZero();
      state.torque[i].setZero();
    }
  }
}

void NeighborSearch::save(Checkpoint& c) const {
  c.sphere_pairs = flatten(sphere_pairs);
  c.member_pairs = flatten(member_pairs);
  c.reference_position = reference_position;
  c.body_reference_position.clear();
  c.body_reference_orientation.clear();
  for (const Pose& pose : body_reference_) {
    c.body_reference_position.push_back(pose.position);
    c.body_reference_orientation.push_back(pose.orientation);
  }
  c.list_builds = builds;
}

void NeighborSearch::restore(const Scene& scene, const Checkpoint& c) {
  const int n = scene.sphere_count;
  if (static_cast<int>(c.reference_position.size()) != n ||
      c.body_reference_position.size() != scene.bodies.size() ||
      c.body_reference_orientation.size() != scene.bodies.size())
    throw SceneError("checkpoint list references do not fit the scene: " +
                     std::to_string(c.reference_position.size()) + " sphere positions and " +
                     std::to_string(c.body_reference_position.size()) + " body poses for " +
                     std::to_string(n) + " spheres and " + std::to_string(scene.bodies.size()) + " bodies");
  const ContactHistory& history = c.state.history;
  PairList spheres = unflatten(c.sphere_pairs, history.sphere_pairs.size(), 0, n, true, n, "sphere-sphere");
  PairList members =
      unflatten(c.member_pairs, history.member_pairs.size(), n, scene.particle_count(), false, n, "member-sphere");
  spheres.index_pairs(n);
  members.index_pairs(n);
  sphere_pairs = std::move(spheres);
  member_pairs = std::move(members);
  collect_active_members(scene);
  reference_position = c.reference_position;
  for (size_t b = 0; b < scene.bodies.size(); ++b)
    body_reference_[b] = {c.body_reference_position[b], c.body_reference_orientation[b]};
  builds = c.list_builds;
}

}  // namespace dem
