#include "dem/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>

#include "dem/contact_batch.hpp"
#include "dem/contact_law.hpp"
#include "dem/contact_view.hpp"

namespace dem {

namespace {

// Per-thread tallies, combined in thread order (deterministic).
struct Tally {
  int contacts = 0;
  std::vector<int> body_contacts;
  double worst_ratio = 0.0;
  int worst_i = -1, worst_j = -1;
  void merge(const Tally& other) {
    contacts += other.contacts;
    if (other.worst_ratio > worst_ratio) {
      worst_ratio = other.worst_ratio;
      worst_i = other.worst_i;
      worst_j = other.worst_j;
    }
  }
  void note(double ratio, int i, int j) {
    ++contacts;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst_i = i;
      worst_j = j;
    }
  }
};

DEM_KERNEL void add_to(Vec3& a, const law::V3<double>& b) {
  a.x() += b.x;
  a.y() += b.y;
  a.z() += b.z;
}
DEM_KERNEL void subtract_from(Vec3& a, const law::V3<double>& b) {
  a.x() -= b.x;
  a.y() -= b.y;
  a.z() -= b.z;
}

constexpr int kCoefficientFields = 7;  // PairChunk::coefficients
static_assert(sizeof(PairCoefficients) == kCoefficientFields * sizeof(double));
static_assert(sizeof(Vec3) == 3 * sizeof(double));
// chunks are evaluated in whole vectors of the widest target (AVX-512: 8 doubles)
constexpr int kPadLanes = 8;
static_assert(PairChunk::kCapacity % kPadLanes == 0);
// Where the pairs of one block of rows put their forces: straight onto the state, except
// for a partner that is `gathered` (null: every partner, with `shares`), whose share goes
// to the pair's place in `shares` and, with `row_f`, whose own row sum waits there too
// (PartnerShares, forces.hpp).
struct Sinks {
  Vec3* force;
  Vec3* torque;
  PartnerShares* shares;
  const std::uint8_t* gathered;
  Vec3* row_f;
  Vec3* row_t;
  bool shared(int j) const { return shares && (!gathered || gathered[j]); }
};

// The rows of a pair list a thread evaluates: `visit` lists them (null: rows begin..end).
struct RowRange {
  const int* visit;
  int begin, end;
  int row(int v) const { return visit ? visit[v] : v; }
};

// v as it is when `keep`, else +0 in every component, without a branch (whether a listed
// pair touches is a coin toss for the branch predictor).
DEM_KERNEL void keep_if(Vec3& v, bool keep) {
  const std::uint64_t mask = 0 - static_cast<std::uint64_t>(keep);
  for (int a = 0; a < 3; ++a) {
    std::uint64_t bits;
    std::memcpy(&bits, &v[a], sizeof bits);
    bits &= mask;
    std::memcpy(&v[a], &bits, sizeof bits);
  }
}

// Entry `to` of a chunk becomes a copy of entry `from` (padding to whole vectors).
void copy_entry(PairChunk& c, int from, int to) {
  c.pair[to] = c.pair[from];
  c.rsum[to] = c.rsum[from];
  c.inv_mass_sum[to] = c.inv_mass_sum[from];
  c.radius_i[to] = c.radius_i[from];
  c.radius_j[to] = c.radius_j[from];
  c.guard_i[to] = c.guard_i[from];
  c.guard_j[to] = c.guard_j[from];
  for (int a = 0; a < 3; ++a)
    for (double(*field)[PairChunk::kCapacity] : {c.dx, c.v_i, c.v_j, c.w_i, c.w_j, c.shear_in})
      field[a][to] = field[a][from];
  for (int f = 0; f < 7; ++f) c.coefficients[f][to] = c.coefficients[f][from];
}

// What a touching entry of a chunk needs besides its geometry: both sides' velocity, spin
// and guard radius, the history, the coefficients (unless the list shares one set).
DEM_KERNEL void copy_sides(const ContactView& cv, int i, int j, const Vec3& history, const double* uniform,
                           PairChunk& c, int e) {
  for (int a = 0; a < 3; ++a) {
    c.v_i[a][e] = cv.velocity[i][a];
    c.v_j[a][e] = cv.velocity[j][a];
    c.w_i[a][e] = cv.spin[i][a];
    c.w_j[a][e] = cv.spin[j][a];
    c.shear_in[a][e] = history[a];
  }
  c.guard_i[e] = cv.guard_radius[i];
  c.guard_j[e] = cv.guard_radius[j];
  if (uniform) return;
  const double* k = &cv.pairs[cv.coefficient_index(cv.material[i], cv.material[j])].kn;
  for (int f = 0; f < kCoefficientFields; ++f) c.coefficients[f][e] = k[f];
}

template <bool kCohesion, bool kRolling, bool kRestitution, bool kPeriodic>
struct Kernel {
  static constexpr unsigned kBits = (kCohesion ? 1u : 0u) | (kRolling ? 2u : 0u) | (kRestitution ? 4u : 0u) |
                                    (kPeriodic ? 8u : 0u);

  // A touching pair's forces, summed in list order (the order fixes the bits).
  DEM_KERNEL static void accumulate(const Sinks& s, int i, int j, int pair, const law::V3<double>& f,
                                    const law::V3<double>& t_i, const law::V3<double>& t_j, double ratio,
                                    Vec3& fi, Vec3& ti, Tally& tally) {
    add_to(fi, f);
    add_to(ti, t_i);
    if (s.shared(j)) {
      s.shares->force[pair] = {f.x, f.y, f.z};
      s.shares->torque[pair] = {t_j.x, t_j.y, t_j.z};
    } else {
      subtract_from(s.force[j], f);
      add_to(s.torque[j], t_j);
    }
    tally.note(ratio, i, j);
  }

  DEM_KERNEL static void close_row(const Scene& sc, const Sinks& s, int i, const Vec3& fi, const Vec3& ti,
                                   int touching_before, Tally& tally) {
    const bool waits = s.row_f && s.gathered[i];
    (waits ? s.row_f : s.force)[i] += fi;
    (waits ? s.row_t : s.torque)[i] += ti;
    if (sc.body[i] >= 0) tally.body_contacts[sc.body[i]] += tally.contacts - touching_before;
  }

  // The scalar reference: one contact per evaluation, in list order.
  static void rows_scalar(const Scene& sc, const ContactView& cv, const PairList& list, Vec3* history,
                          bool advance, const Sinks& s, RowRange range, Tally& tally) {
    for (int v = range.begin; v < range.end; ++v) {
      const int r = range.row(v);
      const int i = list.row_particle[r];
      const law::Side<Lanes> si = cv.side(i);
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      const int touching_before = tally.contacts;
      for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) {
        const int j = list.partner[k];
        const law::V3<double> shift = kPeriodic ? lanes(cv.image_shift[list.image[k]]) : law::V3<double>{0, 0, 0};
        const law::Side<Lanes> sj = cv.side(j);
        const law::PairGeometry<Lanes> g = law::pair_geometry<Lanes, kPeriodic>(si, sj, shift);
        if (s.shares) s.shares->touching[k] = g.touching;
        if (!g.touching) {
          history[k].setZero();  // the history is dropped when the spheres separate
          continue;
        }
        const law::PairResult<Lanes> res = law::evaluate_pair<Lanes, kCohesion, kRolling, kRestitution>(
            si, sj, g, cv.coefficients(cv.material[i], cv.material[j]), lanes(history[k]), cv.dt, advance);
        history[k] = {res.shear.x, res.shear.y, res.shear.z};
        accumulate(s, i, j, k, res.f, res.t_i, res.t_j, res.overlap_ratio, fi, ti, tally);
      }
      close_row(sc, s, i, fi, ti, touching_before, tally);
    }
  }

  // Walks the rows of a range in order, each with its particle and where its pairs end.
  struct RowCursor {
    const PairList& list;
    RowRange range;
    int v, i = -1, end = 0;
    RowCursor(const PairList& l, RowRange r) : list(l), range(r), v(r.begin) { open(); }
    void open() {
      if (v >= range.end) return;
      const int r = range.row(v);
      i = list.row_particle[r];
      end = list.offsets[r + 1];
    }
    void next() {
      ++v;
      open();
    }
  };

  // The vectorised evaluator (contact_batch.hpp), in three steps over the consecutive
  // pairs of a range (rows left out have none). 1: every listed pair is tested as the
  // scalar reference tests it (law::pair_geometry), without a branch (whether a listed
  // pair touches is a coin toss for the branch predictor): its index goes to the next
  // free place of `touching`, which only a touching pair keeps, and the history of a pair
  // apart is dropped. 2: the touching ones, a chunk at a time, get their geometry and
  // sides copied in and are evaluated. 3: their forces are summed in list order, so the
  // bits are the scalar reference's.
  static int find_touching(const ContactView& cv, const PairList& list, Vec3* __restrict history, RowRange range,
                           int* __restrict touching, std::uint8_t* __restrict touched) {
    const int* __restrict partner = list.partner.data();
    const std::uint8_t* __restrict image = list.image.data();
    int count = 0;
    for (int v = range.begin; v < range.end; ++v) {
      const int r = range.row(v);
      const law::Side<Lanes> si = cv.contact_side(list.row_particle[r]);
      for (int k = list.offsets[r], end = list.offsets[r + 1]; k < end; ++k) {
        const law::V3<double> shift = kPeriodic ? lanes(cv.image_shift[image[k]]) : law::V3<double>{0, 0, 0};
        const bool touches = law::pair_geometry<Lanes, kPeriodic>(si, cv.contact_side(partner[k]), shift).touching;
        touching[count] = k;
        count += static_cast<int>(touches);
        keep_if(history[k], touches);  // the history is dropped when the spheres separate
        if (touched) touched[k] = touches;
      }
    }
    return count;
  }

  // Step 2 for entries [first, first + c.count) of `touching`: geometry, sides, history.
  static void fill_chunk(const ContactView& cv, const PairList& list, const Vec3* __restrict history,
                         const int* __restrict touching, const double* uniform, PairChunk& c) {
    const int* __restrict partner = list.partner.data();
    const int* __restrict row_particle = list.pair_particle.data();
    const std::uint8_t* __restrict image = list.image.data();
    for (int e = 0; e < c.count; ++e) {
      const int k = touching[e];
      const int i = row_particle[k], j = partner[k];
      const law::V3<double> shift = kPeriodic ? lanes(cv.image_shift[image[k]]) : law::V3<double>{0, 0, 0};
      const law::Side<Lanes> si = cv.contact_side(i), sj = cv.contact_side(j);
      const law::PairGeometry<Lanes> g = law::pair_geometry<Lanes, kPeriodic>(si, sj, shift);
      c.pair[e] = k;
      c.dx[0][e] = g.dx.x;
      c.dx[1][e] = g.dx.y;
      c.dx[2][e] = g.dx.z;
      c.rsum[e] = g.rsum;
      c.inv_mass_sum[e] = g.inv_mass_sum;
      c.radius_i[e] = si.radius;
      c.radius_j[e] = sj.radius;
      copy_sides(cv, i, j, history[k], uniform, c, e);
    }
    for (int e = c.count; e % kPadLanes != 0; ++e) copy_entry(c, 0, e);  // whole vectors
  }

  static void rows_vector(const Scene& sc, const ContactView& cv, const PairList& list, Vec3* history,
                          const double* uniform, bool advance, const Sinks& s, RowRange range, PairChunk& c,
                          std::vector<int>& touching, Tally& tally) {
    if (range.begin >= range.end) return;
    touching.resize(static_cast<size_t>(list.offsets[range.row(range.end - 1) + 1] - list.offsets[range.row(range.begin)]));
    const int count =
        find_touching(cv, list, history, range, touching.data(), s.shares ? s.shares->touching.data() : nullptr);
    RowCursor sum(list, range);
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    int touching_before = tally.contacts;
    const auto close_row_and_next = [&] {
      close_row(sc, s, sum.i, fi, ti, touching_before, tally);
      fi.setZero();
      ti.setZero();
      touching_before = tally.contacts;
      sum.next();
    };
    for (int first = 0; first < count; first += PairChunk::kCapacity) {
      c.count = std::min(PairChunk::kCapacity, count - first);
      fill_chunk(cv, list, history, touching.data() + first, uniform, c);
      evaluate_pair_chunk(kBits & 7u, uniform, cv.dt, c, advance);
      for (int e = 0; e < c.count; ++e) {
        const int pair = c.pair[e];
        while (pair >= sum.end) close_row_and_next();
        history[pair] = {c.shear[0][e], c.shear[1][e], c.shear[2][e]};
        accumulate(s, sum.i, list.partner[pair], pair, {c.f[0][e], c.f[1][e], c.f[2][e]},
                   {c.t_i[0][e], c.t_i[1][e], c.t_i[2][e]}, {c.t_j[0][e], c.t_j[1][e], c.t_j[2][e]},
                   c.overlap_ratio[e], fi, ti, tally);
      }
    }
    while (sum.v < range.end) close_row_and_next();
  }

  // Plane walls against every free sphere (the evaluator's wall contact: R* = R, m* = m).
  // A wall's push is summed over its spheres in index order, whatever the thread count:
  // each thread keeps its block's (static schedule: contiguous, in thread order).
  static void walls(const Scene& sc, State& st, bool advance, int threads, std::vector<Tally>& tallies,
                    std::vector<std::vector<double>>& push) {
    const int n = sc.sphere_count;
    push.resize(threads);
    for (size_t w = 0; w < sc.walls.size(); ++w) {
      const Scene::Wall& wall = sc.walls[w];
      WallState& ws = st.walls[w];
      const law::V3<double> point = lanes(ws.point), normal = lanes(wall.normal), velocity = lanes(ws.velocity);
      for (std::vector<double>& part : push) part.clear();  // a smaller team (OMP_DYNAMIC) leaves none stale
#pragma omp parallel num_threads(threads)
      {
        std::vector<double>& pushed = push[omp_get_thread_num()];
        Tally local;  // thread-local: no false sharing in the loop
        const ContactView cv(sc, st, PeriodicWrap{});
        Vec3* history = st.history.walls.data() + w * n;
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i) {
          if (held(st.motion[i])) continue;
          const law::WallGeometry<Lanes> g = law::wall_geometry<Lanes>(cv.contact_side(i), point, normal);
          if (!g.touching) {
            history[i].setZero();
            continue;
          }
          const law::WallResult<Lanes> res = law::evaluate_wall<Lanes, kCohesion, kRolling, kRestitution>(
              cv.side(i), g, normal, velocity, cv.coefficients(sc.material[i], wall.material), lanes(history[i]), cv.dt,
              advance);
          history[i] = {res.shear.x, res.shear.y, res.shear.z};
          add_to(st.force[i], res.f);
          add_to(st.torque[i], res.t_lever);
          if constexpr (kRolling) add_to(st.torque[i], res.t_roll);
          pushed.push_back(res.f_n);
          local.note(res.overlap_ratio, i, -1 - static_cast<int>(w));
        }
        tallies[omp_get_thread_num()].merge(local);
      }
      ws.normal_force = 0.0;
      for (const std::vector<double>& part : push)
        for (double f : part) ws.normal_force += f;
    }
  }

  // A sphere's partner shares, added in list order (PairList::incoming).
  static void gather_shares(const PairList& list, const PartnerShares& shares, int k, Vec3& f, Vec3& t) {
    for (int q = list.incoming_offsets[k]; q < list.incoming_offsets[k + 1]; ++q) {
      const int pair = list.incoming[q];
      if (!shares.touching[pair]) continue;
      f -= shares.force[pair];
      t += shares.torque[pair];
    }
  }

  // Equal blocks of rows, unless the split of the last step fits this one.
  static void fit_split(ForceWorkspace& work, int rows, int threads) {
    if (static_cast<int>(work.row_split.size()) == threads + 1 && work.row_split.back() == rows) return;
    work.row_split.resize(threads + 1);
    for (int t = 0; t <= threads; ++t) work.row_split[t] = static_cast<int>(static_cast<std::int64_t>(rows) * t / threads);
    work.row_seconds.assign(threads, 0.0);
  }

  // Moves the blocks a quarter of the way toward sizes in proportion to each thread's
  // measured rows per second, so a thread on a slower core (a busy host, a hybrid CPU)
  // gets fewer rows. Only the timing moves them; no result depends on where they lie.
  static void rebalance(ForceWorkspace& work, int threads) {
    std::vector<int>& split = work.row_split;
    const int rows = split.back();
    if (rows < 8 * threads) return;  // too few to move
    std::vector<double>& speed = work.row_speed;
    speed.resize(threads);
    double total = 0.0;
    for (int t = 0; t < threads; ++t) {
      const int n = split[t + 1] - split[t];
      if (n <= 0 || !(work.row_seconds[t] > 0.0)) return;  // nothing measured: keep the split
      speed[t] = n / work.row_seconds[t];
      total += speed[t];
    }
    const int least = std::max(1, rows / (8 * threads));  // every thread keeps some rows
    double wanted = 0.0;
    for (int t = 1; t < threads; ++t) {
      wanted += rows * speed[t - 1] / total;
      const int moved = split[t] + static_cast<int>(std::lround(0.25 * (wanted - split[t])));
      split[t] = std::clamp(moved, split[t - 1] + least, rows - least * (threads - t));
    }
  }

  static ContactSummary run(const Scene& sc, State& st, const NeighborSearch& nb, ForceWorkspace& work,
                            bool advance, int threads) {
    const int n = sc.sphere_count;
    const bool vector = sc.numerics.contact_kernel == ContactKernel::kVector;
    std::vector<Tally> tallies(threads);
    for (Tally& tl : tallies) tl.body_contacts.assign(sc.bodies.size(), 0);
    const PairList& spheres = nb.sphere_pairs;
    const PairList& members = nb.member_pairs;
    // one thread adds every share where it goes; more gather some (PartnerShares)
    const bool shared = threads > 1;
    if (shared) {
      fit_split(work, spheres.rows(), threads);
      work.sphere_shares.fit(spheres.partner.size());
      work.member_shares.fit(members.partner.size());
      work.gathered.resize(n);
      if (static_cast<int>(work.row_force.size()) != n) {
        work.row_force.assign(n, Vec3::Zero());
        work.row_torque.assign(n, Vec3::Zero());
      }
    }
    while (vector && static_cast<int>(work.chunks.size()) < threads) work.chunks.push_back(std::make_unique<PairChunk>());
    if (vector && static_cast<int>(work.touching.size()) < threads) work.touching.resize(threads);
    const int* active = nb.active_spheres.data();
    const int active_count = static_cast<int>(nb.active_spheres.size());
    Vec3* force = st.force.data();
    Vec3* torque = st.torque.data();
    const Sinks sphere_sinks =
        shared ? Sinks{force, torque, &work.sphere_shares, work.gathered.data(), work.row_force.data(), work.row_torque.data()}
               : Sinks{force, torque, nullptr, nullptr, nullptr, nullptr};
    // member rows are shared by rows, not by spheres: every sphere's share is gathered
    const Sinks member_sinks = {force, torque, shared ? &work.member_shares : nullptr, nullptr, nullptr, nullptr};
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const int nt = omp_get_num_threads();
      // contiguous blocks of rows per thread
      auto block = [&](int rows, int& b, int& e) {
        b = static_cast<int>(static_cast<std::int64_t>(rows) * t / nt);
        e = static_cast<int>(static_cast<std::int64_t>(rows) * (t + 1) / nt);
      };
      // this thread's sphere rows, which are its spheres too (sphere row r is sphere r)
      int sphere_b, sphere_e;
      const bool timed = shared && nt == threads;  // a smaller team (OMP_DYNAMIC): equal blocks
      if (timed) {
        sphere_b = work.row_split[t];
        sphere_e = work.row_split[t + 1];
      } else {
        block(spheres.rows(), sphere_b, sphere_e);
      }
      if (shared) {
        // a sphere row's partners follow it, so a sphere some earlier block's row adds to
        // is the one another thread adds to
        for (int j = sphere_b; j < sphere_e; ++j) work.gathered[j] = spheres.first_incoming_row[j] < sphere_b;
      }
      // clear: gravity on free spheres, zero elsewhere; members of the member rows. Only
      // the active spheres: the others take no force until the next build (neighbors.hpp)
#pragma omp for schedule(static)
      for (int k = 0; k < active_count; ++k) {
        const int i = active[k];
        st.force[i] = sc.mass[i] * sc.gravity;
        st.torque[i].setZero();
      }
#pragma omp for schedule(static)
      for (int r = 0; r < members.rows(); ++r) {
        st.force[members.row_particle[r]].setZero();
        st.torque[members.row_particle[r]].setZero();
      }
      Tally local = tallies[t];  // a thread-local copy: no false sharing in the loop
      const ContactView cv(sc, st, nb.wrap);
      auto rows = [&](const PairList& list, std::vector<Vec3>& history, const double* uniform, const Sinks& sinks,
                      RowRange range) {
        if (vector) {
          rows_vector(sc, cv, list, history.data(), uniform, advance, sinks, range, *work.chunks[t],
                      work.touching[t], local);
        } else {
          rows_scalar(sc, cv, list, history.data(), advance, sinks, range, local);
        }
      };
      // the coefficients a whole list shares, when its sides have one material each
      const auto uniform = [&](int row_material, int partner_material) -> const double* {
        const bool one = row_material >= 0 && partner_material >= 0;
        return one ? &cv.pairs[cv.coefficient_index(row_material, partner_material)].kn : nullptr;
      };
      // the same split of rows as over all of them, visiting only the rows with partners
      // (a bed mostly held has mostly empty rows)
      const std::vector<int>& busy = nb.busy_sphere_rows;
      const int busy_b = static_cast<int>(std::lower_bound(busy.begin(), busy.end(), sphere_b) - busy.begin());
      const int busy_e = static_cast<int>(std::lower_bound(busy.begin(), busy.end(), sphere_e) - busy.begin());
      const int soil = sc.uniform_sphere_material;
      const double rows_began = omp_get_wtime();
      rows(spheres, st.history.sphere_pairs, uniform(soil, soil), sphere_sinks, {busy.data(), busy_b, busy_e});
      if (timed) work.row_seconds[t] = omp_get_wtime() - rows_began;
      int member_b, member_e;
      block(members.rows(), member_b, member_e);
      rows(members, st.history.member_pairs, uniform(sc.uniform_member_material, soil), member_sinks,
           {nullptr, member_b, member_e});
      tallies[t] = std::move(local);
      if (shared) {
#pragma omp barrier
        // each sphere's force as one thread sums it: gravity, the shares of the sphere
        // rows it is the partner of (all before its own row: partners follow their row),
        // its own row, then the member rows'. A row sum no pair touched is +0, and adding
        // +0 changes no force (none is -0: every sum starts from m g or zero, and a sum
        // that cancels rounds to +0). Each thread gathers for its own spheres.
        const int* member_in = members.incoming_offsets.data();
        for (int k = sphere_b; k < sphere_e; ++k) {
          if (!work.gathered[k] && member_in[k] == member_in[k + 1]) continue;
          Vec3& f = force[k];
          Vec3& t_k = torque[k];
          if (work.gathered[k]) {
            gather_shares(spheres, work.sphere_shares, k, f, t_k);
            f += work.row_force[k];
            t_k += work.row_torque[k];
            work.row_force[k].setZero();
            work.row_torque[k].setZero();
          }
          gather_shares(members, work.member_shares, k, f, t_k);
        }
      }
    }
    if (shared) rebalance(work, threads);
    if (!sc.walls.empty()) walls(sc, st, advance, threads, tallies, work.wall_push);
    ContactSummary summary;
    summary.body_contacts.assign(sc.bodies.size(), 0);
    for (const Tally& tl : tallies) {
      summary.contacts += tl.contacts;
      for (size_t b = 0; b < sc.bodies.size(); ++b) summary.body_contacts[b] += tl.body_contacts[b];
      if (tl.worst_ratio > summary.worst_overlap_ratio) {
        summary.worst_overlap_ratio = tl.worst_ratio;
        summary.worst_i = tl.worst_i;
        summary.worst_j = tl.worst_j;
      }
    }
    return summary;
  }
};

using RunFn = ContactSummary (*)(const Scene&, State&, const NeighborSearch&, ForceWorkspace&, bool, int);

template <std::size_t Bits>
constexpr RunFn kernel_for() {
  return &Kernel<(Bits & 1) != 0, (Bits & 2) != 0, (Bits & 4) != 0, (Bits & 8) != 0>::run;
}

template <std::size_t... Bits>
constexpr std::array<RunFn, sizeof...(Bits)> make_table(std::index_sequence<Bits...>) {
  return {kernel_for<Bits>()...};
}

constexpr auto kKernels = make_table(std::make_index_sequence<16>{});

}  // namespace

ContactSummary compute_forces(const Scene& scene, State& state, const NeighborSearch& neighbors,
                              ForceWorkspace& work, bool advance_history, int threads) {
  const Effects& fx = scene.effects;
  const std::size_t bits = (fx.cohesion ? 1u : 0u) | (fx.rolling ? 2u : 0u) |
                           (fx.restitution_damping ? 4u : 0u) | (fx.any_periodic() ? 8u : 0u);
  return kKernels[bits](scene, state, neighbors, work, advance_history, threads);
}

}  // namespace dem
