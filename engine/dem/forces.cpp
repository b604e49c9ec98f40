#include "dem/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "dem/contact_law.hpp"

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

// Raw pointers into the scene and state for the contact loop: the compiler can
// keep them in registers (through std::vector it reloads them after every store).
struct ContactView {
  const Vec3* __restrict position;
  const Vec3* __restrict velocity;
  const Vec3* __restrict spin;
  const double* __restrict radius;
  const double* __restrict guard_radius;
  const int* __restrict material;
  const double* __restrict contact_inv_mass;
  const PairCoefficients* __restrict pairs;
  const Vec3* __restrict image_shift;
  int material_count;
  double dt;

  ContactView(const Scene& sc, const State& st, const PeriodicWrap& w)
      : position(st.position.data()), velocity(st.velocity.data()), spin(st.spin.data()),
        radius(sc.radius.data()), guard_radius(sc.guard_radius.data()), material(sc.material.data()),
        contact_inv_mass(st.contact_inv_mass.data()), pairs(sc.pairs.data()),
        image_shift(w.image_shift.data()), material_count(sc.material_count), dt(sc.numerics.dt) {}
};

template <bool kCohesion, bool kRolling, bool kRestitution, bool kPeriodic>
struct Kernel {
  struct Dashpots {
    double normal, tangential;
  };
  // eqs. 1 and 3: gamma = c m* sqrt(R* d) (the paper's form), or c(e) sqrt(m* k sqrt(R* d))
  // when the damping comes from a coefficient of restitution
  DEM_KERNEL static Dashpots dashpots(const PairCoefficients& c, double m_eff, double p, double kn_p,
                                      double kt_p) {
    if constexpr (kRestitution) {
      return {c.damp_n * std::sqrt(m_eff * kn_p), c.damp_t * std::sqrt(m_eff * kt_p)};
    } else {
      return {c.damp_n * m_eff * p, c.damp_t * m_eff * p};
    }
  }

  // Contact between particle i and sphere j (eqs. 1-6). Returns false when apart
  // (and drops the history). f_i is the force on i; j gets -f_i.
  DEM_KERNEL static bool pair(const ContactView& cv, int i, int j, std::uint8_t image,
                              Vec3& shear, bool advance, Vec3& f_i, Vec3& t_i, Vec3& t_j,
                              double& overlap_ratio) {
    Vec3 dx = cv.position[i] - cv.position[j];
    if constexpr (kPeriodic) dx += cv.image_shift[image];
    const double ri = cv.radius[i], rj = cv.radius[j];
    const double rsum = ri + rj;
    const double r2 = dx.squaredNorm();
    if (r2 >= rsum * rsum) {
      shear.setZero();  // the history is dropped when the spheres separate
      return false;
    }
    // Two infinitely heavy spheres (1/mi + 1/mj = 0) exert nothing on each other. The
    // lists never pair two frozen spheres at a build, but a sphere retired since (World::
    // retire) stays listed against the frozen or retired spheres it touches until the
    // next one, and m* = inf, R* = 0 * inf would make its force NaN.
    const double inv_mass_sum = cv.contact_inv_mass[i] + cv.contact_inv_mass[j];
    if (inv_mass_sum == 0.0) {
      shear.setZero();
      return false;
    }
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const Vec3 n = dx * inv_r;
    const double d = rsum - r;
    // R* = ri rj / rsum and m* = 1 / (1/mi + 1/mj) from a single division
    const double inv_both = 1.0 / (rsum * inv_mass_sum);
    const double r_eff = ri * rj * inv_mass_sum * inv_both;
    const double m_eff = rsum * inv_both;
    const double p = std::sqrt(r_eff * d);
    const PairCoefficients& c = cv.pairs[cv.material[i] * cv.material_count + cv.material[j]];
    const double kn_p = c.kn * p, kt_p = c.kt * p;
    const auto [gamma_n, gamma_t] = dashpots(c, m_eff, p, kn_p, kt_p);
    const Vec3 v_rel = cv.velocity[i] - cv.velocity[j];
    const double v_n = v_rel.dot(n);
    const double f_elastic = kn_p * d;
    const double f_n = law::hertz_normal(kn_p, gamma_n, d, v_n);
    // contact-point velocity uses the lever R - d/2 for each sphere (§1b)
    const double lever_i = ri - 0.5 * d, lever_j = rj - 0.5 * d;
    const Vec3 v_t = v_rel - v_n * n - (lever_i * cv.spin[i] + lever_j * cv.spin[j]).cross(n);
    const Vec3 f_t =
        law::tangential_history(shear, v_t, n, kt_p, gamma_t, c.mu_c, f_n, cv.dt, advance);
    f_i = f_n * n + f_t;
    if constexpr (kCohesion) {
      // eq. 5 lens area, with 1/r^2 from the reciprocal already at hand
      const double area = -0.25 * kPi * (r - rsum) * (r + ri - rj) * (r - ri + rj) * (r + rsum) *
                          inv_r * inv_r;
      f_i -= (c.kc * area) * n;
    }
    const Vec3 n_x_ft = n.cross(f_t);
    t_i = -lever_i * n_x_ft;
    t_j = -lever_j * n_x_ft;
    if constexpr (kRolling) {
      const Vec3 t_roll =
          law::cdt_rolling_torque(cv.spin[i] - cv.spin[j], n, c.mu_r, f_elastic, r_eff);
      t_i += t_roll;
      t_j -= t_roll;
    }
    overlap_ratio = d / std::min(cv.guard_radius[i], cv.guard_radius[j]);
    return true;
  }

  // Rows of a pair list: the row particle takes its force directly (one row, one
  // thread), partners accumulate into the thread's own buffer. `visit` lists the rows
  // to evaluate (null: rows begin..end); positions begin..end index into it.
  static void rows(const Scene& sc, const ContactView& cv, const PairList& list, std::vector<Vec3>& history, bool advance,
                   Vec3* buf_f, Vec3* buf_t, Vec3* row_f, Vec3* row_t, const int* visit, int begin,
                   int end, Tally& tally) {
    const int* __restrict partner = list.partner.data();
    const int* __restrict offsets = list.offsets.data();
    const std::uint8_t* __restrict image = list.image.data();
    Vec3* __restrict shear = history.data();
    for (int v = begin; v < end; ++v) {
      const int r = visit ? visit[v] : v;
      const int i = list.row_particle[r];
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      const int touching_before = tally.contacts;
      for (int k = offsets[r]; k < offsets[r + 1]; ++k) {
        const int j = partner[k];
        Vec3 f, t_i, t_j;
        double ratio;
        if (!pair(cv, i, j, image[k], shear[k], advance, f, t_i, t_j, ratio)) continue;
        fi += f;
        ti += t_i;
        buf_f[j] -= f;
        buf_t[j] += t_j;
        tally.note(ratio, i, j);
      }
      row_f[i] += fi;
      row_t[i] += ti;
      if (sc.body[i] >= 0) tally.body_contacts[sc.body[i]] += tally.contacts - touching_before;
    }
  }

  // Plane walls against every free sphere (eqs. 1-6 with R* = R, m* = m).
  static void walls(const Scene& sc, State& st, std::vector<Vec3>& wall_shear, bool advance,
                    int threads, std::vector<Tally>& tallies) {
    const int n = sc.sphere_count;
    for (size_t w = 0; w < sc.walls.size(); ++w) {
      const Scene::Wall& wall = sc.walls[w];
      WallState& ws = st.walls[w];
      std::vector<double> push(threads, 0.0);
#pragma omp parallel num_threads(threads)
      {
        const int t = omp_get_thread_num();
        double pushed = 0.0;
        Tally local;  // thread-local: no false sharing in the loop
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i) {
          if (held(st.motion[i])) continue;
          Vec3& shear = wall_shear[w * n + i];
          const double h = (st.position[i] - ws.point).dot(wall.normal);
          const double radius = sc.radius[i];
          const double d = radius - h;
          if (d <= 0.0) {
            shear.setZero();
            continue;
          }
          const Vec3& nrm = wall.normal;
          const double p = std::sqrt(radius * d);
          const PairCoefficients& c = sc.pairs[sc.material[i] * sc.material_count + wall.material];
          const double m_eff = 1.0 / st.contact_inv_mass[i];
          const double kn_p = c.kn * p, kt_p = c.kt * p;
          const auto [gamma_n, gamma_t] = dashpots(c, m_eff, p, kn_p, kt_p);
          const Vec3 v_rel = st.velocity[i] - ws.velocity;
          const double v_n = v_rel.dot(nrm);
          const double f_elastic = kn_p * d;
          double f_n = law::hertz_normal(kn_p, gamma_n, d, v_n);
          const double lever = radius - 0.5 * d;
          const Vec3 v_t = v_rel - v_n * nrm - (lever * st.spin[i]).cross(nrm);
          const Vec3 f_t = law::tangential_history(shear, v_t, nrm, kt_p, gamma_t, c.mu_c, f_n,
                                                   sc.numerics.dt, advance);
          if constexpr (kCohesion) f_n -= c.kc * law::sjkr_wall_contact_area(radius, h);
          st.force[i] += f_n * nrm + f_t;
          st.torque[i] -= lever * nrm.cross(f_t);
          if constexpr (kRolling)
            st.torque[i] += law::cdt_rolling_torque(st.spin[i], nrm, c.mu_r, f_elastic, radius);
          pushed += f_n;
          local.note(d / radius, i, -1 - static_cast<int>(w));
        }
        push[t] = pushed;
        tallies[t].merge(local);
      }
      ws.normal_force = 0.0;
      for (double f : push) ws.normal_force += f;
    }
  }

  static ContactSummary run(const Scene& sc, State& st, const NeighborSearch& nb, ForceWorkspace& work,
                            bool advance, int threads) {
    const int n = sc.sphere_count;
    std::vector<Tally> tallies(threads);
    for (Tally& tl : tallies) tl.body_contacts.assign(sc.bodies.size(), 0);
    if (static_cast<int>(work.thread_force.size()) < threads - 1) {
      work.thread_force.resize(threads - 1);
      work.thread_torque.resize(threads - 1);
    }
    const PairList& spheres = nb.sphere_pairs;
    const PairList& members = nb.member_pairs;
    const int* active = nb.active_spheres.data();
    const int active_count = static_cast<int>(nb.active_spheres.size());
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const int nt = omp_get_num_threads();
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
      Vec3* buf_f = st.force.data();
      Vec3* buf_t = st.torque.data();
      if (t > 0) {
        // zero at first, and the fold below zeroes what it takes
        auto& bf = work.thread_force[t - 1];
        auto& bt = work.thread_torque[t - 1];
        if (static_cast<int>(bf.size()) != n) {
          bf.assign(n, Vec3::Zero());
          bt.assign(n, Vec3::Zero());
        }
        buf_f = bf.data();
        buf_t = bt.data();
      }
#pragma omp barrier
      // contiguous blocks of rows per thread: same split for the same thread count
      auto block = [&](int rows, int& b, int& e) {
        b = static_cast<int>(static_cast<std::int64_t>(rows) * t / nt);
        e = static_cast<int>(static_cast<std::int64_t>(rows) * (t + 1) / nt);
      };
      int b, e;
      Tally local = tallies[t];  // a thread-local copy: no false sharing in the loop
      const ContactView cv(sc, st, nb.wrap);
      block(spheres.rows(), b, e);
      // the same split of rows as over all of them, visiting only the rows with partners
      // (a bed mostly held has mostly empty rows)
      const std::vector<int>& busy = nb.busy_sphere_rows;
      const int busy_b = static_cast<int>(std::lower_bound(busy.begin(), busy.end(), b) - busy.begin());
      const int busy_e = static_cast<int>(std::lower_bound(busy.begin(), busy.end(), e) - busy.begin());
      rows(sc, cv, spheres, st.history.sphere_pairs, advance, buf_f, buf_t, buf_f, buf_t, busy.data(), busy_b, busy_e,
           local);
      block(members.rows(), b, e);
      rows(sc, cv, members, st.history.member_pairs, advance, buf_f, buf_t, st.force.data(), st.torque.data(), nullptr,
           b, e, local);
      tallies[t] = std::move(local);
#pragma omp barrier
      // fold the other threads' buffers into the state, in thread order (partners of
      // listed pairs are all active spheres)
      if (nt > 1) {
#pragma omp for schedule(static)
        for (int a = 0; a < active_count; ++a) {
          const int i = active[a];
          for (int k = 0; k < nt - 1; ++k) {
            st.force[i] += work.thread_force[k][i];
            st.torque[i] += work.thread_torque[k][i];
            work.thread_force[k][i].setZero();
            work.thread_torque[k][i].setZero();
          }
        }
      }
    }
    if (!sc.walls.empty()) walls(sc, st, st.history.walls, advance, threads, tallies);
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
