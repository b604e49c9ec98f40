// The contact law, written once over "lanes" (no include guard, on purpose): this file is
// included inside a namespace that defines a lane type, once for the scalar reference
// (dem/contact_law.hpp: one contact per call, lane = double) and once per SIMD target
// (dem/contact_batch.cpp, Google Highway: several contacts per instruction). A lane type
// L gives L::V (a value per contact) and L::M (a yes/no per contact), the arithmetic
// operators on V, and sqrt, abs, min, neg, select, splat, any and the mask operations.
//
// Every lane performs exactly the operations of the scalar form, in the same order, and
// the engine is built without FMA contraction (-ffp-contract=off), so every target gives
// the same bits as the scalar reference: both are the same evaluator.
//
// PAPER.md §1 eqs. 1-6 and §1b (LIGGGHTS 3.8 `hertz/stiffness tangential history cohesion
// sjkr rolling_friction cdt`). Conventions: n points from j to i, d > 0 is the overlap,
// forces are on i. Branches become selects: a contact computes both sides of the Coulomb
// limit, and lanes of contacts apart are computed and then ignored (their values may be
// inf or NaN; only the selected ones are ever used).

// A 3-vector of lanes: x, y, z each hold one component of every lane's vector.
template <class V>
struct V3 {
  V x, y, z;
};
template <class V>
DEM_KERNEL V3<V> operator+(const V3<V>& a, const V3<V>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class V>
DEM_KERNEL V3<V> operator-(const V3<V>& a, const V3<V>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class V>
DEM_KERNEL V3<V> operator*(const V3<V>& a, const V& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class V>
DEM_KERNEL V3<V> operator*(const V& s, const V3<V>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class V>
DEM_KERNEL V3<V> operator/(const V3<V>& a, const V& s) { return {a.x / s, a.y / s, a.z / s}; }
// (x x + y y) + z z: the order Eigen's fixed-size dot uses (the scalar path of old)
template <class V>
DEM_KERNEL V dot(const V3<V>& a, const V3<V>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class V>
DEM_KERNEL V squared_norm(const V3<V>& a) { return a.x * a.x + a.y * a.y + a.z * a.z; }
template <class V>
DEM_KERNEL V3<V> cross(const V3<V>& a, const V3<V>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class L>
DEM_KERNEL V3<typename L::V> neg(const V3<typename L::V>& a) { return {L::neg(a.x), L::neg(a.y), L::neg(a.z)}; }
template <class L>
DEM_KERNEL V3<typename L::V> select(typename L::M m, const V3<typename L::V>& a, const V3<typename L::V>& b) {
  return {L::select(m, a.x, b.x), L::select(m, a.y, b.y), L::select(m, a.z, b.z)};
}
template <class L>
DEM_KERNEL V3<typename L::V> zero3() { return {L::splat(0.0), L::splat(0.0), L::splat(0.0)}; }

// What the energy ledger (dem/energy_ledger.cpp) reads of one evaluation besides its
// forces: the sub-models' intermediate values. The contact loops pass none, and these
// empty calls vanish from their code (the same instructions with or without them).
struct NoProbe {
  template <class... A>
  DEM_KERNEL void geometry(const A&...) {}
  template <class... A>
  DEM_KERNEL void normal(const A&...) {}
  template <class... A>
  DEM_KERNEL void tangential(const A&...) {}
  template <class... A>
  DEM_KERNEL void rolling(const A&...) {}
};

// eq. 1: scalar normal force along n, F_n = kn p d - gamma_n v_n (not clipped at zero).
template <class V>
DEM_KERNEL V hertz_normal(V kn_p, V gamma_n, V d, V v_n) { return kn_p * d - gamma_n * v_n; }

// eqs. 3-4: tangential spring on the accumulated displacement `shear`, kept in the
// tangent plane, with the Coulomb limit. When `advance` is set the history is advanced by
// v_t dt, projected, and truncated to the limit when sliding; the set-up evaluation
// before the first step leaves it alone (as LIGGGHTS does). Returns the tangential force on i.
template <class L, class Probe = NoProbe>
DEM_KERNEL V3<typename L::V> tangential_history(V3<typename L::V>& shear, const V3<typename L::V>& v_t,
                                                const V3<typename L::V>& n, typename L::V kt_p,
                                                typename L::V gamma_t, typename L::V mu_c,
                                                typename L::V f_normal, double dt, bool advance,
                                                Probe&& probe = Probe{}) {
  using V = typename L::V;
  V3<V> s = shear;
  if (advance) {
    s = s + v_t * L::splat(dt);
    s = s - n * dot(s, n);  // keep the history in the current tangent plane
  }
  const V3<V> s_advanced = s;
  const V3<V> f_spring = L::neg(kt_p) * s;
  const V f_limit = mu_c * L::abs(f_normal);
  const V f_spring_sq = squared_norm(f_spring);
  const auto sliding = f_spring_sq > f_limit * f_limit;
  V3<V> f_t = f_spring - gamma_t * v_t;
  if (L::any(sliding)) {  // (most contacts of a bed at rest stick: their lanes skip the divisions)
    // sliding: cap at mu_c |F_n|, no damping, and shrink the spring to match
    const V3<V> f_capped = f_spring * (f_limit / L::sqrt(f_spring_sq));
    f_t = select<L>(sliding, f_capped, f_t);
    s = select<L>(sliding, neg<L>(f_capped) / kt_p, s);
  }
  probe.tangential(shear, s_advanced, s, sliding);  // the history before, advanced, and after
  if (advance) shear = s;
  return f_t;
}

// eq. 5: area of the circle where two spheres of radii ri, rj at centre distance r
// intersect (the lens circle), A = -(pi/4)(r-ri-rj)(r+ri-rj)(r-ri+rj)(r+ri+rj)/r^2, with
// 1/r^2 from the reciprocal 1/r the contact has at hand.
template <class L>
DEM_KERNEL typename L::V sjkr_contact_area(typename L::V r, typename L::V inv_r, typename L::V ri,
                                           typename L::V rj) {
  const typename L::V rsum = ri + rj;
  return L::splat(-0.25 * kPi) * (r - rsum) * (r + ri - rj) * (r - ri + rj) * (r + rsum) * inv_r * inv_r;
}

// eq. 5 against a plane at centre-to-wall distance h: A = pi (R^2 - h^2).
template <class L>
DEM_KERNEL typename L::V sjkr_wall_contact_area(typename L::V radius, typename L::V h) {
  return L::splat(kPi) * (radius * radius - h * h);
}

// eq. 6 (cdt): rolling torque on i, T = -mu_r (kn p d) R* w_rel/|w_rel| with its component
// along n removed (no torsion). Elastic normal force only; none without relative rotation.
template <class L>
DEM_KERNEL V3<typename L::V> cdt_rolling_torque(const V3<typename L::V>& w_rel, const V3<typename L::V>& n,
                                                typename L::V mu_r, typename L::V f_elastic,
                                                typename L::V r_eff) {
  using V = typename L::V;
  const V w_mag = L::sqrt(squared_norm(w_rel));
  V3<V> torque = w_rel * (mu_r * f_elastic * r_eff / w_mag);
  torque = torque - n * dot(torque, n);
  return select<L>(w_mag <= L::splat(0.0), zero3<L>(), neg<L>(torque));
}

// ---------------------------------------------------------------------------------------
// The one evaluator: sphere-sphere and member-sphere contacts (ContactType::kSpheres) and
// a sphere against a plane wall (kWall) share everything from the geometry on (after
// LAMMPS GRANULAR's GranularModel::calculate_forces); they differ in the geometry, in
// the partner's spin and in how cohesion and the torques are assembled.

// A material pair's coefficients (dem::PairCoefficients), one per lane.
template <class L>
struct Coefficients {
  typename L::V kn, kt, damp_n, damp_t, mu_c, mu_r, kc;
};

// What a contact needs of one sphere (or member).
template <class L>
struct Side {
  V3<typename L::V> x, v, w;  // position, velocity, spin
  typename L::V radius, inv_mass, guard;  // inv_mass: 1/m in m* (State::contact_inv_mass)
};

// eqs. 1 and 3: gamma = c m* sqrt(R* d) (the paper's form), or c(e) sqrt(m* k sqrt(R* d))
// when the damping comes from a coefficient of restitution.
template <class L, bool kRestitution>
DEM_KERNEL void dashpots(const Coefficients<L>& c, typename L::V m_eff, typename L::V p, typename L::V kn_p,
                         typename L::V kt_p, typename L::V& gamma_n, typename L::V& gamma_t) {
  if constexpr (kRestitution) {
    gamma_n = c.damp_n * L::sqrt(m_eff * kn_p);
    gamma_t = c.damp_t * L::sqrt(m_eff * kt_p);
  } else {
    gamma_n = c.damp_n * m_eff * p;
    gamma_t = c.damp_t * m_eff * p;
  }
}

template <class L>
struct NormalTangential {
  typename L::V f_n, f_elastic;  // eq. 1 along n, and its elastic part (for eq. 6)
  V3<typename L::V> f_t;         // eqs. 3-4
};

// eqs. 1-4 once the geometry is known: overlap d along n, R*, m*, the relative velocity
// of the centres, and the spins' lever sum (R_i - d/2) w_i + (R_j - d/2) w_j (§1b).
template <class L, bool kRestitution, class Probe>
DEM_KERNEL NormalTangential<L> normal_and_tangential(const Coefficients<L>& c, typename L::V m_eff,
                                                     typename L::V r_eff, typename L::V d,
                                                     const V3<typename L::V>& n, const V3<typename L::V>& v_rel,
                                                     const V3<typename L::V>& lever_spin,
                                                     V3<typename L::V>& shear, double dt, bool advance,
                                                     Probe&& probe) {
  using V = typename L::V;
  const V p = L::sqrt(r_eff * d);
  const V kn_p = c.kn * p, kt_p = c.kt * p;
  V gamma_n, gamma_t;
  dashpots<L, kRestitution>(c, m_eff, p, kn_p, kt_p, gamma_n, gamma_t);
  const V v_n = dot(v_rel, n);
  NormalTangential<L> out;
  out.f_elastic = kn_p * d;
  out.f_n = hertz_normal(kn_p, gamma_n, d, v_n);
  const V3<V> v_t = v_rel - v_n * n - cross(lever_spin, n);
  probe.normal(d, kn_p, kt_p, gamma_n, gamma_t, v_n, v_t);
  out.f_t = tangential_history<L>(shear, v_t, n, kt_p, gamma_t, c.mu_c, out.f_n, dt, advance, probe);
  return out;
}

// A sphere-sphere or member-sphere contact: i the row particle, j the partner sphere.
template <class L>
struct PairResult {
  typename L::M touching;  // false: apart (or both infinitely heavy); nothing else is meant
  V3<typename L::V> f;     // on i; j takes -f
  V3<typename L::V> t_i, t_j;
  typename L::V overlap_ratio;  // d / the smaller guard radius
  V3<typename L::V> shear;      // the history after this evaluation (zero when apart)
};

// Whether a listed pair touches: the first step of a pair contact, apart so that one
// contact at a time stops here for pairs apart (most listed pairs at rest).
template <class L>
struct PairGeometry {
  V3<typename L::V> dx;  // x_i - x_j, shortest image
  typename L::V rsum, inv_mass_sum;
  typename L::M touching;
};

// `shift` is the partner's periodic image shift (PeriodicWrap::image_shift), used when kPeriodic.
template <class L, bool kPeriodic>
DEM_KERNEL PairGeometry<L> pair_geometry(const Side<L>& i, const Side<L>& j, const V3<typename L::V>& shift) {
  PairGeometry<L> g;
  g.dx = i.x - j.x;
  if constexpr (kPeriodic) g.dx = g.dx + shift;
  g.rsum = i.radius + j.radius;
  g.inv_mass_sum = i.inv_mass + j.inv_mass;
  // Two infinitely heavy spheres (1/mi + 1/mj = 0) exert nothing on each other. The lists
  // never pair two frozen spheres at a build, but a sphere retired since (World::retire)
  // stays listed against the frozen or retired spheres it touches until the next one, and
  // m* = inf, R* = 0 * inf would make its force NaN.
  g.touching = L::not_(L::or_(squared_norm(g.dx) >= g.rsum * g.rsum, g.inv_mass_sum == L::splat(0.0)));
  return g;
}

// R* = ri rj / rsum and m* = 1 / (1/mi + 1/mj) of a pair, from a single division
template <class L>
struct Effective {
  typename L::V radius, mass;
};

template <class L>
DEM_KERNEL Effective<L> effective_radius_and_mass(const typename L::V& ri, const typename L::V& rj,
                                                  const PairGeometry<L>& g) {
  using V = typename L::V;
  const V inv_both = L::splat(1.0) / (g.rsum * g.inv_mass_sum);
  return {ri * rj * g.inv_mass_sum * inv_both, g.rsum * inv_both};
}

template <class L, bool kCohesion, bool kRolling, bool kRestitution, class Probe = NoProbe>
DEM_KERNEL PairResult<L> evaluate_pair(const Side<L>& i, const Side<L>& j, const PairGeometry<L>& g,
                                       const Coefficients<L>& c, const V3<typename L::V>& shear_before,
                                       double dt, bool advance, Probe&& probe = Probe{}) {
  using V = typename L::V;
  PairResult<L> out;
  out.touching = g.touching;
  const V3<V>& dx = g.dx;
  const V rsum = g.rsum;
  const V r = L::sqrt(squared_norm(dx));
  const V inv_r = L::splat(1.0) / r;
  const V3<V> n = dx * inv_r;
  const V d = rsum - r;
  const Effective<L> eff = effective_radius_and_mass<L>(i.radius, j.radius, g);
  const V r_eff = eff.radius, m_eff = eff.mass;
  const V lever_i = i.radius - L::splat(0.5) * d, lever_j = j.radius - L::splat(0.5) * d;
  probe.geometry(n, lever_i, lever_j);
  V3<V> shear = shear_before;
  const NormalTangential<L> nt = normal_and_tangential<L, kRestitution>(
      c, m_eff, r_eff, d, n, i.v - j.v, lever_i * i.w + lever_j * j.w, shear, dt, advance, probe);
  out.f = nt.f_n * n + nt.f_t;
  if constexpr (kCohesion) out.f = out.f - (c.kc * sjkr_contact_area<L>(r, inv_r, i.radius, j.radius)) * n;
  const V3<V> n_x_ft = cross(n, nt.f_t);
  out.t_i = L::neg(lever_i) * n_x_ft;
  out.t_j = L::neg(lever_j) * n_x_ft;
  if constexpr (kRolling) {
    const V3<V> t_roll = cdt_rolling_torque<L>(i.w - j.w, n, c.mu_r, nt.f_elastic, r_eff);
    probe.rolling(t_roll);
    out.t_i = out.t_i + t_roll;
    out.t_j = out.t_j - t_roll;
  }
  out.overlap_ratio = d / L::min(i.guard, j.guard);
  out.shear = select<L>(out.touching, shear, zero3<L>());  // the history is dropped when they separate
  return out;
}

// A sphere against a plane wall through `point` with unit normal `normal` (R* = R, m* = m):
// first whether it touches (centre-to-wall distance h, overlap d).
template <class L>
struct WallGeometry {
  typename L::V h, d;
  typename L::M touching;
};

template <class L>
DEM_KERNEL WallGeometry<L> wall_geometry(const Side<L>& i, const V3<typename L::V>& point,
                                         const V3<typename L::V>& normal) {
  WallGeometry<L> g;
  g.h = dot(i.x - point, normal);
  g.d = i.radius - g.h;
  g.touching = L::not_(g.d <= L::splat(0.0));
  return g;
}

template <class L>
struct WallResult {
  typename L::M touching;
  typename L::V f_n;      // the normal force, cohesion included (what the wall is pushed with)
  V3<typename L::V> f;    // on the sphere
  V3<typename L::V> t_lever, t_roll;  // on the sphere, added in this order
  typename L::V overlap_ratio;
  V3<typename L::V> shear;
};

template <class L, bool kCohesion, bool kRolling, bool kRestitution, class Probe = NoProbe>
DEM_KERNEL WallResult<L> evaluate_wall(const Side<L>& i, const WallGeometry<L>& g, const V3<typename L::V>& normal,
                                       const V3<typename L::V>& wall_velocity, const Coefficients<L>& c,
                                       const V3<typename L::V>& shear_before, double dt, bool advance,
                                       Probe&& probe = Probe{}) {
  using V = typename L::V;
  WallResult<L> out;
  const V h = g.h, d = g.d;
  out.touching = g.touching;
  const V m_eff = L::splat(1.0) / i.inv_mass;
  const V lever = i.radius - L::splat(0.5) * d;
  probe.geometry(normal, lever, L::splat(0.0));
  V3<V> shear = shear_before;
  const NormalTangential<L> nt = normal_and_tangential<L, kRestitution>(c, m_eff, i.radius, d, normal,
                                                                         i.v - wall_velocity, lever * i.w, shear,
                                                                         dt, advance, probe);
  out.f_n = nt.f_n;
  if constexpr (kCohesion) out.f_n = out.f_n - c.kc * sjkr_wall_contact_area<L>(i.radius, h);
  out.f = out.f_n * normal + nt.f_t;
  out.t_lever = L::neg(lever) * cross(normal, nt.f_t);
  if constexpr (kRolling) {
    out.t_roll = cdt_rolling_torque<L>(i.w, normal, c.mu_r, nt.f_elastic, i.radius);
    probe.rolling(out.t_roll);
  }
  out.overlap_ratio = d / i.radius;
  out.shear = select<L>(out.touching, shear, zero3<L>());
  return out;
}
