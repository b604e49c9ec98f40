// Integrity of everything cached: a bed, checkpoint, series or outcome file that is
// damaged, edited, truncated, of another run or of an older format is named, moved
// aside and rebuilt or rerun, never used; the scene a worker is given must be its run's.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli_runner.hpp"
#include "common/checksum.hpp"
#include "common/error.hpp"
#include "io/hdf5_file.hpp"
#include "run/outcome.hpp"
#include "scene/scene_file.hpp"
#include "store/campaign_store.hpp"
#include "terra/checkpoint_file.hpp"
#include "terra/time_series.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using test_cli::run;
using test_cli::write_file;

const char* kTinyScene = R"(experiment: slip_drive
wheel: {type: mer, member_scale: 3}
bed: {width: 0.2, length: 0.3, depth: 0.035, min_diameter: 0.008, max_diameter: 0.016, block_side: 0.05}
drive: {forward_speed: 0.05, slip: 0.3, rest: 0.1, ramp: 0.05, hold: 0.25, window: 0.2, dt: 6.0e-5}
)";

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(WHEELSOIL_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The window statistics run-one printed (the lines from "quantity" on, but the wall
// time's): what must not change.
std::string statistics(const std::string& out) {
  const auto at = out.find("quantity ");
  if (at == std::string::npos) return "";
  std::istringstream lines(out.substr(at, out.find("tracking:") - at));
  std::string kept;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("wall_per_sim_second", 0) != 0) kept += line + "\n";
  return kept;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

fs::path only_bed(const fs::path& beds) {
  for (const auto& e : fs::directory_iterator(beds))
    if (e.path().extension() == ".h5") return e.path();
  FAIL("no bed in " << beds);
  return {};
}

campaign::RunOutcome done_outcome(const std::string& id) {
  campaign::RunOutcome o;
  o.run_id = id;
  o.status = campaign::RunStatus::kDone;
  o.metrics["torque"]["mean"] = 3.25;
  return o;
}

}  // namespace

TEST_CASE("a cached bed that was edited, truncated or flipped is moved aside and built again", "[integrity]") {
  const fs::path dir = fresh("integrity_bed");
  const std::string scene = write_file("integrity_tiny.yaml", kTinyScene);
  const std::vector<std::string> args = {"run-one", scene, "-j", "1", "--out", (dir / "runs").string(),
                                         "--bed-cache", (dir / "beds").string()};
  const test_cli::Result first = run(args);
  INFO(first.out << first.err);
  REQUIRE((first.code == 0 || first.code == 4));
  const fs::path bed = only_bed(dir / "beds");
  const std::string genuine = read(bed);
  const auto edit_attribute = [&] {  // outside the old content hash: it gave a "done" run with other physics
    dem::io::Hdf5File::open_rw(bed).write_attribute("/", "material_density", 2650.0);
  };
  const auto truncate = [&] { fs::resize_file(bed, fs::file_size(bed) / 2); };
  const auto flip = [&] {
    std::string bytes = genuine;
    bytes[bytes.size() - 100] = static_cast<char>(bytes[bytes.size() - 100] ^ 0x10);
    write(bed, bytes);
  };
  int round = 0;
  for (const auto& [what, damage] : {std::pair<const char*, std::function<void()>>{"edited attribute", edit_attribute},
                                     {"truncated", truncate}, {"flipped byte", flip}}) {
    INFO(what);
    damage();
    const test_cli::Result again = run(args);
    INFO(again.out << again.err);
    CHECK(again.code == first.code);
    CHECK_THAT(again.out, Contains(bed.string()) && Contains("refused") && Contains("moved aside") &&
                              Contains("building it again"));
    CHECK(fs::exists(bed.string() + ".damaged." + std::to_string(++round)));
    CHECK(read(bed) != "");                               // built again, sealed
    CHECK(statistics(again.out) == statistics(first.out));  // the same bed, the same run
  }
}

TEST_CASE("an unreadable or edited checkpoint is moved aside and the run starts afresh, every time", "[integrity]") {
  const fs::path dir = fresh("integrity_checkpoint");
  const std::string scene = write_file("integrity_ckpt.yaml", kTinyScene);
  const std::vector<std::string> args = {"run-one", scene, "-j", "1", "--out", (dir / "runs").string(),
                                         "--bed-cache", (dir / "beds").string(), "--checkpoint-interval", "1000"};
  const test_cli::Result clean = run(args);
  REQUIRE((clean.code == 0 || clean.code == 4));
  const fs::path checkpoint = dir / "runs" / "integrity_ckpt" / "checkpoint.h5";
  for (int attempt = 1; attempt <= 2; ++attempt) {  // it failed its run on every retry
    write(checkpoint, "not an HDF5 file at all");
    const test_cli::Result r = run(args);
    INFO(r.out << r.err);
    CHECK(r.code == clean.code);
    CHECK_THAT(r.out, Contains("checkpoint refused") && Contains(checkpoint.string()) && Contains("moved aside"));
    CHECK(fs::exists(checkpoint.string() + ".damaged." + std::to_string(attempt)));
    CHECK(statistics(r.out) == statistics(clean.out));
  }
}

TEST_CASE("an edited checkpoint is refused, never resumed", "[integrity]") {
  const fs::path dir = fresh("integrity_edited_checkpoint");
  terra::LoadedCheckpoint dummy;  // an empty world's checkpoint: the seal covers it all the same
  const fs::path path = dir / "edited.h5";
  terra::write_checkpoint(path, dummy.world, "run x");
  CHECK_NOTHROW(terra::read_checkpoint(path, "run x"));
  dem::io::Hdf5File::open_rw(path).write_attribute("/", "time", 1.5);
  CHECK_THROWS_AS(terra::read_checkpoint(path, "run x"), terra::CheckpointError);
  CHECK_THROWS_WITH(terra::read_checkpoint(path, "run x"), Contains(path.string()) && Contains("damaged or edited"));
  fs::resize_file(path, fs::file_size(path) - 10);
  CHECK_THROWS_WITH(terra::read_checkpoint(path, "run x"), Contains("truncated"));
}

TEST_CASE("an outcome edited by hand, copied from another run or without a checksum is moved aside", "[integrity]") {
  const fs::path dir = fresh("integrity_outcome");
  const std::string id = "0123456789abcdef", other = "fedcba9876543210";
  const fs::path mine = dir / id / "outcome.yaml";
  fs::create_directories(mine.parent_path());
  campaign::write_outcome(mine, done_outcome(id));
  CHECK(campaign::read_outcome(mine).metrics["torque"]["mean"] == 3.25);

  // edited: a metric changed by hand
  std::string text = read(mine);
  text.replace(text.find("3.25"), 4, "9.99");
  write(mine, text);
  CHECK_THROWS_WITH(campaign::read_outcome(mine), Contains(mine.string()) && Contains("edited or damaged") &&
                                                      Contains("moved aside"));
  CHECK_FALSE(fs::exists(mine));
  CHECK(fs::exists(mine.string() + ".damaged.1"));

  // copied from another run's folder
  fs::create_directories(dir / other);
  campaign::write_outcome(dir / other / "outcome.yaml", done_outcome(other));
  fs::copy_file(dir / other / "outcome.yaml", mine);
  CHECK_THROWS_WITH(campaign::read_outcome(mine), Contains("the outcome of run " + other + ", not of run " + id));
  CHECK_THROWS_WITH(campaign::read_outcome(dir / other / "outcome.yaml", id), Contains("not of run " + id));

  // written before outcomes had a checksum: refused, the run runs again
  write(mine, "status: done\nmetrics: {torque: {mean: 3.25}}\n");
  CHECK_THROWS_WITH(campaign::read_outcome(mine), Contains("no checksum line"));
  // not YAML at all, but with a checksum that fits it
  const std::string body = "status: [done\n";
  write(mine, body + "checksum: " + wheelsoil::hex16(wheelsoil::fnv1a64(body)) + "\n");
  CHECK_THROWS_AS(campaign::read_outcome(mine), wheelsoil::IntegrityError);
}

TEST_CASE("a series that fails its checks is not stored, and the run keeps its metrics", "[integrity]") {
  const fs::path dir = fresh("integrity_series");
  const std::string id = "00000000000000aa";
  const fs::path series = dir / "runs" / id / "series.h5";
  fs::create_directories(series.parent_path());
  {
    terra::TimeSeriesOptions options;
    options.identity = id;
    terra::TimeSeriesWriter w(series, {{"time", "s", ""}, {"torque", "N m", ""}}, options);
    for (int i = 0; i < 50; ++i) w.append({0.01 * i, 1.0 + i});
  }
  CHECK(terra::read_time_series(series, "/series", id).rows() == 50);
  CHECK_THROWS_WITH(terra::read_time_series(series, "/series", "00000000000000bb"), Contains("not of run"));
  std::string bytes = read(series);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  write(series, bytes);
  CHECK_THROWS_AS(terra::read_time_series(series, "/series", id), wheelsoil::IntegrityError);

  // the coordinator's record: done with its metrics, the series named and moved aside
  const std::string study_file = write_file("integrity_series.yaml", std::string("study: integrity_series\nscene:\n") +
                                                                        "  experiment: slip_drive\n  wheel: {type: mer}\n"
                                                                        "  drive: {slip: 0.2}\n");
  auto store = campaign::CampaignStore::open(dir / "campaign.db");
  const campaign::Study study = campaign::load_study(study_file);
  store.register_study(study);
  campaign::RunOutcome o = done_outcome(study.runs[0].id);
  o.series_file = "series.h5";
  const fs::path run_dir = dir / "runs" / study.runs[0].id;
  fs::create_directories(run_dir);
  write(run_dir / "series.h5", bytes);
  campaign::write_outcome(run_dir / "outcome.yaml", o);
  store.record_outcome(study.runs[0].id, campaign::read_outcome(run_dir / "outcome.yaml"), 1.0);
  campaign::Statement q = store.db().prepare("SELECT status, error, series_file FROM runs WHERE id = ?");
  q.bind(1, study.runs[0].id);
  REQUIRE(q.step());
  CHECK(q.column_text(0) == "done");
  CHECK_THAT(q.column_text(1), Contains("series was refused") && Contains("moved aside"));
  CHECK(q.column_is_null(2));
  CHECK(fs::exists((run_dir / "series.h5").string() + ".damaged.1"));
}

TEST_CASE("a worker refuses a scene.yaml edited under its run id", "[integrity]") {
  const fs::path dir = fresh("integrity_scene");
  const std::string scene = write_file("integrity_scene.yaml", kTinyScene);
  const std::string id = campaign::run_id(campaign::load_scene_file(scene));
  std::string edited = kTinyScene;
  edited.replace(edited.find("slip: 0.3"), 9, "slip: 0.4");
  const std::string changed = write_file("integrity_scene_edited.yaml", edited);
  const test_cli::Result r = run({"worker", "run", changed, "--bed-cache", (dir / "beds").string(), "--run-dir",
                                  (dir / "run").string(), "--id", id});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(changed) && Contains("not " + id) && Contains("edited"));
  CHECK_FALSE(fs::exists(dir / "beds"));  // refused before anything was built
}
