#include "dem/energy_ledger.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "dem/contact_view.hpp"

namespace dem {

namespace {

// The account's numbers after `started`, in one fixed order (checkpoint files).
template <class Account, class Visit>
void each_number(Account& a, Visit&& visit) {
  for (auto* x : {&a.initial, &a.initial_gravitational, &a.wall_work, &a.body_work, &a.normal_damping,
                  &a.tangential_damping, &a.sliding, &a.rolling, &a.stiffness_change, &a.projection, &a.separation,
                  &a.unlisted, &a.removed, &a.last_normal_damping_power, &a.last_tangential_damping_power,
                  &a.last_rolling_power, &a.last_body_power})
    visit(*x);
}

Vec3 vec(const law::V3<double>& v) { return {v.x, v.y, v.z}; }

// What the evaluator's sub-models computed for one contact (law::NoProbe's calls).
struct ContactProbe {
  law::V3<double> n{}, v_t{}, s_before{}, s_advanced{}, s_after{}, t_roll{0, 0, 0};
  double lever_i = 0, lever_j = 0, d = 0, kn_p = 0, kt_p = 0, gamma_n = 0, gamma_t = 0, v_n = 0;
  bool sliding = false;

  DEM_KERNEL void geometry(const law::V3<double>& normal, double li, double lj) {
    n = normal;
    lever_i = li;
    lever_j = lj;
  }
  DEM_KERNEL void normal(double overlap, double kn, double kt, double gn, double gt, double vn,
                         const law::V3<double>& vt) {
    d = overlap;
    kn_p = kn;
    kt_p = kt;
    gamma_n = gn;
    gamma_t = gt;
    v_n = vn;
    v_t = vt;
  }
  DEM_KERNEL void tangential(const law::V3<double>& before, const law::V3<double>& advanced,
                             const law::V3<double>& after, bool slides) {
    s_before = before;
    s_advanced = advanced;
    s_after = after;
    sliding = slides;
  }
  DEM_KERNEL void rolling(const law::V3<double>& t) { t_roll = t; }
};

// eq. 5 (sjkr) between spheres of radii ri, rj at centre distance r < ri + rj: the force
// -kc A(r) n has the potential U(r) = -kc \int_r^{ri+rj} A, with A = -(pi/4) G'(r) and
// G(x) = x^3/3 - (a^2 + b^2) x - a^2 b^2 / x (a = ri + rj, b = ri - rj), so
// U = kc (pi/4) (G(a) - G(r)) < 0: the work it takes to pull the contact open.
double pair_cohesion_energy(double kc, double ri, double rj, double r) {
  const double a = ri + rj, b = ri - rj, a2 = a * a, b2 = b * b;
  const auto g = [&](double x) { return x * x * x / 3.0 - (a2 + b2) * x - a2 * b2 / x; };
  return kc * 0.25 * kPi * (g(a) - g(r));
}

// eq. 5 against a plane, A = pi (R^2 - h^2) at centre-to-wall distance h < R:
// U = -kc \int_h^R A = -kc pi ((2/3) R^3 - R^2 h + h^3 / 3).
double wall_cohesion_energy(double kc, double radius, double h) {
  return -kc * kPi * (2.0 / 3.0 * radius * radius * radius - radius * radius * h + h * h * h / 3.0);
}

// One touching contact: the energy it stores now, and what its history update did to the
// account, so that, with W = -(k_o s_o + k_n s_n).u / 2 the trapezoid work of the spring
// on the particles over the step (u = v_t dt),
//   k_n |s_n|^2 / 2 - k_o |s_o|^2 / 2 = -W + stiffness change - projection - sliding
// holds exactly (k = kt sqrt(R* d), o before the step, n after, s_a advanced, not yet capped):
//   stiffness change = (k_n - k_o) s_o.s_n / 2: eq. 3's spring stiffens or softens under a
//     held displacement (its normal force lacks the matching term), energy from nowhere;
//   projection = k_o (s_o.n)^2 / 2: turning the history into the new tangent plane;
//   sliding = (k_o s_o + k_n s_n).(s_a - s_n) / 2: eq. 4's cap, the slip s_a - s_n against
//     the mean spring force, Coulomb friction's work.
struct ContactEnergy {
  double normal, tangential, cohesive;
  double total() const { return normal + tangential + cohesive; }
};
ContactEnergy account_contact(const ContactProbe& p, double cohesive, double k_old, bool advance, EnergyAccount& a) {
  // eq. 1: F = kn sqrt(R*) d^{3/2} (= 4/3 E* sqrt(R*) d^{3/2}, Hertz) stores
  // U = 2/5 kn sqrt(R*) d^{5/2} = 2/5 (kn p) d^2 (= 8/15 E* sqrt(R*) d^{5/2})
  const double normal = 0.4 * p.kn_p * p.d * p.d;
  if (!advance)  // the set-up evaluation leaves the history as it is
    return {normal, 0.5 * p.kt_p * law::squared_norm(p.s_before), cohesive};
  const law::V3<double>& s_o = p.s_before;
  const law::V3<double>& s_n = p.s_after;
  a.stiffness_change += 0.5 * (p.kt_p - k_old) * law::dot(s_o, s_n);
  const double s_on = law::dot(s_o, p.n);
  a.projection += 0.5 * k_old * s_on * s_on;
  if (p.sliding) a.sliding += 0.5 * law::dot(s_o * k_old + s_n * p.kt_p, p.s_advanced - s_n);
  return {normal, 0.5 * p.kt_p * law::squared_norm(s_n), cohesive};
}

// Calls f(cohesion, rolling, restitution, periodic) with each as std::bool_constant.
template <class F>
void with_effects(const Effects& fx, F&& f) {
  const auto flag = [](bool on, auto&& next) { on ? next(std::true_type{}) : next(std::false_type{}); };
  flag(fx.cohesion, [&](auto c) {
    flag(fx.rolling, [&](auto r) {
      flag(fx.restitution_damping, [&](auto d) { flag(fx.any_periodic(), [&](auto p) { f(c, r, d, p); }); });
    });
  });
}

std::uint64_t pair_key(int i, int j) { return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j); }

}  // namespace

std::vector<double> EnergyAccount::values() const {
  std::vector<double> v{started ? 1.0 : 0.0};
  each_number(*this, [&v](double x) { v.push_back(x); });
  for (const Vec3& f : last_wall_force) v.insert(v.end(), {f.x(), f.y(), f.z()});
  return v;
}

EnergyAccount EnergyAccount::from_values(const std::vector<double>& v) {
  EnergyAccount a;
  std::size_t numbers = 1;
  each_number(a, [&numbers](double) { ++numbers; });
  if (v.size() < numbers || (v.size() - numbers) % 3 != 0)
    throw std::invalid_argument("an energy account has " + std::to_string(numbers) +
                                " numbers and 3 per wall, not " + std::to_string(v.size()));
  a.started = v[0] != 0.0;
  std::size_t k = 1;
  each_number(a, [&](double& x) { x = v[k++]; });
  for (; k < v.size(); k += 3) a.last_wall_force.emplace_back(v[k], v[k + 1], v[k + 2]);
  return a;
}

double EnergyReport::scale() const {
  const EnergyAccount& a = account;
  double s = std::max({std::abs(kinetic() + stored()), std::abs(a.initial - a.initial_gravitational),
                       std::abs(gravitational - a.initial_gravitational), std::abs(a.wall_work),
                       std::abs(a.body_work), dissipated()});
  for (double m : {a.stiffness_change, a.projection, a.separation, a.unlisted, a.removed}) s = std::max(s, std::abs(m));
  return s;
}

std::vector<std::pair<std::string, double>> EnergyReport::lines() const {
  const EnergyAccount& a = account;
  return {{"kinetic_translation", translational_kinetic},
          {"kinetic_rotation", rotational_kinetic},
          {"gravitational", gravitational},
          {"elastic_normal", normal_elastic},
          {"elastic_tangential", tangential_elastic},
          {"cohesive", cohesive},
          {"work_walls", a.wall_work},
          {"work_bodies", a.body_work},
          {"damping_normal", a.normal_damping},
          {"damping_tangential", a.tangential_damping},
          {"sliding", a.sliding},
          {"rolling", a.rolling},
          {"stiffness_change", a.stiffness_change},
          {"projection", a.projection},
          {"separation", a.separation},
          {"unlisted", a.unlisted},
          {"removed", a.removed},
          {"residual", residual()}};
}

// The lists were rebuilt: what each pair's last evaluation left follows it to its new
// place (pairs keyed by row particle and partner). A touching pair no longer listed
// (two held spheres) takes its stored energy out; one listed afresh while touching
// brings its energy in (pair_pass).
void EnergyLedger::carry_over(const Scene& scene, State& state, const NeighborSearch& nb) {
  if (wall_carried_.size() != scene.walls.size() * static_cast<std::size_t>(scene.sphere_count))
    wall_carried_.assign(scene.walls.size() * static_cast<std::size_t>(scene.sphere_count), Carried{});
  if (nb.builds == builds_seen_) return;
  const PairList* lists[2] = {&nb.sphere_pairs, &nb.member_pairs};
  for (int which = 0; which < 2; ++which) {
    const PairList& list = *lists[which];
    std::vector<std::uint64_t> keys(static_cast<std::size_t>(list.pair_count()));
    for (int r = 0; r < list.rows(); ++r)
      for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) keys[k] = pair_key(list.row_particle[r], list.partner[k]);
    std::vector<Carried> carried(keys.size(), Carried{});
    std::vector<std::uint64_t>& old_keys = keys_[which];
    std::vector<Carried>& old = carried_[which];
    if (builds_seen_ >= 0) {
      std::vector<int> order(old_keys.size());
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return old_keys[a] < old_keys[b]; });
      std::vector<char> found(old_keys.size(), 0);
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const auto at = std::lower_bound(order.begin(), order.end(), keys[k],
                                         [&](int o, std::uint64_t key) { return old_keys[o] < key; });
        if (at != order.end() && old_keys[*at] == keys[k]) {
          carried[k] = old[*at];
          found[*at] = 1;
        } else {
          carried[k].fresh = true;
        }
      }
      for (std::size_t o = 0; o < old_keys.size(); ++o)
        if (!found[o] && old[o].touching) state.energy.unlisted += old[o].stored;
    }
    old_keys = std::move(keys);
    old = std::move(carried);
  }
  builds_seen_ = nb.builds;
}

template <bool kCohesion, bool kRolling, bool kRestitution, bool kPeriodic>
void EnergyLedger::pair_pass(const Scene& sc, State& st, const NeighborSearch& nb, int which, bool advance) {
  const PairList& list = which == 0 ? nb.sphere_pairs : nb.member_pairs;
  const std::vector<Vec3>& history = which == 0 ? st.history.sphere_pairs : st.history.member_pairs;
  std::vector<Carried>& carried = carried_[which];
  EnergyAccount& a = st.energy;
  const ContactView cv(sc, st, nb.wrap);
  for (int r = 0; r < list.rows(); ++r) {
    const int i = list.row_particle[r];
    const law::Side<Lanes> si = cv.side(i);
    for (int k = list.offsets[r]; k < list.offsets[r + 1]; ++k) {
      const int j = list.partner[k];
      const law::V3<double> shift = kPeriodic ? lanes(cv.image_shift[list.image[k]]) : law::V3<double>{0, 0, 0};
      const law::Side<Lanes> sj = cv.side(j);
      const law::PairGeometry<Lanes> g = law::pair_geometry<Lanes, kPeriodic>(si, sj, shift);
      Carried& c = carried[k];
      if (!g.touching) {
        if (advance && c.touching) a.separation += 0.5 * c.stiffness * history[k].squaredNorm();
        c = {};
        continue;
      }
      const law::Coefficients<Lanes> coefficients = cv.coefficients(cv.material[i], cv.material[j]);
      ContactProbe p;
      law::evaluate_pair<Lanes, kCohesion, kRolling, kRestitution>(si, sj, g, coefficients, lanes(history[k]), cv.dt,
                                                                   advance, p);
      const double cohesive =
          kCohesion ? pair_cohesion_energy(coefficients.kc, si.radius, sj.radius, g.rsum - p.d) : 0.0;
      const ContactEnergy e = account_contact(p, cohesive, c.stiffness, advance, a);
      if (advance && c.fresh) a.unlisted -= e.total();  // listed again while touching
      stored_.normal += e.normal;
      stored_.tangential += e.tangential;
      stored_.cohesive += e.cohesive;
      c = {p.kt_p, e.total(), true, false};
      const Vec3 f_damping_t = p.sliding ? Vec3::Zero() : Vec3(-p.gamma_t * vec(p.v_t));
      dissipative_.push_back({which, i, j, vec(p.n), p.lever_i, p.lever_j, -p.gamma_n * p.v_n, f_damping_t,
                              vec(p.t_roll)});
    }
  }
}

template <bool kCohesion, bool kRolling, bool kRestitution>
void EnergyLedger::wall_pass(const Scene& sc, State& st, bool advance) {
  const int n = sc.sphere_count;
  EnergyAccount& a = st.energy;
  const ContactView cv(sc, st, PeriodicWrap{});
  for (std::size_t w = 0; w < sc.walls.size(); ++w) {
    const Scene::Wall& wall = sc.walls[w];
    const WallState& ws = st.walls[w];
    const law::V3<double> point = lanes(ws.point), normal = lanes(wall.normal), velocity = lanes(ws.velocity);
    const Vec3* history = st.history.walls.data() + w * n;
    Carried* carried = wall_carried_.data() + w * n;
    for (int i = 0; i < n; ++i) {
      Carried& c = carried[i];
      if (held(st.motion[i])) {  // walls leave held spheres alone, as forces.cpp does
        if (c.touching) a.unlisted += c.stored;
        c = {};
        continue;
      }
      const law::WallGeometry<Lanes> g = law::wall_geometry<Lanes>(cv.contact_side(i), point, normal);
      if (!g.touching) {
        if (advance && c.touching) a.separation += 0.5 * c.stiffness * history[i].squaredNorm();
        c = {};
        continue;
      }
      const law::Coefficients<Lanes> coefficients = cv.coefficients(sc.material[i], wall.material);
      ContactProbe p;
      const law::WallResult<Lanes> res = law::evaluate_wall<Lanes, kCohesion, kRolling, kRestitution>(
          cv.side(i), g, normal, velocity, coefficients, lanes(history[i]), cv.dt, advance, p);
      const double cohesive = kCohesion ? wall_cohesion_energy(coefficients.kc, sc.radius[i], g.h) : 0.0;
      const ContactEnergy e = account_contact(p, cohesive, c.stiffness, advance, a);
      stored_.normal += e.normal;
      stored_.tangential += e.tangential;
      stored_.cohesive += e.cohesive;
      c = {p.kt_p, e.total(), true, false};
      wall_force_[w] += vec(res.f);
      const Vec3 f_damping_t = p.sliding ? Vec3::Zero() : Vec3(-p.gamma_t * vec(p.v_t));
      dissipative_.push_back({2, i, static_cast<int>(w), vec(p.n), p.lever_i, 0.0, -p.gamma_n * p.v_n, f_damping_t,
                              vec(p.t_roll)});
    }
  }
}

void EnergyLedger::contacts(const Scene& sc, State& st, const NeighborSearch& nb, bool advance) {
  carry_over(sc, st, nb);
  dissipative_.clear();
  stored_ = {};
  wall_force_.assign(sc.walls.size(), Vec3::Zero());
  with_effects(sc.effects, [&](auto c, auto r, auto d, auto p) {
    pair_pass<decltype(c)::value, decltype(r)::value, decltype(d)::value, decltype(p)::value>(sc, st, nb, 0, advance);
    pair_pass<decltype(c)::value, decltype(r)::value, decltype(d)::value, decltype(p)::value>(sc, st, nb, 1, advance);
    if (!sc.walls.empty()) wall_pass<decltype(c)::value, decltype(r)::value, decltype(d)::value>(sc, st, advance);
  });
}

// The power of every contact's dissipative forces (as evaluated at x_{n+1}) at the
// velocities of now: f.v_rel for the dashpots' forces (their torques included, through
// the contact-point velocity v_t of eq. 3), t.(w_i - w_j) for eq. 6's torque; and of the
// bodies' external inputs. A member moves with its body: v = V + W x (x - X), w = W.
void EnergyLedger::powers(const Scene& sc, const State& st, double& normal, double& tangential, double& rolling,
                          double& body) const {
  normal = tangential = rolling = body = 0.0;
  const auto motion = [&](int kind, int p, Vec3& v, Vec3& w) {
    if (kind == 1) {
      const BodyState& b = st.bodies[sc.body[p]];
      v = b.velocity + b.spin.cross(st.position[p] - b.position);
      w = b.spin;
    } else {
      v = st.velocity[p];
      w = st.spin[p];
    }
  };
  for (const Dissipative& c : dissipative_) {
    Vec3 v_i, w_i, v_j = Vec3::Zero(), w_j = Vec3::Zero();
    motion(c.kind, c.i, v_i, w_i);
    if (c.kind == 2) {
      v_j = st.walls[c.j].velocity;
    } else {
      v_j = st.velocity[c.j];
      w_j = st.spin[c.j];
    }
    const Vec3 v_rel = v_i - v_j;
    const double v_n = v_rel.dot(c.n);
    const Vec3 v_t = v_rel - v_n * c.n - (c.lever_i * w_i + c.lever_j * w_j).cross(c.n);
    normal += c.f_damping_n * v_n;
    tangential += c.f_damping_t.dot(v_t);
    rolling += c.t_roll.dot(w_i - w_j);
  }
  for (const BodyState& b : st.bodies) body += b.external_force.dot(b.velocity) + b.external_torque.dot(b.spin);
}

void EnergyLedger::restart(const Scene& sc, State& st, const NeighborSearch& nb) {
  builds_seen_ = -1;  // the lists may be others (a checkpoint's)
  contacts(sc, st, nb, /*advance=*/false);
  EnergyAccount& a = st.energy;
  if (a.started) return;  // a checkpoint's account goes on
  const EnergyReport now = report(sc, st);
  a.started = true;
  a.initial = now.mechanical();
  a.initial_gravitational = now.gravitational;
  powers(sc, st, a.last_normal_damping_power, a.last_tangential_damping_power, a.last_rolling_power,
         a.last_body_power);
  a.last_wall_force = wall_force_;
}

void EnergyLedger::before_forces(const Scene& sc, State& st, const NeighborSearch& nb) {
  contacts(sc, st, nb, /*advance=*/true);
}

void EnergyLedger::after_step(const Scene& sc, State& st) {
  EnergyAccount& a = st.energy;
  double normal, tangential, rolling, body;
  powers(sc, st, normal, tangential, rolling, body);
  const double half_dt = 0.5 * sc.numerics.dt;
  // trapezoid rule over the step; a dissipative power is negative
  a.normal_damping -= half_dt * (a.last_normal_damping_power + normal);
  a.tangential_damping -= half_dt * (a.last_tangential_damping_power + tangential);
  a.rolling -= half_dt * (a.last_rolling_power + rolling);
  a.body_work += half_dt * (a.last_body_power + body);
  // a wall moved by dt v_w during the step, against the mean of its forces at both ends
  a.last_wall_force.resize(sc.walls.size(), Vec3::Zero());
  for (std::size_t w = 0; w < sc.walls.size(); ++w)
    a.wall_work += half_dt * (a.last_wall_force[w] + wall_force_[w]).dot(st.walls[w].velocity);
  a.last_normal_damping_power = normal;
  a.last_tangential_damping_power = tangential;
  a.last_rolling_power = rolling;
  a.last_body_power = body;
  a.last_wall_force = wall_force_;
}

void EnergyLedger::inputs_changed(const Scene& sc, State& st) {
  double normal, tangential, rolling;
  powers(sc, st, normal, tangential, rolling, st.energy.last_body_power);
}

double EnergyLedger::sphere_kinetic(const Scene& sc, const State& st, int i) {
  if (held(st.motion[i])) return 0.0;
  return 0.5 * sc.mass[i] * st.velocity[i].squaredNorm() + 0.5 / sc.inv_inertia[i] * st.spin[i].squaredNorm();
}

EnergyReport EnergyLedger::report(const Scene& sc, const State& st) const {
  EnergyReport r;
  r.time = st.time;
  r.step = st.step;
  for (int i = 0; i < sc.sphere_count; ++i) {
    r.gravitational -= sc.mass[i] * sc.gravity.dot(st.position[i]);
    if (held(st.motion[i])) continue;
    r.translational_kinetic += 0.5 * sc.mass[i] * st.velocity[i].squaredNorm();
    r.rotational_kinetic += 0.5 / sc.inv_inertia[i] * st.spin[i].squaredNorm();
  }
  for (std::size_t b = 0; b < sc.bodies.size(); ++b) {
    const Scene::Body& body = sc.bodies[b];
    const BodyState& bs = st.bodies[b];
    r.translational_kinetic += 0.5 * body.mass * bs.velocity.squaredNorm();
    r.rotational_kinetic += 0.5 * bs.spin.dot(bs.angular_momentum);
    if (body.gravity) r.gravitational -= body.mass * sc.gravity.dot(bs.position);
  }
  r.normal_elastic = stored_.normal;
  r.tangential_elastic = stored_.tangential;
  r.cohesive = stored_.cohesive;
  r.account = st.energy;
  return r;
}

}  // namespace dem
