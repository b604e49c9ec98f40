// dem_crosscheck: runs one of the LIGGGHTS cross-check scenes in our engine.
//
//   dem_crosscheck --scene oblique --describe scene.txt --out ours.txt
//
// The scene is defined here, once. --describe writes it as plain text (materials,
// per-pair laws, spheres, walls, box, numerics) so that scripts/liggghts_crosscheck.py
// can write the identical LIGGGHTS input from it; --out writes the trajectory every
// --every steps, starting with the state after construction (step 0), one line per
// sphere: step id x y z vx vy vz wx wy wz fx fy fz (id = SceneDesc index + 1, like
// the LIGGGHTS atom id). Numbers are printed with 17 significant digits.
//
// Scenes (PAPER.md §1b):
//   oblique  two paper-material spheres (R 3 mm and 2 mm), oblique approach with
//            spins, no gravity: normal, tangential history with Coulomb sliding,
//            sjkr cohesion and cdt rolling all act.
//   frozen   spheres of two materials start overlapping a frozen sphere, gravity;
//            --cn/--ct switch the damping on (frozen partner: m* = moving mass).
//   wall     a spinning sphere starts overlapping a plane floor, gravity: it slides
//            and rolls on it (wall lever, wall sjkr area, wall cdt, m* = its mass).
//   recontact  a sphere hops on a frozen sphere: contact, separation, contact again
//            (is the tangential history of a separated pair kept?).
//   pour     terra::lattice_pour in a periodic box with a plane floor (statistical).
// --cn, --ct, --mu-c, --mu-r, --kc override every pair law (term ablations).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "dem/world.hpp"
#include "terra/bed_file.hpp"
#include "terra/lattice_pour.hpp"
#include "terra/paper_material.hpp"

namespace {

using dem::Vec3;

struct Overrides {
  std::optional<double> cn, ct, mu_c, mu_r, kc;
  void apply(dem::SceneDesc& d) const {
    for (dem::ContactLaw& law : d.pair_laws) {
      if (cn) law.cn = *cn;
      if (ct) law.ct = *ct;
      if (mu_c) law.mu_c = *mu_c;
      if (mu_r) law.mu_r = *mu_r;
      if (kc) law.kc = *kc;
    }
  }
};

struct SceneRun {
  dem::SceneDesc desc;
  long steps = 0;
  long every = 1;
};

dem::SphereDesc sphere(const Vec3& x, const Vec3& v, const Vec3& w, double radius, int material,
                       bool frozen = false) {
  dem::SphereDesc s;
  s.position = x;
  s.velocity = v;
  s.spin = w;
  s.radius = radius;
  s.material = material;
  s.frozen = frozen;
  return s;
}

// A closed box around the origin, large enough that nothing leaves it.
dem::Box box(double half) { return {Vec3(-half, -half, -half), Vec3(half, half, half)}; }

SceneRun oblique() {
  SceneRun r;
  dem::SceneDesc& d = r.desc;
  d.add_material(terra::paper_soil());
  d.set_pair_law(0, 0, terra::paper_soil_soil_law());
  d.gravity = Vec3::Zero();
  d.numerics.dt = 1e-6;
  d.domain = box(0.05);
  // centres 5.02 mm apart, along a direction 40 degrees off the approach axis
  const double ri = 3e-3, rj = 2e-3, gap = 2e-5, angle = 40.0 * dem::kPi / 180.0;
  const Vec3 offset = (ri + rj + gap) * Vec3(std::cos(angle), std::sin(angle), 0.15).normalized();
  d.spheres.push_back(sphere(Vec3::Zero(), Vec3(0.10, 0.0, 0.01), Vec3(4.0, -6.0, 15.0), ri, 0));
  d.spheres.push_back(sphere(offset, Vec3(-0.25, 0.02, -0.03), Vec3(-30.0, 20.0, 50.0), rj, 0));
  r.steps = 3000;
  return r;
}

// Material B: stiffer and denser than the paper's soil, with its own friction.
dem::Material material_b() { return {"b", 2650.0, 0.05e9, 0.25}; }

SceneRun frozen() {
  SceneRun r;
  dem::SceneDesc& d = r.desc;
  const int a = d.add_material(terra::paper_soil());
  const int b = d.add_material(material_b());
  dem::ContactLaw aa = terra::paper_soil_soil_law();
  dem::ContactLaw bb;
  bb.kn = dem::normal_stiffness(material_b());
  bb.kt = dem::tangential_stiffness(material_b());
  bb.cn = bb.ct = 0.3;
  bb.mu_c = 0.5;
  bb.mu_r = 0.3;
  bb.kc = 2000.0;
  dem::ContactLaw ab;
  ab.kn = 60e6;
  ab.kt = 75e6;
  ab.cn = ab.ct = 0.3;
  ab.mu_c = 0.6;
  ab.mu_r = 0.5;
  ab.kc = 3000.0;
  d.set_pair_law(a, a, aa);
  d.set_pair_law(b, b, bb);
  d.set_pair_law(a, b, ab);
  d.gravity = Vec3(0.0, 0.0, -9.81);
  d.numerics.dt = 1e-6;
  d.domain = box(0.05);
  const double rf = 3e-3, r1 = 2.5e-3, r2 = 2e-3;
  d.spheres.push_back(sphere(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rf, a, /*frozen=*/true));
  // material A, 50 um into the frozen sphere, pushed in further and sideways
  const Vec3 n1 = Vec3(-1.0, 0.2, 0.35).normalized();
  d.spheres.push_back(sphere((rf + r1 - 5e-5) * n1, Vec3(0.15, 0.05, -0.10),
                             Vec3(30.0, 80.0, -40.0), r1, a));
  // material B, 30 um into the frozen sphere on the other side
  const Vec3 n2 = Vec3(0.8, -0.5, -0.3).normalized();
  d.spheres.push_back(sphere((rf + r2 - 3e-5) * n2, Vec3(-0.05, 0.12, 0.08),
                             Vec3(-120.0, 20.0, 60.0), r2, b));
  r.steps = 3000;
  return r;
}

SceneRun wall() {
  SceneRun r;
  dem::SceneDesc& d = r.desc;
  d.add_material(terra::paper_soil());
  d.set_pair_law(0, 0, terra::paper_soil_soil_law());
  d.gravity = Vec3(0.0, 0.0, -9.81);
  d.numerics.dt = 1e-6;
  d.domain = {Vec3(-0.05, -0.05, -0.01), Vec3(0.05, 0.05, 0.05)};
  d.walls.push_back({"floor", Vec3::Zero(), Vec3::UnitZ(), 0, Vec3::Zero(), std::nullopt});
  const double radius = 3e-3;
  // 2 um into the floor (about twice the resting overlap): it hops, slides a little
  // (the contact point moves at 5 mm/s) and rolls against the cdt torque
  d.spheres.push_back(sphere(Vec3(0.0, 0.0, radius - 2e-6), Vec3(0.05, -0.02, 0.0),
                             Vec3(6.0, 15.0, 35.0), radius, 0));
  r.steps = 3000;
  return r;
}

// Like `wall`, but the floor is a frozen sphere: the pair touches, separates for a few
// hundred steps (well within the neighbour skin) and touches again.
SceneRun recontact() {
  SceneRun r;
  dem::SceneDesc& d = r.desc;
  d.add_material(terra::paper_soil());
  d.set_pair_law(0, 0, terra::paper_soil_soil_law());
  d.gravity = Vec3(0.0, 0.0, -9.81);
  d.numerics.dt = 1e-5;
  d.domain = box(0.05);
  const double rf = 3e-3, radius = 2.5e-3;
  d.spheres.push_back(sphere(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rf, 0, /*frozen=*/true));
  const Vec3 n = Vec3(0.1, 0.05, 1.0).normalized();
  d.spheres.push_back(sphere((rf + radius - 5e-6) * n, Vec3(0.05, -0.02, 0.0),
                             Vec3(6.0, 15.0, 35.0), radius, 0));
  // three re-contacts: two with no list rebuild during the flight, one after a rebuild
  // (longer runs amplify round-off through the repeated stick-slip hops)
  r.steps = 1500;
  return r;
}

SceneRun pour(int particles, double side, double settle_time, unsigned seed) {
  SceneRun r;
  terra::LatticePourParams p;
  p.side_x = p.side_y = side;
  p.particles = particles;
  p.seed = seed;
  r.desc = terra::lattice_pour(p);
  r.steps = static_cast<long>(std::lround(settle_time / p.dt));
  r.every = r.steps;
  return r;
}

std::string g(double x) { return fmt::format("{:.17g}", x); }
std::string g3(const Vec3& v) { return g(v.x()) + " " + g(v.y()) + " " + g(v.z()); }

// The scene as plain text, everything LIGGGHTS needs to set up the same run.
// (Compiles the scene once more, for the skin: throws SceneError on a bad scene.)
void describe(const std::string& name, const SceneRun& r, std::FILE* f) {
  const dem::SceneDesc& d = r.desc;
  fmt::print(f, "# dem_crosscheck scene description; lengths m, masses kg, times s\n");
  fmt::print(f, "scene {}\n", name);
  fmt::print(f, "dt {}\nsteps {}\nevery {}\n", g(d.numerics.dt), r.steps, r.every);
  // the Verlet skin the engine compiles to (LIGGGHTS gets the same, so lists rebuild alike)
  fmt::print(f, "skin {}\n", g(dem::compile(d).scene.numerics.skin));
  fmt::print(f, "gravity {}\n", g3(d.gravity));
  fmt::print(f, "domain {} {}\n", g3(d.domain.lo), g3(d.domain.hi));
  fmt::print(f, "periodic {} {} {}\n", int(d.periodic[0]), int(d.periodic[1]), int(d.periodic[2]));
  const int nmat = static_cast<int>(d.materials.size());
  fmt::print(f, "materials {}\n", nmat);
  for (int m = 0; m < nmat; ++m) {
    const dem::Material& mat = d.materials[m];
    fmt::print(f, "material {} {} {} {} {}\n", m, mat.name, g(mat.density), g(mat.shear_modulus),
               g(mat.poisson_ratio));
  }
  fmt::print(f, "# law a b kn kt cn ct mu_c mu_r kc\n");
  for (int a = 0; a < nmat; ++a)
    for (int b = 0; b < nmat; ++b) {
      const dem::ContactLaw& l = d.pair_law(a, b);
      fmt::print(f, "law {} {} {} {} {} {} {} {} {}\n", a, b, g(l.kn), g(l.kt), g(l.cn), g(l.ct),
                 g(l.mu_c), g(l.mu_r), g(l.kc));
    }
  fmt::print(f, "# sphere id material frozen radius x y z vx vy vz wx wy wz\n");
  for (size_t i = 0; i < d.spheres.size(); ++i) {
    const dem::SphereDesc& s = d.spheres[i];
    fmt::print(f, "sphere {} {} {} {} {} {} {}\n", i + 1, s.material, int(s.frozen), g(s.radius),
               g3(s.position), g3(s.velocity), g3(s.spin));
  }
  fmt::print(f, "# wall name px py pz nx ny nz material\n");
  for (const dem::PlaneWallDesc& w : d.walls)
    fmt::print(f, "wall {} {} {} {}\n", w.name, g3(w.point), g3(w.normal.normalized()), w.material);
}

void write_frame(const dem::World& world, std::FILE* f) {
  const dem::Scene& sc = world.scene();
  const dem::State& st = world.state();
  for (int i = 0; i < sc.sphere_count; ++i)
    fmt::print(f, "{} {} {} {} {} {}\n", st.step, sc.source_index[i] + 1, g3(st.position[i]),
               g3(st.velocity[i]), g3(st.spin[i]), g3(st.force[i]));
}

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs a LIGGGHTS cross-check scene in our engine and writes its trajectory"};
  std::string scene_name, describe_path, out_path;
  Overrides ov;
  long steps = -1, every = -1;
  int threads = 1, particles = 300;
  double side = 0.04, settle_time = 1.0;
  unsigned seed = 1;
  app.add_option("--scene", scene_name, "oblique | frozen | wall | recontact | pour")
      ->required()
      ->check(CLI::IsMember({"oblique", "frozen", "wall", "recontact", "pour"}));
  app.add_option("--describe", describe_path, "write the scene description here");
  app.add_option("--out", out_path, "write the trajectory here");
  app.add_option("--steps", steps, "steps to run (default: the scene's)");
  app.add_option("--every", every, "write a frame every k steps (default: the scene's)");
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--cn", ov.cn, "override cn of every pair law");
  app.add_option("--ct", ov.ct, "override ct of every pair law");
  app.add_option("--mu-c", ov.mu_c, "override mu_c of every pair law");
  app.add_option("--mu-r", ov.mu_r, "override mu_r of every pair law");
  app.add_option("--kc", ov.kc, "override kc of every pair law");
  app.add_option("--particles", particles, "pour: number of spheres")->check(CLI::PositiveNumber);
  app.add_option("--side", side, "pour: periodic box side, m");
  app.add_option("--settle-time", settle_time, "pour: simulated seconds");
  app.add_option("--seed", seed, "pour: random seed");
  std::string bed_path;
  app.add_option("--bed", bed_path,
                 "pour: start from these spheres instead (a dem_bench --bed-cache file: a settled bed, at rest)");
  CLI11_PARSE(app, argc, argv);

  SceneRun run;
  if (scene_name == "oblique") run = oblique();
  else if (scene_name == "frozen") run = frozen();
  else if (scene_name == "wall") run = wall();
  else if (scene_name == "recontact") run = recontact();
  else run = pour(particles, side, settle_time, seed);
  if (!bed_path.empty()) run.desc.spheres = terra::load_bed(bed_path).bed.spheres;
  ov.apply(run.desc);
  if (steps >= 0) run.steps = steps;
  if (every > 0) run.every = every;
  if (run.every <= 0) run.every = 1;

  try {
    if (!describe_path.empty()) {
      std::FILE* f = open_or_throw(describe_path);
      describe(scene_name, run, f);
      std::fclose(f);
    }
    if (out_path.empty()) return 0;
    dem::World world(run.desc, threads);
    std::FILE* f = open_or_throw(out_path);
    fmt::print(f, "# step id x y z vx vy vz wx wy wz fx fy fz\n");
    write_frame(world, f);
    for (long s = 1; s <= run.steps; ++s) {
      const dem::StepStatus st = world.step();
      if (!st.ok()) {
        std::fclose(f);
        fmt::print(stderr, "dem_crosscheck: {}\n", st.message);
        return 1;
      }
      if (s % run.every == 0 || s == run.steps) write_frame(world, f);
    }
    std::fclose(f);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem_crosscheck: {}\n", e.what());
    return 1;
  }
  return 0;
}
