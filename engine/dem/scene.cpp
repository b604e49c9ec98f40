#include "dem/scene.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace dem {

int SceneDesc::add_material(const Material& m) {
  const int old_n = static_cast<int>(materials.size());
  const int n = old_n + 1;
  std::vector<ContactLaw> grown(n * n);
  for (int a = 0; a < old_n; ++a)
    for (int b = 0; b < old_n; ++b) grown[a * n + b] = pair_laws[a * old_n + b];
  // a new material's laws start from its own stiffness; callers usually override
  for (int other = 0; other < n; ++other) {
    ContactLaw law;
    law.kn = normal_stiffness(m);
    law.kt = tangential_stiffness(m);
    grown[old_n * n + other] = law;
    grown[other * n + old_n] = law;
  }
  pair_laws = std::move(grown);
  materials.push_back(m);
  return old_n;
}

void SceneDesc::set_pair_law(int a, int b, const ContactLaw& law) {
  const int n = static_cast<int>(materials.size());
  pair_laws[a * n + b] = law;
  pair_laws[b * n + a] = law;
}

const ContactLaw& SceneDesc::pair_law(int a, int b) const {
  return pair_laws[a * static_cast<int>(materials.size()) + b];
}

std::string Effects::describe() const {
  std::string s = "hertz tangential_history";
  if (cohesion) s += " cohesion_sjkr";
  if (rolling) s += " rolling_cdt";
  s += restitution_damping ? " damping_restitution" : " damping_stiffness";
  if (any_periodic()) {
    s += " periodic_";
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) s += "xyz"[a];
  }
  if (bodies) s += " bodies";
  if (frozen) s += " frozen";
  if (walls) s += " walls";
  if (gravity) s += " gravity";
  if (sleeping) s += " sleeping";  // last, and only when on: earlier runs' records stay as they were
  return s;
}

namespace {

// The defaults of Numerics::sleeping (their reasons are in scene_desc.hpp).
void resolve_sleeping(Scene& sc) {
  Sleeping& s = sc.numerics.sleeping;
  sc.effects.sleeping = s.enabled;
  if (!s.enabled) return;
  const double d = 2.0 * sc.max_free_radius, g = sc.gravity.norm();
  if ((s.still_speed <= 0 || s.still_time <= 0) && !(g > 0 && d > 0))
    throw SceneError("sleeping without gravity or free spheres needs still_speed and still_time");
  if (s.still_speed <= 0) s.still_speed = 0.01 * std::sqrt(g * d);
  if (s.still_time <= 0) s.still_time = 2.0 * std::sqrt(2.0 * d / g);
  if (s.wake_distance <= 0) s.wake_distance = 4.0 * d;
  if (s.wake_speed <= 0) s.wake_speed = 5.0 * s.still_speed;
  if (s.check_interval <= 0) s.check_interval = sc.max_free_radius / 1.0;
  if (s.wake_region == WakeRegion::kLoadBulb) {
    if (s.bulb_stress_fraction == 0) s.bulb_stress_fraction = 0.1;
    if (!(s.bulb_stress_fraction > 0 && s.bulb_stress_fraction < 1))
      throw SceneError("sleeping: bulb_stress_fraction " + std::to_string(s.bulb_stress_fraction) +
                       " is not a fraction of the contact pressure in (0, 1)");
  }
}

std::string fmt_vec(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

void validate(const SceneDesc& d) {
  const int nmat = static_cast<int>(d.materials.size());
  if (nmat == 0) throw SceneError("scene has no materials");
  if (static_cast<int>(d.pair_laws.size()) != nmat * nmat)
    throw SceneError("pair law table has " + std::to_string(d.pair_laws.size()) +
                     " entries, expected " + std::to_string(nmat * nmat));
  for (int m = 0; m < nmat; ++m) {
    const Material& mat = d.materials[m];
    if (!(mat.density > 0 && mat.shear_modulus > 0 && mat.poisson_ratio > -1 &&
          mat.poisson_ratio < 0.5))
      throw SceneError("material " + std::to_string(m) + " '" + mat.name +
                       "' has a non-physical density, shear modulus or Poisson ratio");
  }
  for (const ContactLaw& law : d.pair_laws) {
    if (!(law.kn > 0 && law.kt > 0 && law.cn >= 0 && law.ct >= 0 && law.mu_c >= 0 &&
          law.mu_r >= 0 && law.kc >= 0))
      throw SceneError("a contact law has a negative or zero stiffness, or a negative coefficient");
  }
  if (!(d.numerics.dt > 0)) throw SceneError("time step must be positive");
  for (int a = 0; a < 3; ++a)
    if (!(d.domain.hi[a] > d.domain.lo[a]))
      throw SceneError("domain is empty along axis " + std::string(1, "xyz"[a]));
  auto check_material = [&](int m, const std::string& what) {
    if (m < 0 || m >= nmat)
      throw SceneError(what + " has material " + std::to_string(m) + ", but the scene has " +
                       std::to_string(nmat));
  };
  for (size_t i = 0; i < d.spheres.size(); ++i) {
    const SphereDesc& s = d.spheres[i];
    const std::string what = "sphere " + std::to_string(i);
    if (!(s.radius > 0)) throw SceneError(what + " has radius " + std::to_string(s.radius));
    check_material(s.material, what);
    for (int a = 0; a < 3; ++a)
      if (!d.periodic[a] && (s.position[a] < d.domain.lo[a] || s.position[a] > d.domain.hi[a]))
        throw SceneError(what + " at " + fmt_vec(s.position) + " lies outside the domain " +
                         fmt_vec(d.domain.lo) + " - " + fmt_vec(d.domain.hi));
  }
  for (size_t b = 0; b < d.bodies.size(); ++b) {
    const BodyDesc& body = d.bodies[b];
    const std::string what = "body " + std::to_string(b) + " '" + body.name + "'";
    if (body.member_positions.empty()) throw SceneError(what + " has no member spheres");
    if (body.member_positions.size() != body.member_radii.size())
      throw SceneError(what + " has " + std::to_string(body.member_positions.size()) +
                       " member positions but " + std::to_string(body.member_radii.size()) +
                       " radii");
    if (!(body.mass > 0)) throw SceneError(what + " has mass " + std::to_string(body.mass));
    check_material(body.material, what);
    Eigen::SelfAdjointEigenSolver<Mat3> eig(body.inertia);
    if (eig.eigenvalues().minCoeff() <= 0)
      throw SceneError(what + " has an inertia tensor that is not positive definite");
  }
  for (size_t w = 0; w < d.walls.size(); ++w) {
    check_material(d.walls[w].material, "wall " + std::to_string(w));
    if (d.walls[w].normal.norm() == 0) throw SceneError("wall " + std::to_string(w) + " has a zero normal");
    if (d.walls[w].servo && !(d.walls[w].servo->area > 0 && d.walls[w].servo->target_pressure > 0))
      throw SceneError("wall " + std::to_string(w) + " servo needs a positive area and pressure");
  }
}

// Order spheres by grid cell (z, then y, then x) so neighbours sit close in memory.
std::vector<int> spatial_order(const SceneDesc& d, double cell) {
  const int n = static_cast<int>(d.spheres.size());
  std::vector<std::int64_t> key(n);
  const Vec3 size = d.domain.size();
  const std::int64_t nx = std::max<std::int64_t>(1, static_cast<std::int64_t>(size.x() / cell));
  const std::int64_t ny = std::max<std::int64_t>(1, static_cast<std::int64_t>(size.y() / cell));
  for (int i = 0; i < n; ++i) {
    const Vec3 rel = (d.spheres[i].position - d.domain.lo) / cell;
    const auto cx = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(rel.x())), 0, nx - 1);
    const auto cy = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(rel.y())), 0, ny - 1);
    const auto cz = static_cast<std::int64_t>(std::floor(rel.z()));
    key[i] = (cz * ny + cy) * nx + cx;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

}  // namespace

namespace {

// Spheres, in cache-friendly order; returns the Rayleigh time of the smallest free one
// and who it is (for the time-step guard's message).
std::pair<double, std::string> compile_spheres(const SceneDesc& d, int particles, Scene& sc, State& st) {
  double max_sphere_r = 0.0;
  for (const SphereDesc& s : d.spheres) max_sphere_r = std::max(max_sphere_r, s.radius);
  const std::vector<int> order = spatial_order(d, std::max(2.0 * max_sphere_r, 1e-12));
  const int n_spheres = static_cast<int>(d.spheres.size());
  sc.sphere_count = n_spheres;
  sc.radius.resize(particles);
  sc.mass.assign(particles, 0.0);
  sc.inv_mass.assign(particles, 0.0);
  sc.inv_inertia.assign(particles, 0.0);
  sc.material.resize(particles);
  sc.guard_radius.assign(particles, std::numeric_limits<double>::infinity());
  sc.body.assign(particles, -1);
  sc.source_index.resize(particles);
  st.position.resize(particles);
  st.velocity.assign(particles, Vec3::Zero());
  st.spin.assign(particles, Vec3::Zero());
  st.force.assign(particles, Vec3::Zero());
  st.torque.assign(particles, Vec3::Zero());
  st.motion.assign(particles, Motion::kFree);
  st.contact_inv_mass.resize(particles);

  double min_rayleigh = std::numeric_limits<double>::infinity();
  std::string rayleigh_owner;
  for (int i = 0; i < n_spheres; ++i) {
    const SphereDesc& s = d.spheres[order[i]];
    const Material& mat = d.materials[s.material];
    const double mass = mat.density * 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
    sc.radius[i] = s.radius;
    sc.guard_radius[i] = s.radius;
    sc.material[i] = s.material;
    sc.source_index[i] = order[i];
    st.position[i] = s.position;
    if (s.frozen) {
      st.motion[i] = Motion::kFrozen;
      st.contact_inv_mass[i] = 0.0;  // infinitely heavy: m* is the partner's mass
      sc.effects.frozen = true;
      continue;
    }
    sc.mass[i] = mass;
    sc.inv_mass[i] = 1.0 / mass;
    sc.inv_inertia[i] = 1.0 / (0.4 * mass * s.radius * s.radius);
    st.contact_inv_mass[i] = 1.0 / mass;
    st.velocity[i] = s.velocity;
    st.spin[i] = s.spin;
    sc.max_free_radius = std::max(sc.max_free_radius, s.radius);
    const double tr = rayleigh_time(mat, s.radius);
    if (tr < min_rayleigh) {
      min_rayleigh = tr;
      rayleigh_owner = "sphere " + std::to_string(order[i]) + " (radius " + std::to_string(s.radius) +
                       " m, material '" + mat.name + "')";
    }
  }
  return {min_rayleigh, rayleigh_owner};
}

// Rigid bodies: principal frame, member offsets, initial pose; members follow the spheres.
void compile_bodies(const SceneDesc& d, Scene& sc, State& st) {
  int next = sc.sphere_count;
  for (size_t b = 0; b < d.bodies.size(); ++b) {
    const BodyDesc& bd = d.bodies[b];
    Scene::Body body;
    body.name = bd.name;
    body.mass = bd.mass;
    body.locks = bd.locks;
    body.gravity = bd.gravity;
    Eigen::SelfAdjointEigenSolver<Mat3> eig(bd.inertia);
    Mat3 axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1.0;  // a proper rotation
    body.principal_inertia = eig.eigenvalues();
    body.member_begin = next;
    BodyState bs;
    bs.position = bd.center_of_mass;
    bs.orientation = Quat(axes).normalized();
    bs.velocity = bd.velocity;
    bs.spin = bd.spin;
    for (int a = 0; a < 3; ++a) {
      if (bd.locks.translation[a]) bs.velocity[a] = 0.0;
      if (bd.locks.rotation[a]) bs.spin[a] = 0.0;
    }
    bs.angular_momentum = bd.inertia * bs.spin;
    const Mat3 world_to_body = axes.transpose();
    for (size_t m = 0; m < bd.member_positions.size(); ++m, ++next) {
      const Vec3 offset_world = bd.member_positions[m] - bd.center_of_mass;
      body.member_offsets.push_back(world_to_body * offset_world);
      body.reach = std::max(body.reach, offset_world.norm() + bd.member_radii[m]);
      sc.radius[next] = bd.member_radii[m];
      sc.material[next] = bd.material;
      sc.body[next] = static_cast<int>(b);
      sc.source_index[next] = static_cast<int>(m);
      st.contact_inv_mass[next] = 1.0 / bd.mass;  // a member counts with the body's mass
      sc.max_member_radius = std::max(sc.max_member_radius, bd.member_radii[m]);
      st.position[next] = bd.member_positions[m];
      st.velocity[next] = bs.velocity + bs.spin.cross(offset_world);
      st.spin[next] = bs.spin;
    }
    body.member_end = next;
    sc.bodies.push_back(std::move(body));
    st.bodies.push_back(bs);
  }
  sc.effects.bodies = !sc.bodies.empty();
}

void compile_walls(const SceneDesc& d, Scene& sc, State& st) {
  for (const PlaneWallDesc& wd : d.walls) {
    sc.walls.push_back({wd.name, wd.normal.normalized(), wd.material, wd.servo});
    st.walls.push_back({wd.point, wd.servo ? Vec3::Zero() : wd.velocity, 0.0});
  }
  sc.effects.walls = !sc.walls.empty();
  st.history.walls.assign(sc.walls.size() * static_cast<size_t>(sc.sphere_count), Vec3::Zero());
}

// Which material pairs can meet decides cohesion, rolling and the damping form. Evaluated
// contacts: free sphere with any sphere, member or wall; member with any sphere (never
// frozen-frozen, member-member or member-wall). Returns can_meet[a * nmat + b].
std::vector<char> derive_contact_effects(const SceneDesc& d, Scene& sc, const State& st) {
  const int nmat = sc.material_count;
  std::vector<char> free_mat(nmat, 0), sphere_mat(nmat, 0), member_mat(nmat, 0), wall_mat(nmat, 0);
  for (int i = 0; i < sc.particle_count(); ++i) {
    if (i >= sc.sphere_count) {
      member_mat[sc.material[i]] = 1;
      continue;
    }
    sphere_mat[sc.material[i]] = 1;
    if (st.motion[i] == Motion::kFree) free_mat[sc.material[i]] = 1;
  }
  for (const auto& w : sc.walls) wall_mat[w.material] = 1;
  auto meets_one_way = [&](int a, int b) {
    return (free_mat[a] && (sphere_mat[b] || member_mat[b] || wall_mat[b])) || (member_mat[a] && sphere_mat[b]);
  };
  std::vector<char> can_meet(nmat * nmat, 0);
  bool want_cohesion = false, want_rolling = false, want_restitution = false;
  for (int a = 0; a < nmat; ++a)
    for (int b = 0; b < nmat; ++b) {
      if (!(meets_one_way(a, b) || meets_one_way(b, a))) continue;
      can_meet[a * nmat + b] = 1;
      const ContactLaw& law = d.pair_law(a, b);
      want_cohesion |= law.kc > 0;
      want_rolling |= law.mu_r > 0;
      want_restitution |= law.damping == DampingModel::kRestitution;
    }
  sc.effects.cohesion = want_cohesion && d.effects.allow_cohesion;
  sc.effects.rolling = want_rolling && d.effects.allow_rolling;
  sc.effects.restitution_damping = want_restitution;
  return can_meet;
}

// Kernel-ready coefficients; one damping form per scene keeps the kernel branch-free.
void compile_pair_coefficients(const SceneDesc& d, const std::vector<char>& can_meet, Scene& sc) {
  const int nmat = sc.material_count;
  const bool restitution_form = sc.effects.restitution_damping;
  sc.pairs.resize(nmat * nmat);
  for (int a = 0; a < nmat; ++a)
    for (int b = 0; b < nmat; ++b) {
      const ContactLaw& law = d.pair_law(a, b);
      const bool restitution = law.damping == DampingModel::kRestitution;
      if (can_meet[a * nmat + b] && restitution != restitution_form)
        throw SceneError("materials " + std::to_string(a) + " and " + std::to_string(b) +
                         ": a scene uses one damping form for all pairs that meet, but this "
                         "pair and another differ (stiffness coefficients vs restitution)");
      PairCoefficients& c = sc.pairs[a * nmat + b];
      c.kn = law.kn;
      c.kt = law.kt;
      if (restitution_form) {
        c.damp_n = c.damp_t = restitution ? restitution_damping_coefficient(law.restitution) : 0.0;
      } else {
        c.damp_n = law.cn;
        c.damp_t = law.ct;
      }
      c.mu_c = law.mu_c;
      c.mu_r = sc.effects.rolling ? law.mu_r : 0.0;
      c.kc = sc.effects.cohesion ? law.kc : 0.0;
    }
}

void check_time_step(const Numerics& numerics, double min_rayleigh, const std::string& rayleigh_owner) {
  if (!std::isfinite(min_rayleigh) || numerics.dt <= numerics.max_rayleigh_fraction * min_rayleigh) return;
  std::ostringstream os;
  os << "time step " << numerics.dt << " s is " << numerics.dt / min_rayleigh << " of the Rayleigh time "
     << min_rayleigh << " s of the smallest free particle, " << rayleigh_owner << "; the limit is "
     << numerics.max_rayleigh_fraction << " (Numerics::max_rayleigh_fraction)";
  throw SceneError(os.str());
}

}  // namespace

CompiledScene compile(const SceneDesc& d) {
  validate(d);
  CompiledScene out;
  Scene& sc = out.scene;
  State& st = out.state;
  sc.materials = d.materials;
  sc.material_count = static_cast<int>(d.materials.size());
  sc.domain = d.domain;
  sc.numerics = d.numerics;
  sc.gravity = d.gravity;

  int particles = static_cast<int>(d.spheres.size());
  for (const BodyDesc& b : d.bodies) particles += static_cast<int>(b.member_positions.size());
  const auto [min_rayleigh, rayleigh_owner] = compile_spheres(d, particles, sc, st);
  sc.rayleigh_time = min_rayleigh;
  compile_bodies(d, sc, st);
  compile_walls(d, sc, st);
  sc.effects.periodic = d.periodic;
  sc.effects.gravity = d.gravity.squaredNorm() > 0;
  compile_pair_coefficients(d, derive_contact_effects(d, sc, st), sc);
  const auto uniform = [&](int first, int end) {
    if (first == end) return -1;
    const bool same = std::all_of(sc.material.begin() + first, sc.material.begin() + end,
                                  [&](int m) { return m == sc.material[first]; });
    return same ? sc.material[first] : -1;
  };
  sc.uniform_sphere_material = uniform(0, sc.sphere_count);
  sc.uniform_member_material = uniform(sc.sphere_count, sc.particle_count());
  check_time_step(d.numerics, min_rayleigh, rayleigh_owner);

  // default skin: half the largest free radius. dem_bench on a settled bed of 4-8 mm
  // spheres: 0.4 mm skin rebuilt every ~30 steps (19 % of the step), 2 mm every ~400 (2 %)
  if (sc.numerics.skin <= 0) sc.numerics.skin = sc.max_free_radius > 0 ? 0.5 * sc.max_free_radius : 1e-3;
  if (sc.numerics.check_every < 1) sc.numerics.check_every = 1;
  resolve_sleeping(sc);
  return out;
}

}  // namespace dem
