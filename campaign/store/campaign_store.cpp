#include "store/campaign_store.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "store/database_file.hpp"
#include "store/schema.hpp"
#include "store/series_samples.hpp"

namespace campaign {

namespace {

double now_seconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// beds live in <work dir>/beds/<key>.h5: stored relative to the work dir, so it can move
std::string stored_bed_file(const std::string& file) {
  return (std::filesystem::path("beds") / std::filesystem::path(file).filename()).string();
}

std::vector<StoredRun> read_statuses(Statement& q) {
  std::vector<StoredRun> out;
  for (Statement& row : q.rows())
    out.push_back({row.column_text(0), row.column_text(1), parse_run_status(row.column_text(2)), row.column_text(3),
                   row.column_double(4), static_cast<int>(row.column_int64(5)), row.column_text(6),
                   row.column_text(7)});
  return out;
}

}  // namespace

std::string host_name() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

CampaignStore CampaignStore::open(const std::filesystem::path& path) {
  const std::span<const Migration> migrations = schema_migrations();
  check_database_for_writing(path, migrations.empty() ? 0 : migrations.back().version);  // refusals change nothing
  SqliteDb db = SqliteDb::open(path);
  migrate(db, migrations);
  return CampaignStore(std::move(db));
}

std::vector<StoredRun> CampaignStore::register_study(const Study& study) {
  Transaction t(db_);
  Statement s = db_.prepare(
      "INSERT INTO studies(name, file, description, registered_at) VALUES(?,?,?,?) "
      "ON CONFLICT(name) DO UPDATE SET file = excluded.file, description = excluded.description");
  s.bind(1, study.name).bind(2, study.file).bind(3, study.description).bind(4, now_seconds()).run();
  Statement run = db_.prepare(
      "INSERT INTO runs(id, experiment, bed_key, spec_json, key_text, status) VALUES(?,?,?,?,?,?) "
      "ON CONFLICT(id) DO NOTHING");
  Statement member = db_.prepare(
      "INSERT INTO study_runs(study, preset, run_id, label, position) VALUES(?,?,?,?,?) "
      "ON CONFLICT(study, preset, run_id) DO UPDATE SET label = excluded.label, position = excluded.position");
  Statement param = db_.prepare(
      "INSERT INTO run_params(run_id, name, value, text) VALUES(?,?,?,?) ON CONFLICT DO NOTHING");
  db_.prepare("DELETE FROM study_runs WHERE study = ? AND preset = ?").bind(1, study.name).bind(2, study.preset).run();
  int position = 0;
  for (const StudyRun& r : study.runs) {
    run.reset();
    run.bind(1, r.id).bind(2, terra::experiment_name(r.scene.drive.experiment)).bind(3, r.bed_key)
        .bind(4, spec_json(r.scene)).bind(5, run_key_text(r.scene)).bind(6, status_text(RunStatus::kPending)).run();
    member.reset();
    member.bind(1, study.name).bind(2, study.preset).bind(3, r.id).bind(4, r.label).bind(5, position++).run();
    for (const auto& [name, text] : physics_fields(r.scene)) {
      param.reset();
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      param.bind(1, r.id).bind(2, name);
      if (end != text.c_str() && *end == '\0') param.bind(3, v);
      else param.bind(3, nullptr);
      param.bind(4, text).run();
    }
  }
  t.commit();
  return statuses(study.name, study.preset);
}

std::vector<StoredRun> CampaignStore::statuses(const std::string& study, const std::string& preset) {
  Statement q = db_.prepare(
      "SELECT r.id, m.label, r.status, COALESCE(r.error, ''), COALESCE(r.wall_seconds, 0), r.attempts, "
      "COALESCE(r.executor, ''), COALESCE(r.job_id, '') "
      "FROM study_runs m JOIN runs r ON r.id = m.run_id WHERE m.study = ? AND m.preset = ? ORDER BY m.position");
  q.bind(1, study).bind(2, preset);
  return read_statuses(q);
}

void CampaignStore::record_bed(const std::string& key, const std::string& key_text, const std::string& file,
                               const terra::BedFigures& f) {
  db_.prepare(
         "INSERT INTO beds(key, key_text, file, particles, frozen, bulk_density, solid_fraction, coordination, "
         "build_seconds, recorded_at) VALUES(?,?,?,?,?,?,?,?,?,?) ON CONFLICT(key) DO UPDATE SET file = excluded.file")
      .bind(1, key).bind(2, key_text).bind(3, stored_bed_file(file)).bind(4, f.particles).bind(5, f.frozen)
      .bind(6, f.bulk_density).bind(7, f.solid_fraction).bind(8, f.coordination).bind(9, f.build_seconds)
      .bind(10, now_seconds()).run();
}

bool CampaignStore::has_bed(const std::string& key) {
  Statement q = db_.prepare("SELECT 1 FROM beds WHERE key = ?");
  q.bind(1, key);
  return q.step();
}

void CampaignStore::mark_started(const std::string& id, RunStatus status, int threads, const std::string& executor,
                                 const std::string& job_id) {
  Statement u = db_.prepare(
      "UPDATE runs SET status = ?, started_at = ?, host = ?, threads = ?, attempts = attempts + 1, error = NULL, "
      "executor = ?, job_id = ? WHERE id = ?");
  u.bind(1, status_text(status)).bind(2, now_seconds());
  // a scheduler's run: the node is known once the worker reports it in its outcome
  if (job_id.empty()) u.bind(3, host_name());
  else u.bind(3, nullptr);
  u.bind(4, threads).bind(5, executor);
  if (job_id.empty()) u.bind(6, nullptr);
  else u.bind(6, job_id);
  u.bind(7, id).run();
}

void CampaignStore::mark_running(const std::string& id) {
  db_.prepare("UPDATE runs SET status = ?, started_at = ? WHERE id = ? AND status = ?")
      .bind(1, status_text(RunStatus::kRunning)).bind(2, now_seconds()).bind(3, id)
      .bind(4, status_text(RunStatus::kQueued)).run();
}

void CampaignStore::record_outcome(const std::string& id, const RunOutcome& o, double attempt_wall) {
  // read before the transaction. A series that fails its checks does not lose the run
  // (its metrics come from the verified outcome): it is moved aside, the run is done
  // without samples, and its error column says why (plot and status name it).
  std::optional<SeriesSamples> samples;
  std::string series_problem;
  std::string stored_series;
  if (o.status == RunStatus::kDone && !o.series_file.empty()) {
    const std::filesystem::path file = o.read_from.empty() ? std::filesystem::path(o.series_file)
                                                           : o.read_from.parent_path() / o.series_file;
    stored_series = (std::filesystem::path("runs") / id / o.series_file).string();  // relative to the work dir
    try {
      samples = downsample(terra::read_time_series(file, "/series", id));
    } catch (const wheelsoil::Error& e) {
      series_problem = std::string("done, but its series was refused: ") + e.what();
      if (std::filesystem::exists(file)) series_problem += "; moved aside to " + wheelsoil::set_aside(file).string();
      stored_series.clear();
    }
  }
  Transaction t(db_);
  if (samples) store_series_samples(db_, id, *samples);
  db_.prepare("DELETE FROM metrics WHERE run_id = ?").bind(1, id).run();
  Statement m = db_.prepare("INSERT INTO metrics(run_id, quantity, statistic, value) VALUES(?,?,?,?)");
  for (const auto& [quantity, stats] : o.metrics)
    for (const auto& [statistic, value] : stats) {
      m.reset();
      m.bind(1, id).bind(2, quantity).bind(3, statistic);
      if (std::isfinite(value)) m.bind(4, value);
      else m.bind(4, nullptr);
      m.run();
    }
  const auto text_or_null = [](Statement& st, int k, const std::string& v) -> Statement& {
    return v.empty() ? st.bind(k, nullptr) : st.bind(k, v);
  };
  Statement u = db_.prepare(
      "UPDATE runs SET status = ?, error = ?, finished_at = ?, wall_seconds = COALESCE(wall_seconds, 0) + ?, "
      "cpu_seconds = COALESCE(cpu_seconds, 0) + ?, simulated_time = ?, threads = ?, host = ?, engine_version = ?, git_commit = ?, effects = ?, "
      "soil_particles = ?, wheel_members = ?, escaped_grains = ?, window_start = ?, window_end = ?, "
      "tracking_ok = ?, tracking_message = ?, resumed_from_step = ?, series_file = ? WHERE id = ?");
  u.bind(1, status_text(o.status));
  text_or_null(u, 2, series_problem.empty() ? o.error : series_problem);
  u.bind(3, now_seconds()).bind(4, attempt_wall).bind(5, o.cpu_seconds).bind(6, o.simulated_time).bind(7, o.threads);
  text_or_null(u, 8, o.host.empty() ? host_name() : o.host);
  text_or_null(u, 9, o.engine_version);
  text_or_null(u, 10, o.git_commit);
  u.bind(11, o.effects).bind(12, o.soil_particles).bind(13, o.wheel_members).bind(14, o.escaped_grains)
      .bind(15, o.window_start).bind(16, o.window_end).bind(17, o.tracking_ok ? 1 : 0).bind(18, o.tracking_message)
      .bind(19, o.resumed_from_step);
  text_or_null(u, 20, stored_series);
  u.bind(21, id).run();
  t.commit();
}

std::vector<std::string> runs_not_done(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(
      "SELECT r.id, m.label, r.status FROM study_runs m JOIN runs r ON r.id = m.run_id "
      "WHERE m.study = ? AND m.preset = ? AND r.status != ? ORDER BY m.position");
  q.bind(1, study).bind(2, preset).bind(3, status_text(RunStatus::kDone));
  std::vector<std::string> out;
  for (Statement& row : q.rows())
    out.push_back(fmt::format("{} ({}, {})", row.column_text(0), row.column_text(1), row.column_text(2)));
  return out;
}

void CampaignStore::record_failure(const std::string& id, RunStatus status, const std::string& error,
                                   double attempt_wall, double attempt_cpu) {
  db_.prepare("UPDATE runs SET status = ?, error = ?, finished_at = ?, wall_seconds = COALESCE(wall_seconds, 0) + ?, "
              "cpu_seconds = COALESCE(cpu_seconds, 0) + ? WHERE id = ?")
      .bind(1, status_text(status)).bind(2, error).bind(3, now_seconds()).bind(4, attempt_wall).bind(5, attempt_cpu).bind(6, id).run();
}

}  // namespace campaign
