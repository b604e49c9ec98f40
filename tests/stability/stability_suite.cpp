// stability_suite: the hard cases of tests/stability at the sizes of studies/stability.yaml,
// one section at a time (each well under 20 minutes on two cores), a Markdown table of
// their outcomes on stdout (results/stability.md):
//
//   stability_suite studies/stability.yaml --section impacts|beds|wheel|resume|dashpots [--bed-cache DIR]
//
// Exit code 0 when every case of the section passed its checks, 1 when one did not, 2 on
// a bad suite file (naming the file, line and key).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "hard_cases.hpp"
#include "run/run_scene.hpp"
#include "scene/scene_file.hpp"
#include "study/yaml_doc.hpp"

namespace {

using campaign::YamlNode;

stability::Target target_of(const YamlNode& node) {
  const std::string key = node.as<std::string>();
  if (const std::optional<stability::Target> t = stability::target_from_key(key)) return *t;
  node.fail("unknown target '" + key + "' (plane, frozen_grain or clump_member)");
}

// Runs the cases of a section one by one, printing each outcome as it comes.
struct Section {
  std::vector<stability::Outcome> outcomes;
  template <class Case>
  void add(Case&& run_case) {
    const double cpu = terra::process_cpu_seconds();
    stability::Outcome o = run_case();
    o.cpu_seconds = terra::process_cpu_seconds() - cpu;
    std::cout << stability::markdown_row(o) << std::flush;
    outcomes.push_back(std::move(o));
  }
};

void impacts(const YamlNode& n, Section& out) {
  n.check_keys({"targets", "angles", "mu", "cohesion", "radius", "speed", "dt"});
  stability::Impact base;
  base.radius = n.optional<double>("radius", base.radius);
  base.speed = n.optional<double>("speed", base.speed);
  base.dt = n.optional<double>("dt", base.dt);
  for (const YamlNode& target : n.at("targets").items())
    for (const double angle : n.required<std::vector<double>>("angles"))
      for (const double mu : n.required<std::vector<double>>("mu"))
        for (const bool cohesion : n.required<std::vector<bool>>("cohesion")) {
          stability::Impact im = base;
          im.target = target_of(target);
          im.angle = angle;
          im.mu = mu;
          im.cohesion = cohesion;
          out.add([&] { return stability::grazing_impact(im); });
        }
}

void beds(const YamlNode& n, Section& out) {
  n.check_keys({"resting_bed", "cohesive_pour"});
  const YamlNode rest = n.at("resting_bed");
  rest.check_keys({"layers", "fraction", "settle_time", "steps", "seed"});
  stability::RestingBed r;
  r.layers = rest.optional<int>("layers", r.layers);
  r.fraction = rest.optional<double>("fraction", r.fraction);
  r.settle_time = rest.optional<double>("settle_time", r.settle_time);
  r.steps = rest.optional<std::int64_t>("steps", r.steps);
  r.seed = rest.optional<unsigned>("seed", r.seed);
  out.add([&] { return stability::resting_bed(r); });
  const YamlNode pour = n.at("cohesive_pour");
  pour.check_keys({"layers", "kc_factor", "steps", "seed"});
  stability::CohesivePour c;
  c.layers = pour.optional<int>("layers", c.layers);
  c.kc_factor = pour.optional<double>("kc_factor", c.kc_factor);
  c.steps = pour.optional<std::int64_t>("steps", c.steps);
  c.seed = pour.optional<unsigned>("seed", c.seed);
  out.add([&] { return stability::cohesive_pour(c); });
}

void dashpots(const YamlNode& n, Section& out) {
  n.check_keys({"force", "restitution", "dt", "max_dashpot_rate"});
  stability::PushedBar base;
  base.force = n.optional<double>("force", base.force);
  base.restitution = n.optional<double>("restitution", base.restitution);
  const auto rates = n.optional<std::vector<double>>("max_dashpot_rate", {base.max_dashpot_rate});
  for (const double rate : rates)
    for (const double dt : n.required<std::vector<double>>("dt")) {
      stability::PushedBar push = base;
      push.dt = dt;
      push.max_dashpot_rate = rate;
      out.add([&] { return stability::pushed_bar(push); });
    }
}

// A wheel case: a scene (campaign/scene/scene_file.hpp) and the suite's own drop_gap.
struct WheelScene {
  std::string name;
  campaign::SceneFile scene;
  terra::SoilBed bed;
};
WheelScene wheel_scene(const YamlNode& c, const std::filesystem::path& cache, int threads) {
  c.check_keys({"name", "scene", "drop_gap"});
  WheelScene w{c.required<std::string>("name"), campaign::load_scene(c.at("scene")), {}};
  if (const auto gap = c.find("drop_gap")) w.scene.drive.drop_gap = gap->as<double>();
  w.bed = campaign::obtain_bed(w.scene, cache, threads, [](const std::string& line) { std::cerr << line << "\n"; });
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("The hard-case stability suite at the sizes of a suite file (studies/stability.yaml)");
  std::string file, section, cache = ".campaign/beds", scratch = "stability_scratch";
  app.add_option("suite", file, "suite file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--section", section, "impacts, beds, wheel, resume or dashpots")
      ->required()
      ->check(CLI::IsMember({"impacts", "beds", "wheel", "resume", "dashpots"}));
  app.add_option("--bed-cache", cache, "folder of cached soil beds (campaign's, one HDF5 file per bed key)");
  app.add_option("--scratch", scratch, "folder for the runs' series, snapshots and checkpoints");
  CLI11_PARSE(app, argc, argv);
  Section out;
  try {
    const campaign::YamlDoc doc = campaign::load_yaml_file(file);
    const YamlNode& root = doc.root();
    root.check_keys({"threads", "impacts", "beds", "dashpots", "wheel"});
    const int threads = root.optional<int>("threads", 2);
    std::filesystem::create_directories(scratch);
    std::cout << stability::markdown_header();
    if (section == "impacts") impacts(root.at("impacts"), out);
    if (section == "beds") beds(root.at("beds"), out);
    if (section == "dashpots") dashpots(root.at("dashpots"), out);
    if (section == "wheel" || section == "resume") {
      const std::vector<YamlNode> cases = root.at("wheel").items();
      if (cases.empty()) root.at("wheel").fail("no wheel cases");
      if (section == "wheel") {
        for (const YamlNode& c : cases) {
          const WheelScene w = wheel_scene(c, cache, threads);
          out.add([&] {
            return stability::wheel_case(w.name, w.bed, terra::make_wheel_spec(w.scene.wheel), w.scene.drive,
                                         threads, std::filesystem::path(scratch) / "series.h5");
          });
        }
      } else {  // the first case (the drop) stopped mid-impact and resumed, and with outputs on and off
        const WheelScene w = wheel_scene(cases.front(), cache, threads);
        const terra::WheelSpec spec = terra::make_wheel_spec(w.scene.wheel);
        out.add([&] { return stability::checkpoint_mid_impact(w.bed, spec, w.scene.drive, threads, scratch); });
        out.add([&] { return stability::output_invariance(w.bed, spec, w.scene.drive, threads, scratch); });
      }
    }
  } catch (const campaign::YamlError& e) {
    std::cerr << "stability_suite: " << e.what() << "\n";
    return 2;
  }
  double cpu = 0.0;
  int failed = 0;
  for (const stability::Outcome& o : out.outcomes) {
    cpu += o.cpu_seconds;
    failed += o.passed() ? 0 : 1;
  }
  std::cout << fmt::format("\n{} cases, {} failed, {:.0f} CPU s\n", out.outcomes.size(), failed, cpu);
  return failed == 0 ? 0 : 1;
}
