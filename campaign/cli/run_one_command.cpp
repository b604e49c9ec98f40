// campaign run-one <scene.yaml>: one single-wheel scene, its bed built once and
// cached by the bed's key, its time series written, its window statistics printed.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli/app.hpp"
#include "cli/commands.hpp"
#include "scene/scene_file.hpp"
#include "study/yaml_doc.hpp"
#include "run/run_scene.hpp"

namespace campaign {

namespace {

struct RunOneOptions {
  std::string scene;
  int threads = 0;
  std::string out_dir = "runs";
  std::string bed_cache = ".campaign/beds";
  double checkpoint_interval = 0.0;
  bool energy = false;
};

void print_stats(std::ostream& out, const terra::WheelTestResult& r) {
  fmt::print(out, "window {:.3f} - {:.3f} s; mean with its batch-means standard error\n",
             r.window_start, r.window_end);
  fmt::print(out, "{:<20} {:>12} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "quantity", "mean",
             "std_error", "stddev", "min", "p25", "p50", "p75", "max");
  for (const auto& [name, st] : r.stats)
    fmt::print(out, "{:<20} {:>12.5g} {:>10.3g} {:>10.3g} {:>10.4g} {:>10.4g} {:>10.4g} {:>10.4g} {:>10.4g}\n",
               name, st.mean, st.std_error, st.stddev, st.min, st.p25, st.p50, st.p75, st.max);
}

// The energy ledger at the end (dem/energy_ledger.hpp): every term, the balance, the residual.
void print_energy(std::ostream& out, const dem::EnergyReport& e) {
  fmt::print(out, "energy ledger at t = {:.4f} s (J):\n", e.time);
  for (const auto& [name, value] : e.lines()) fmt::print(out, "  {:<20} {:>14.6e}\n", name, value);
  fmt::print(out, "  E - E0 = {:.6e}, work in {:.6e}, dissipated {:.6e}, model terms {:.6e}; residual {:.3e} "
             "({:.2e} of {:.4e} J exchanged)\n",
             e.mechanical() - e.account.initial, e.work_in(), e.dissipated(), e.model_change(), e.residual(),
             e.residual() / std::max(e.scale(), 1e-300), e.scale());
}

int run_one(const RunOneOptions& o, const CliStreams& io) {
  SceneFile s;
  try {
    s = load_scene_file(o.scene);
  } catch (const YamlError& e) {
    fmt::print(io.err, "campaign run-one: {}\n", e.what());
    return 2;
  }
  if (o.energy) s.drive.energy_ledger = true;
  const int threads = o.threads;
  const terra::SoilBed bed =
      obtain_bed(s, o.bed_cache, threads, [&io](const std::string& line) { fmt::print(io.out, "{}\n", line); });
  const terra::BedFigures& f = bed.figures;
  fmt::print(io.out, "bed: {} spheres ({} frozen), bulk density {:.0f} kg/m^3, solid fraction {:.3f}, "
             "coordination {:.2f}, built in {:.1f} s\n",
             f.particles, f.frozen, f.bulk_density, f.solid_fraction, f.coordination, f.build_seconds);

  RunSceneOptions run;
  run.run_dir = std::filesystem::path(o.out_dir) / std::filesystem::path(o.scene).stem();
  run.threads = threads;
  run.fingerprint = run_id(s);
  run.run_id = run.fingerprint;
  run.log = [&io](const std::string& line) { fmt::print(io.out, "{}\n", line); };
  run.checkpoint_interval = o.checkpoint_interval;
  double next_report = 0.0;
  run.progress = [&](double t, double total) {
    if (t < next_report) return;
    next_report += total / 20;
    fmt::print(io.out, "  t = {:.3f} / {:.3f} s\n", t, total);
    io.out.flush();
  };
  fmt::print(io.out, "run {}: {} with the {} wheel, {} s at dt {} s\n", run.fingerprint,
             terra::experiment_name(s.drive.experiment), s.wheel_type,
             s.drive.rest_time + s.drive.ramp_time + s.drive.hold_time, s.drive.dt);
  const terra::WheelTestResult r = run_scene(s, bed, run);
  fmt::print(io.out, "effects: {}; grains thrown off the bed: {}\n", r.effects, r.escaped_grains);
  const double sim = std::max(r.simulated_time, 1e-12);
  fmt::print(io.out, "simulated {:.3f} s in {:.1f} s wall ({:.1f} s per simulated second), {:.1f} s CPU ({:.1f} s "
             "per simulated second); gains k_v {:.4g} N s/m, k_w {:.4g} N m s\n",
             r.simulated_time, r.wall_seconds, r.wall_seconds / sim, r.cpu_seconds, r.cpu_seconds / sim,
             r.gains.force_per_speed_error, r.gains.torque_per_spin_error);
  const dem::StageTimes& st = r.stage_seconds;
  const auto share = [&st](double stage) { return 100.0 * stage / std::max(st.total(), 1e-12); };
  fmt::print(io.out, "stages: forces {:.0f} %, neighbours {:.0f} %, integrate {:.0f} %, members {:.0f} %, bodies {:.0f} %, "
             "guards {:.0f} % of {:.1f} s\n",
             share(st.forces), share(st.neighbors), share(st.integrate), share(st.members), share(st.bodies),
             share(st.guards), st.total());
  if (r.energy) fmt::print(io.out, "energy ledger: {:.0f} % of the stepping time\n", share(st.energy));
  if (r.sleep.checks > 0)
    fmt::print(io.out, "sleeping: mean awake fraction {:.4f} over {} checks; {} fell asleep, {} woke\n",
               r.sleep.mean_awake_fraction(), r.sleep.checks, r.sleep.fell_asleep, r.sleep.woke);
  if (!r.completed) {
    if (r.energy) print_energy(io.out, *r.energy);
    fmt::print(io.err, "campaign run-one: the run stopped: {}\n", r.status.message);
    return 3;
  }
  print_stats(io.out, r);
  for (const auto& [name, values] : r.at_times)
    for (size_t k = 0; k < values.size(); ++k)
      fmt::print(io.out, "{} at t = {} s: {:.5g}\n", name, s.drive.report_times[k], values[k]);
  fmt::print(io.out, "tracking: {} ({})\n", r.tracking_ok ? "held" : "NOT HELD", r.tracking_message);
  if (s.write_series) fmt::print(io.out, "time series: {}\n", (run.run_dir / "series.h5").string());
  if (r.energy) print_energy(io.out, *r.energy);
  return r.tracking_ok ? 0 : 4;
}

}  // namespace

Subcommand add_run_one_command(CLI::App& parent, const CliStreams& streams) {
  CLI::App* cmd = parent.add_subcommand(
      "run-one", "Run one single-wheel scene from a YAML file and print its window statistics");
  auto o = std::make_shared<RunOneOptions>();
  cmd->add_option("scene", o->scene, "scene file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-j,--threads", o->threads, "OpenMP threads (0: all cores)");
  cmd->add_option("--out", o->out_dir, "folder for the run's time series and snapshots");
  cmd->add_option("--bed-cache", o->bed_cache, "folder of cached soil beds (one HDF5 file per bed key)");
  cmd->add_option("--checkpoint-interval", o->checkpoint_interval,
                  "wall seconds between checkpoints in the run folder (0: none); a rerun resumes from one");
  cmd->add_flag("--energy", o->energy,
                "keep the energy ledger (as the scene's outputs.energy: true) and print it at the end");
  return {cmd, [o, &streams]() { return run_one(*o, streams); }};
}

}  // namespace campaign
