// dem_bench: throughput of the engine on a settled bed of the paper's soil.
//
//   dem_bench --particles 37000 --steps 2000 --threads 2
//
// Builds a periodic 0.1 m x 0.1 m box of N spheres (diameters uniform in 4-8 mm,
// Table 2 material, plane floor, gravity), pours and settles it (not timed), then
// times S steps. The last line is `particle-steps/s: <number>`.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include <fstream>
#include <memory>
#include <string>

#include "dem/world.hpp"
#include "process_memory.hpp"
#include "terra/bed_file.hpp"
#include "terra/lattice_pour.hpp"


int main(int argc, char** argv) {
  CLI::App app{"Times the DEM engine on a settled bed of the paper's soil"};
  int particles = 37000, threads = 2;
  long steps = 2000;
  double settle_time = 1.0, dt = 3e-5;
  unsigned seed = 1;
  double skin = 0.0;
  std::string bed_cache, kernel = "vector", simd;
  app.add_option("--particles", particles, "number of soil spheres")->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "timed steps")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--settle-time", settle_time, "simulated seconds of pouring before timing");
  app.add_option("--dt", dt, "time step, s");
  app.add_option("--seed", seed, "random seed of the pour");
  app.add_option("--skin", skin, "Verlet skin, m (0: the engine's default)");
  app.add_option("--kernel", kernel, "contact evaluator: vector (SIMD, the default) or scalar (the reference)")
      ->check(CLI::IsMember({"vector", "scalar"}));
  app.add_option("--simd", simd, "best SIMD target the vector kernel may use (AVX3, AVX2, SSE4, SSSE3, EMU128)");
  app.add_option("--bed-cache", bed_cache,
                 "HDF5 file of the settled spheres: read if it matches, else written after settling");
  CLI11_PARSE(app, argc, argv);

  if (!simd.empty() && !dem::limit_simd_target(simd.c_str())) {
    fmt::print(stderr, "dem_bench: unknown SIMD target '{}'\n", simd);
    return 2;
  }
  terra::LatticePourParams pour;
  pour.side_x = pour.side_y = 0.1;
  pour.particles = particles;
  pour.seed = seed;
  pour.dt = dt;
  const double rss_before = bench::resident_megabytes();
  dem::SceneDesc desc = terra::lattice_pour(pour);
  desc.numerics.skin = skin;
  desc.numerics.contact_kernel = kernel == "scalar" ? dem::ContactKernel::kScalar : dem::ContactKernel::kVector;
  auto world = std::make_unique<dem::World>(desc, threads);

  // pour and settle, untimed (or take the settled spheres from the cache)
  const std::string key_text = fmt::format("dem_bench particles={} seed={} settle={} dt={}\n", particles,
                                           seed, settle_time, dt);
  bool cached = false;
  if (!bed_cache.empty() && std::ifstream(bed_cache).good()) try {
      const terra::LoadedBed loaded = terra::load_bed(bed_cache);
      if (loaded.key_text == key_text) {
        desc.spheres = loaded.bed.spheres;
        world = std::make_unique<dem::World>(desc, threads);
        cached = true;
      }
    } catch (const wheelsoil::IntegrityError& e) {  // e.g. a cache from before sealed beds: settle again
      fmt::print(stderr, "dem_bench: bed cache refused, settling again: {}\n", e.what());
    }
  const auto settle_steps = static_cast<long>(settle_time / dt);
  const double settle_start = omp_get_wtime();
  if (!cached) {
    const dem::StepStatus settled = world->run(settle_steps);
    if (!settled.ok()) {
      fmt::print(stderr, "dem_bench: the pour failed: {}\n", settled.message);
      return 1;
    }
    if (!bed_cache.empty()) {
      terra::SoilBed bed;
      for (int i = 0; i < world->scene().sphere_count; ++i)
        bed.spheres.push_back({world->state().position[i], dem::Vec3::Zero(), dem::Vec3::Zero(),
                               world->scene().radius[i], 0, false});
      bed.material = pour.material;
      terra::save_bed(bed_cache, bed, key_text);
    }
  }
  const double settle_wall = omp_get_wtime() - settle_start;
  dem::World& w = *world;
  const double max_height = [&] {
    double z = 0;
    for (int i = 0; i < w.scene().sphere_count; ++i) z = std::max(z, w.state().position[i].z());
    return z;
  }();
  fmt::print("scene: {} spheres, 0.1 m x 0.1 m periodic, bed top {:.3f} m, {}\n", particles,
             max_height, w.scene().effects.describe());
  double max_speed = 0.0;
  for (int i = 0; i < w.scene().sphere_count; ++i)
    max_speed = std::max(max_speed, w.state().velocity[i].norm());
  fmt::print("settle: {}{:.2f} s simulated in {:.1f} s wall, kinetic energy {:.3e} J, max speed {:.3g} m/s\n",
             cached ? "from the cache, " : "", settle_time, settle_wall, w.sphere_kinetic_energy(), max_speed);

  // timed steps
  const dem::StageTimes before = w.stage_times();
  const auto builds_before = w.neighbors().builds;
  double contact_sum = 0;
  const double start = omp_get_wtime();
  for (long s = 0; s < steps; ++s) {
    const dem::StepStatus st = w.step();
    if (!st.ok()) {
      fmt::print(stderr, "dem_bench: step failed: {}\n", st.message);
      return 1;
    }
    contact_sum += w.last_contacts().contacts;
  }
  const double wall = omp_get_wtime() - start;
  const dem::StageTimes& after = w.stage_times();
  const double timed_steps = static_cast<double>(steps);
  const double mean_contacts = contact_sum / timed_steps;
  const double rate = particles * timed_steps / wall;

  fmt::print("threads: {}, skin {:.2g} m, contact kernel {}{}\n", threads, w.scene().numerics.skin, kernel,
             kernel == "vector" ? fmt::format(" ({})", dem::simd_target_name()) : "");
  fmt::print("steps: {} in {:.3f} s wall ({:.1f} steps/s)\n", steps, wall, timed_steps / wall);
  fmt::print("contacts per step: {:.0f} ({:.2f} per particle); neighbour pairs: {}\n", mean_contacts,
             2.0 * mean_contacts / particles, w.neighbors().sphere_pairs.pair_count());
  fmt::print("ns per contact (wall x threads): {:.1f}\n", wall * threads * 1e9 / contact_sum);
  fmt::print("neighbour rebuilds during timing: {}\n", w.neighbors().builds - builds_before);
  fmt::print("stages (share of step time): integrate {:.1f} %, neighbours {:.1f} %, forces {:.1f} %, "
             "guards {:.1f} %\n",
             100 * (after.integrate - before.integrate) / wall,
             100 * (after.neighbors - before.neighbors) / wall,
             100 * (after.forces - before.forces) / wall, 100 * (after.guards - before.guards) / wall);
  fmt::print("memory: {:.1f} MB resident for the scene, {:.0f} bytes per particle\n",
             bench::resident_megabytes() - rss_before,
             (bench::resident_megabytes() - rss_before) * 1048576.0 / particles);
  fmt::print("state hash: {:016x}\n", w.state_hash());
  fmt::print("particle-steps/s: {:.4g}\n", rate);
  return 0;
}
