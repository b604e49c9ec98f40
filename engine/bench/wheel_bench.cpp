// wheel_bench: throughput of the real wheel-soil scene against its size and threads.
//
//   wheel_bench --grain-scale 1 --length 2.5 --threads 2 --steps 600
//
// Pours one periodic block of the paper's soil (4-8 mm grains times --grain-scale),
// tiles and carves a flat bed of --width x --length x --depth from it (not timed),
// sets the MER wheel on it (grouser tips at the surface, so its members are in
// contact from the first step) and drives it at slip 0.3 and 0.1 m/s for --steps steps
// (PAPER.md Table 6's drive, the rough study's flat control), and prints what the
// stepping cost: soil-sphere-steps per second, the share of each stage of the step,
// and the peak memory per particle. One size per process, so the memory is its own.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <string>

#include "process_memory.hpp"
#include "terra/paper_material.hpp"
#include "terra/soil_bed.hpp"
#include "terra/wheel.hpp"
#include "terra/wheel_test.hpp"


int main(int argc, char** argv) {
  CLI::App app{"Times the wheel-soil scene (MER wheel on a flat bed) at one size and thread count"};
  double grain_scale = 1.0, width = 0.3, length = 0.75, depth = 0.15, member_scale = 0.0;
  int threads = 1;
  long steps = 600;
  app.add_option("--grain-scale", grain_scale, "grains are the paper's 4-8 mm times this")->capture_default_str();
  app.add_option("--member-scale", member_scale, "wheel member size scale (0: the grain scale)");
  app.add_option("--width", width, "bed width, m")->capture_default_str();
  app.add_option("--length", length, "bed length, m")->capture_default_str();
  app.add_option("--depth", depth, "bed depth, m")->capture_default_str();
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--steps", steps, "timed steps (the wheel drops from 2 mm and drives)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  terra::BlockParams block;
  block.min_diameter = 4e-3 * grain_scale;
  block.max_diameter = 8e-3 * grain_scale;
  block.side = terra::default_block_side(grain_scale);
  block.dt = 3e-5 * grain_scale;  // 0.45 of the Rayleigh time at every scale
  terra::BedParams bed;
  bed.width = width;
  bed.length = length;
  bed.depth = depth;
  terra::fit_block_to_bed(block, bed);
  const terra::SoilBed soil = terra::tile_and_carve(terra::build_block(block, threads), bed, block.material, threads);
  const double after_bed = bench::peak_resident_megabytes();

  terra::WheelParams wheel = terra::WheelParams::mer();
  wheel.member_scale = member_scale > 0 ? member_scale : grain_scale;
  terra::WheelTestParams drive;
  drive.experiment = terra::Experiment::kRoughDrive;  // on a flat bed: the rough study's control
  drive.forward_speed = 0.1;
  drive.slip = 0.3;
  drive.dt = block.dt;
  drive.rest_time = 0.0;
  drive.ramp_time = 0.0;
  drive.hold_time = static_cast<double>(steps) * drive.dt;
  drive.window = drive.hold_time;
  drive.min_periods = 0;
  drive.slip_tolerance = drive.speed_tolerance = 1.0;  // the drive only sets the scene in motion
  drive.drop_gap = 0.0;  // grousers on the surface: the wheel is in contact from the first step
  const terra::WheelTestResult r = terra::run_wheel_test(soil, terra::make_wheel_spec(wheel), drive, threads);
  if (!r.completed) {
    fmt::print(stderr, "wheel_bench: the run stopped: {}\n", r.status.message);
    return 1;
  }
  const dem::StageTimes& t = r.stage_seconds;
  const double total = t.total();
  const auto share = [total](double stage) { return fmt::format("{:.0f} %", 100 * stage / total); };
  const double particles = r.soil_particles + r.wheel_members;
  fmt::print("soil spheres: {}\nwheel members: {}\nthreads: {}\nsteps: {}\nwall seconds: {:.2f}\n", r.soil_particles,
             r.wheel_members, threads, steps, r.wall_seconds);
  fmt::print("stages: forces {}, neighbours {}, integrate {}, members {}, bodies {}, guards {}\n",
             share(t.forces), share(t.neighbors), share(t.integrate), share(t.members), share(t.bodies),
             share(t.guards));
  // the peak is the run's when it exceeds the bed building's (it does from ~50,000 spheres)
  fmt::print("peak memory: {:.0f} MB ({:.0f} MB after building the bed), {:.0f} B per particle\n",
             bench::peak_resident_megabytes(), after_bed, bench::peak_resident_megabytes() * 1048576.0 / particles);
  fmt::print("state hash: {:016x}\n", r.state_hash);
  fmt::print("soil-sphere-steps/s: {:.4g}\n", r.soil_particles * static_cast<double>(steps) / r.wall_seconds);
  return 0;
}
