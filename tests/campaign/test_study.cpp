// Study files: the paper's matrices expand to 63, 7 and 1 runs; run ids hash the
// physics and nothing else; quantities take units; every broken study names its
// file, line and key.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "cli_runner.hpp"
#include "run/cost_model.hpp"
#include "study/study.hpp"
#include "study/units.hpp"

using Catch::Matchers::Contains;
using campaign::load_study;

namespace {

std::string studies(const std::string& name) { return std::string(WHEELSOIL_SOURCE_DIR) + "/studies/" + name; }

using test_cli::write_file;

const char* kBase = R"(study: tiny
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
  drive: {slip: 0.3, hold: 3 s}
)";

}  // namespace

TEST_CASE("the paper's studies expand to 63, 7 and 1 runs in every preset", "[study]") {
  for (const std::string preset : {"paper", "default", "smoke"}) {
    const campaign::Study rough = load_study(studies("rough_terrain.yaml"), preset);
    CHECK(rough.runs.size() == 63);
    CHECK(rough.merged_duplicates == 0);
    // 20 profiles + 1 flat bed, each shared by its 3 slips
    CHECK(campaign::study_beds(rough).size() == 21);
    CHECK(load_study(studies("smooth_slip_sweep.yaml"), preset).runs.size() == 7);
    CHECK(campaign::study_beds(load_study(studies("smooth_slip_sweep.yaml"), preset)).size() == 1);
    CHECK(load_study(studies("wheel_digging.yaml"), preset).runs.size() == 1);
  }
  const campaign::Study d = load_study(studies("rough_terrain.yaml"));
  CHECK(d.preset == "default");
  CHECK(d.presets == std::vector<std::string>{"table6", "paper", "fine", "default", "smoke"});
  CHECK(load_study(studies("rough_terrain.yaml"), std::string("table6")).runs.size() == 63);
  // fine: the ladder's 1.5x level in the paper's depth (grain_scale and dt_fraction resolved)
  const campaign::Study fine = load_study(studies("rough_terrain.yaml"), std::string("fine"));
  CHECK(fine.runs.size() == 63);
  CHECK(campaign::study_beds(fine).size() == 21);
  CHECK(fine.runs[0].scene.block.min_diameter == 0.006);
  CHECK(fine.runs[0].scene.bed.depth == 0.15);
  CHECK(fine.runs[0].scene.drive.dt == Approx(4.49e-5).epsilon(1e-3));
  // the accuracy-cost ladder: 8 levels of each of its 2 scenes, the finest on two
  // two-resolution beds, and on two more on the flat scene (a thicker layer, a finer base)
  CHECK(load_study(studies("accuracy_cost.yaml")).runs.size() == 22);
}

TEST_CASE("the table6 preset holds Table 6's values exactly", "[study]") {
  const campaign::Study s = load_study(studies("rough_terrain.yaml"), std::string("table6"));
  std::set<double> amplitudes, wavenumbers, slips;
  for (const auto& r : s.runs) {
    amplitudes.insert(r.scene.bed.profile.amplitude);
    wavenumbers.insert(r.scene.bed.profile.wavenumber);
    slips.insert(r.scene.drive.slip);
    CHECK(r.scene.bed.width == 0.3);
    CHECK(r.scene.bed.length == 2.5);
    CHECK(r.scene.bed.depth == 0.15);
    CHECK(r.scene.drive.forward_speed == 0.1);
    CHECK(r.scene.drive.dt == 3e-5);
    CHECK(r.scene.wheel.mass == 8.155);
    CHECK(r.scene.wheel_type == "mer");
    CHECK(r.scene.drive.rest_time + r.scene.drive.ramp_time + r.scene.drive.hold_time == Approx(20.0));
  }
  CHECK(amplitudes == std::set<double>{0.0, 6.5e-3, 9.75e-3, 13e-3, 16.25e-3, 19.5e-3});
  CHECK(wavenumbers == std::set<double>{0.0, 16.1, 32.2, 48.3, 64.4});
  CHECK(slips == std::set<double>{0.05, 0.30, 0.55});
}

TEST_CASE("the paper preset is the accuracy-cost ladder's finest level: its two scenes are two of its runs",
          "[study]") {
  const campaign::Study paper = load_study(studies("rough_terrain.yaml"), std::string("paper"));
  std::set<std::string> ids;
  for (const auto& r : paper.runs) {
    ids.insert(r.id);
    CHECK(r.scene.block.min_diameter == 0.004);
    CHECK(r.scene.block.max_diameter == 0.008);
    CHECK(r.scene.wheel.member_scale == 1.0);
    CHECK(r.scene.bed.depth == 0.15);
    CHECK(r.scene.bed.width == 0.3);
    CHECK(r.scene.bed.fine_layer == 0.0);
    CHECK(r.scene.drive.dt == Approx(2.99e-5).epsilon(1e-3));
  }
  // the ladder's one-resolution runs at the paper's grains and depth
  int finest = 0;
  for (const auto& r : load_study(studies("accuracy_cost.yaml")).runs) {
    if (r.scene.block.min_diameter != 0.004 || r.scene.bed.depth != 0.15 || r.scene.bed.fine_layer != 0.0) continue;
    ++finest;
    INFO("ladder run " << r.id);
    CHECK(ids.count(r.id) == 1);
  }
  CHECK(finest == 2);
}

TEST_CASE("run ids hash the physics fields and survive a resolved round trip", "[study]") {
  const campaign::Study s = load_study(studies("rough_terrain.yaml"), std::string("default"));
  std::set<std::string> ids;
  for (const auto& r : s.runs) ids.insert(r.id);
  CHECK(ids.size() == 63);  // every run differs in amplitude, wavenumber or slip
  for (const auto& r : s.runs) {
    // the resolved scene file the worker reads gives the same id
    const std::string path = write_file("resolved.yaml", campaign::resolved_scene_yaml(r.scene));
    CHECK(campaign::run_id(campaign::load_scene_file(path)) == r.id);
  }
  SECTION("ids of the committed results stay what they were (results/campaign.db)") {
    // keys added since (fidelity knobs, early stop, sleeping) enter an id only when set;
    // a new engine version changes every id on purpose (it is in the bed key)
    const auto id_of = [](const std::string& study, const std::string& label) {
      for (const auto& r : load_study(studies(study), std::string("default")).runs)
        if (r.label == label) return r.id;
      return std::string("no run '") + label + "'";
    };
    CHECK(id_of("rough_terrain.yaml", "drive.slip=0.30") == "b23af259e1c4902d");
    CHECK(id_of("smooth_slip_sweep.yaml", "drive.slip=0.275") == "256aedb9318647a7");
    CHECK(load_study(studies("wheel_digging.yaml"), std::string("default")).runs.at(0).id == "cd0b927d9fee745b");
  }
  SECTION("outputs do not change an id, an amplitude does") {
    const std::string a = write_file("a.yaml", std::string(kBase) + "  # outputs only\n");
    const std::string b = write_file("b.yaml", std::string(kBase) + "matrix: {set: {outputs.series: false}}\n");
    const std::string c = write_file("c.yaml", std::string(kBase) + "matrix: {set: {bed.amplitude: 6.5 mm, bed.wavenumber: 32.2}}\n");
    const std::string c2 = write_file("c2.yaml", std::string(kBase) + "matrix: {set: {bed.amplitude: 0.0065, bed.wavenumber: 32.2 rad/m}}\n");
    const std::string id_a = load_study(a).runs.at(0).id;
    CHECK(load_study(b).runs.at(0).id == id_a);
    CHECK(load_study(c).runs.at(0).id != id_a);
    CHECK(load_study(c2).runs.at(0).id == load_study(c).runs.at(0).id);  // units resolve to the same SI value
    // threads and folders are not scene fields at all
    CHECK_THAT(campaign::run_key_text(load_study(a).runs.at(0).scene), !Contains("thread") && !Contains("dir"));
  }
  SECTION("sleeping soil enters the id only when enabled, so earlier ids stay valid") {
    const std::string off = write_file("off.yaml", std::string(kBase) + "  sleep: {enabled: false, still_time: 0.2 s}\n");
    const std::string on = write_file("on.yaml", std::string(kBase) + "  sleep: {enabled: true}\n");
    const std::string on2 = write_file("on2.yaml", std::string(kBase) + "matrix: {set: {sleep.enabled: true, sleep.still_time: 200 ms}}\n");
    const campaign::Study base = load_study(write_file("base.yaml", kBase));
    CHECK(load_study(off).runs.at(0).id == base.runs.at(0).id);
    CHECK_THAT(campaign::run_key_text(base.runs.at(0).scene), !Contains("sleep"));
    const campaign::Study study_on = load_study(on), study_on2 = load_study(on2);
    const campaign::SceneFile& s_on = study_on.runs.at(0).scene;
    CHECK(s_on.drive.sleeping.enabled);
    CHECK_THAT(campaign::run_key_text(s_on), Contains("sleep.enabled=true"));
    CHECK(study_on.runs.at(0).id != base.runs.at(0).id);
    // a drive starts on a settled bed unless told otherwise, and that is part of the id
    CHECK(s_on.drive.sleeping.settled_start);
    CHECK_THAT(campaign::run_key_text(s_on), Contains("sleep.settled_start=true"));
    const campaign::Study unsettled = load_study(
        write_file("unsettled.yaml", std::string(kBase) + "  sleep: {enabled: true, settled_start: false}\n"));
    CHECK(!unsettled.runs.at(0).scene.drive.sleeping.settled_start);
    CHECK(unsettled.runs.at(0).id != study_on.runs.at(0).id);
    const campaign::SceneFile& s_on2 = study_on2.runs.at(0).scene;
    CHECK(s_on2.drive.sleeping.still_time == 0.2);
    CHECK(study_on2.runs.at(0).id != study_on.runs.at(0).id);
    const std::string path = write_file("resolved_on.yaml", campaign::resolved_scene_yaml(s_on2));
    CHECK(campaign::run_id(campaign::load_scene_file(path)) == study_on2.runs.at(0).id);
    CHECK_THROWS_WITH(load_study(write_file("bad.yaml", std::string(kBase) + "  sleep: {enabled: true, nap: 1}\n")),
                      Contains("nap"));
  }
  SECTION("the load-bulb wake region enters the id only when chosen, and is checked") {
    const auto scene_of = [](const std::string& name, const std::string& sleep) {
      return load_study(write_file(name, std::string(kBase) + "  sleep: " + sleep + "\n")).runs.at(0);
    };
    const auto box = scene_of("box.yaml", "{enabled: true}");
    CHECK(scene_of("box2.yaml", "{enabled: true, wake_region: box}").id == box.id);
    CHECK(box.scene.drive.sleeping.wake_region == dem::WakeRegion::kBox);
    CHECK_THAT(campaign::run_key_text(box.scene), !Contains("wake_region") && !Contains("bulb"));
    const auto bulb = scene_of("bulb.yaml", "{enabled: true, wake_region: load_bulb}");
    CHECK(bulb.scene.drive.sleeping.wake_region == dem::WakeRegion::kLoadBulb);
    CHECK(bulb.id != box.id);
    CHECK_THAT(campaign::run_key_text(bulb.scene), Contains("sleep.wake_region=load_bulb"));
    const auto tenth = scene_of("tenth.yaml", "{enabled: true, wake_region: load_bulb, bulb_stress_fraction: 20 %}");
    CHECK(tenth.scene.drive.sleeping.bulb_stress_fraction == Approx(0.2));
    CHECK(tenth.id != bulb.id);
    const std::string path = write_file("resolved_bulb.yaml", campaign::resolved_scene_yaml(tenth.scene));
    CHECK(campaign::run_id(campaign::load_scene_file(path)) == tenth.id);
    CHECK_THROWS_WITH(scene_of("bad_region.yaml", "{enabled: true, wake_region: sphere}"),
                      Contains("bad_region.yaml") && Contains("wake_region") && Contains("box or load_bulb"));
    CHECK_THROWS_WITH(scene_of("bad_fraction.yaml", "{enabled: true, wake_region: load_bulb, bulb_stress_fraction: 1.5}"),
                      Contains("bulb_stress_fraction") && Contains("(0, 1)"));
    CHECK_THROWS_WITH(scene_of("box_fraction.yaml", "{enabled: true, bulb_stress_fraction: 0.1}"),
                      Contains("load_bulb only"));
  }
}

TEST_CASE("product, zip, rows, set and exclude combine as documented", "[study]") {
  const std::string path = write_file("matrix.yaml", std::string(kBase) + R"(matrix:
  - product: {bed.amplitude: [5 mm, 10 mm], drive.slip: [0.1, 0.2, 0.3]}
    set: {bed.wavenumber: 32.2 rad/m}
    exclude: [{bed.amplitude: 0.005, drive.slip: 0.2}]
  - zip: {bed.amplitude: [4 mm, 8 mm], bed.wavenumber: [16.1, 64.4]}
    rows: [{drive.slip: 0.1}, {drive.slip: 0.5}]
  - rows: [{drive.slip: 0.3}]
exclude: [{drive.slip: 0.5, bed.amplitude: 8 mm, bed.wavenumber: 64.4}]
)");
  const campaign::Study s = load_study(path);
  for (const auto& r : s.runs) UNSCOPED_INFO(r.label << " " << r.scene.bed.profile.amplitude << " " << r.scene.bed.profile.wavenumber << " " << r.scene.drive.slip);
  // 6 - 1 excluded; 2 zipped x 2 rows - 1 excluded; 1 flat row
  REQUIRE(s.runs.size() == 5 + 3 + 1);
  CHECK(s.runs[0].label == "bed.amplitude=5 mm drive.slip=0.1");
  CHECK(s.runs[1].scene.drive.slip == 0.3);  // 0.2 excluded for 5 mm
  CHECK(s.runs[5].scene.bed.profile.wavenumber == 16.1);
  CHECK(s.runs[5].scene.bed.profile.amplitude == 0.004);
  CHECK(s.runs[8].scene.bed.profile.flat());
}

TEST_CASE("exclude matches the values a run sets, not what a flat bed zeroes", "[study]") {
  const std::string path = write_file("exclude.yaml", std::string(kBase) + R"(matrix:
  - product: {bed.amplitude: [5 mm, 10 mm], drive.slip: [0.1, 0.3]}
    set: {bed.wavenumber: 32.2 rad/m}
  - product: {drive.slip: [0.1, 0.3]}
exclude: [{bed.amplitude: 0.005, drive.slip: 30 %}, {bed.wavenumber: 32.2, drive.slip: 0.1}]
)");
  const campaign::Study s = load_study(path);
  // rough: 4 - (5 mm, 0.3) - (both amplitudes at 0.1: their wavenumber is 32.2) = 1; flat: both stay
  REQUIRE(s.runs.size() == 3);
  CHECK(s.runs[0].scene.bed.profile.amplitude == 0.01);
  CHECK(s.runs[0].scene.drive.slip == 0.3);
  CHECK(s.runs[1].scene.bed.profile.flat());
  CHECK(s.runs[2].scene.bed.profile.flat());
}

TEST_CASE("derived values: periods set the window and hold, length auto fits the travel", "[study]") {
  const std::string path = write_file("derived.yaml", R"(scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: auto, depth: 0.04 m, amplitude: 10 mm, wavenumber: 32.2 rad/m}
  drive: {slip: 0.3, periods: 2, lead_in: 0.5 s, rest: 0.2 s, ramp: 0.3 s}
)");
  const campaign::SceneFile s = load_study(path).runs.at(0).scene;
  const double period_time = 2 * M_PI / 32.2 / 0.1;
  CHECK(s.drive.window == Approx(2 * period_time).epsilon(1e-12));
  CHECK(s.drive.hold_time == Approx(0.5 + 2 * period_time).epsilon(1e-12));
  const double travel = 0.1 * (0.15 + s.drive.hold_time);
  CHECK(s.bed.length > travel + 2 * 0.13);
  CHECK(s.bed.length < travel + 2 * 0.13 + 0.1);
  CHECK(terra::averaging_window(s.drive, s.bed.profile).second -
            terra::averaging_window(s.drive, s.bed.profile).first ==
        Approx(2 * period_time));
}

TEST_CASE("fidelity knobs: grain_scale sizes the grains, dt_fraction the step", "[study]") {
  const std::string scaled = write_file("scaled.yaml", std::string(kBase) + R"(matrix:
  - rows: [{bed.grain_scale: 2.5, drive.dt_fraction: 0.45}]
  - rows: [{bed.min_diameter: 10 mm, bed.max_diameter: 20 mm, bed.block_side: 62.5 mm, drive.dt_fraction: 0.45}]
)");
  const campaign::Study study = load_study(scaled);
  REQUIRE(study.runs.size() == 1);  // 2.5 x the paper's grains is what the second row writes: one run
  const campaign::SceneFile& s = study.runs[0].scene;
  CHECK(s.block.min_diameter == 0.01);
  CHECK(s.block.max_diameter == 0.02);
  CHECK(s.block.side == 0.0625);
  // T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) (PAPER.md §1), paper soil: 2300 kg/m3, 24 MPa, 0.3
  const double rayleigh = M_PI * 0.005 * std::sqrt(2300.0 / 0.024e9) / (0.1631 * 0.3 + 0.8766);
  CHECK(s.drive.dt == Approx(0.45 * rayleigh).epsilon(1e-11));
  // at the paper's grains 0.45 is the paper's 3e-5 s, to the 0.3 % it rounded away
  const campaign::SceneFile paper =
      load_study(write_file("paper_dt.yaml", std::string(kBase) + "matrix: {rows: [{drive.dt_fraction: 0.45}]}\n"))
          .runs[0].scene;
  CHECK(paper.drive.dt == Approx(3e-5).epsilon(0.004));

  // shear_modulus_scale: G and the laws' Hertz coefficients with it, and dt through T_R ~ 1/sqrt(G)
  const std::string soft_file = write_file("soft.yaml", std::string(kBase) + R"(matrix:
  - rows: [{bed.shear_modulus_scale: 0.3333333333333, drive.dt_fraction: 0.45, drive.target_pull_error: 0.5 N}]
)");
  const campaign::SceneFile soft = load_study(soft_file).runs.at(0).scene;
  CHECK(soft.block.material.shear_modulus == Approx(8e6).epsilon(1e-12));
  CHECK(soft.block.law.kn == Approx(45.71e6 * 0.3333333333333).epsilon(1e-15));
  CHECK(soft.drive.soil_soil.kt == Approx(56.47e6 * 0.3333333333333).epsilon(1e-15));
  CHECK(soft.drive.wheel_soil.kn == soft.block.law.kn);
  CHECK(soft.drive.dt == Approx(paper.drive.dt * std::sqrt(3.0)).epsilon(1e-11));
  CHECK(soft.drive.target_pull_error == 0.5);
  // what the worker reads back is the same scene, to the last bit of every law
  const campaign::SceneFile again =
      campaign::load_scene_file(write_file("soft_resolved.yaml", campaign::resolved_scene_yaml(soft)));
  CHECK(campaign::run_key_text(again) == campaign::run_key_text(soft));

  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"matrix: {rows: [{bed.grain_scale: 2, bed.min_diameter: 8 mm}]}\n", "min_diameter or grain_scale, not both"},
           {"matrix: {rows: [{drive.dt_fraction: 0.45, drive.dt: 3e-5}]}\n", "dt or dt_fraction, not both"},
           {"matrix: {rows: [{drive.dt_fraction: 0.8}]}\n", "must be in (0, 0.5]"},
           {"matrix: {rows: [{drive.target_pull_error: 0.5 N m}]}\n", "a force in N"},
           {"matrix: {rows: [{drive.target_torque_error: -1 N m}]}\n", "must not be negative"}}) {
    INFO(text);
    CHECK_THROWS_WITH(load_study(write_file("knobs.yaml", std::string(kBase) + text)),
                      Contains("knobs.yaml:7:") && Contains(message));
  }
}

TEST_CASE("two resolutions: bed.fine_layer on a base of coarse_scale times the grains", "[study]") {
  const std::string base = R"(study: layered
scene:
  experiment: slip_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.15 m, amplitude: 5 mm, wavenumber: 30 rad/m}
  drive: {slip: 0.3, hold: 3 s}
)";
  const auto scenes = load_study(write_file("layered.yaml", base + R"(matrix:
  - rows: [{}, {bed.fine_layer: 40 mm}, {bed.fine_layer: 40 mm, bed.coarse_scale: 3}]
)")).runs;
  REQUIRE(scenes.size() == 3);
  const campaign::SceneFile &one = scenes[0].scene, &two = scenes[1].scene, &three = scenes[2].scene;
  // one resolution: no layer field, so every id from before the key stays valid
  CHECK_THAT(campaign::run_key_text(one), !Contains("fine_layer") && !Contains("coarse_scale") && !Contains("base."));
  CHECK_FALSE(one.block.base.enabled());
  CHECK(one.block.side == 0.025);
  // two: coarse_scale 2 unless given, a block of a few coarse grains, the top layer sized
  // for the fine layer, the profile's peak-to-peak and one grain above the crests
  CHECK(two.block.base.scale == 2.0);
  CHECK(three.block.base.scale == 3.0);
  CHECK(two.block.side == 0.05);
  CHECK(three.block.side == Approx(0.075).epsilon(1e-15));
  CHECK(two.block.base.top_height == Approx(0.04 + 0.01 + 0.008).epsilon(1e-14));
  CHECK_THAT(campaign::run_key_text(two), Contains("bed.fine_layer=0.04") && Contains("bed.coarse_scale=2\n"));
  CHECK(std::set<std::string>{scenes[0].id, scenes[1].id, scenes[2].id}.size() == 3);
  // the plan counts both layers: fewer spheres under a coarser base
  CHECK(campaign::estimated_spheres(two) < 0.6 * campaign::estimated_spheres(one));
  CHECK(campaign::estimated_spheres(three) < campaign::estimated_spheres(two));
  const campaign::SceneFile again =
      campaign::load_scene_file(write_file("layered_resolved.yaml", campaign::resolved_scene_yaml(three)));
  CHECK(campaign::run_key_text(again) == campaign::run_key_text(three));

  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"matrix: {rows: [{bed.coarse_scale: 2}]}\n", "a coarse base needs bed.fine_layer"},
           {"matrix: {rows: [{bed.fine_layer: -1 mm}]}\n", "must not be negative"},
           {"matrix: {rows: [{bed.fine_layer: 40 mm, bed.coarse_scale: 5}]}\n", "bed.coarse_scale"},
           {"matrix: {rows: [{bed.fine_layer: 120 mm}]}\n", "not one coarse grain"}}) {
    INFO(text);
    CHECK_THROWS_WITH(load_study(write_file("layers.yaml", base + text)), Contains("layers.yaml:") && Contains(message));
  }
}

TEST_CASE("quantities: SI numbers or a unit of the key's dimension", "[study][units]") {
  const auto doc = campaign::load_yaml_string("{a: 6.5 mm, b: 0.3 rad/s, c: 5 kPa, d: 12, e: 5 %, f: 2 rpm}", "u.yaml");
  using campaign::Dimension;
  const auto& r = doc.root();
  CHECK(campaign::quantity(r.at("a"), Dimension::kLength) == Approx(6.5e-3).epsilon(1e-15));
  CHECK(campaign::quantity(r.at("b"), Dimension::kAngularSpeed) == 0.3);
  CHECK(campaign::quantity(r.at("c"), Dimension::kPressure) == 5000.0);
  CHECK(campaign::quantity(r.at("d"), Dimension::kLength) == 12.0);
  CHECK(campaign::quantity(r.at("e"), Dimension::kNone) == Approx(0.05));
  CHECK(campaign::quantity(r.at("f"), Dimension::kAngularSpeed) == Approx(2 * 2 * M_PI / 60));
  // a unit is a power of ten applied to the text, so values equal their SI literals bit for bit
  const auto more = campaign::load_yaml_string(
      "{a: 1.1 cm, b: +0.3, c: -0 mm, d: 6.5mm, e: 1e-3 m, f: 2.5E+1 mm, g: '\t7 ms'}", "v.yaml");
  const auto& m = more.root();
  CHECK(campaign::quantity(m.at("a"), Dimension::kLength) == 0.011);
  CHECK(campaign::quantity(m.at("b"), Dimension::kNone) == 0.3);
  CHECK(std::signbit(campaign::quantity(m.at("c"), Dimension::kLength)) == false);
  CHECK(campaign::quantity(m.at("d"), Dimension::kLength) == 0.0065);
  CHECK(campaign::quantity(m.at("e"), Dimension::kLength) == 0.001);
  CHECK(campaign::quantity(m.at("f"), Dimension::kLength) == 0.025);
  CHECK(campaign::quantity(m.at("g"), Dimension::kTime) == 0.007);
  CHECK_THROWS_WITH(campaign::quantity(r.at("a"), Dimension::kTime),
                    Contains("u.yaml:1:5") && Contains("key 'a'") && Contains("unit 'mm' is not right here"));
}

TEST_CASE("broken studies name the file, line and key", "[study][errors]") {
  struct Broken {
    const char* what;
    std::string text;
    std::vector<std::string> expected;
  };
  const std::string base(kBase);
  const std::vector<Broken> cases = {
      {"unknown unit", base + "matrix: {product: {bed.amplitude: [6.5 mmm]}}\n",
       {":7:36:", "key 'bed.amplitude'", "unknown unit 'mmm'"}},
      {"wrong dimension", base + "matrix: {product: {bed.amplitude: [6.5 s]}}\n",
       {":7:36:", "unit 's' is not right here", "a length"}},
      {"unknown matrix key", base + "matrix: {product: {bed.amplitud: [1 mm]}}\n",
       {":7:20:", "'bed.amplitud' is not a scene value"}},
      {"unknown scene key", "scene:\n  experiment: rough_drive\n  wheel: {type: mer, size: 3}\n  drive: {slip: 0.3}\n",
       {":3:28:", "'wheel.size' is not a scene value"}},
      {"unknown top-level key", base + "matrx: {}\n", {":7:1:", "unknown key 'matrx'"}},
      {"unknown preset key", base + "presets: {fast: {drive: {speed: 1}}}\n",
       {":7:33:", "'drive.speed' is not a scene value"}},
      {"zip lengths", base + "matrix: {zip: {drive.slip: [0.1, 0.2], bed.seed: [1]}}\n",
       {":7:", "zip lists must have equal lengths"}},
      {"not a number", base + "matrix: {product: {drive.slip: [fast]}}\n", {":7:33:", "key 'drive.slip'", "got 'fast'"}},
      {"default preset missing", base + "default_preset: quick\npresets: {slow: {}}\n",
       {":7:17:", "no preset 'quick'", "presets: slow"}},
      {"slip out of range", base + "matrix: {rows: [{drive.slip: 1.2}]}\n", {":7:30:", "slip must be below 1"}},
  };
  for (const Broken& b : cases) {
    INFO(b.what);
    const std::string path = write_file("broken.yaml", b.text);
    try {
      (void)load_study(path);
      FAIL("accepted a broken study");
    } catch (const campaign::YamlError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK_THAT(what, Contains("broken.yaml"));
      for (const auto& x : b.expected) CHECK_THAT(what, Contains(x));
    }
  }
  CHECK_THROWS_WITH(load_study(studies("wheel_digging.yaml"), std::string("fastest")),
                    Contains("no preset 'fastest'") && Contains("paper, default, smoke"));
}
