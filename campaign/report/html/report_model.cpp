#include "report/html/report_model.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <thread>

#include "plot/figures.hpp"
#include "store/scheduler_jobs.hpp"

namespace campaign::html {

namespace {

constexpr int kSeriesSchema = 4;  // series_samples (store/schema.cpp)
constexpr std::size_t kLogLines = 20;  // of a failed run's log

double value(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

std::vector<std::string> last_lines(const std::filesystem::path& file, std::size_t count) {
  std::ifstream in(file);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    // a live progress line is rewritten with \r: keep what it last said
    if (const std::size_t cr = line.find_last_of('\r'); cr != std::string::npos) line.erase(0, cr + 1);
    lines.push_back(line.size() > 400 ? line.substr(0, 400) + " ..." : line);
    if (lines.size() > count) lines.pop_front();
  }
  return {lines.begin(), lines.end()};
}

RunRecord run_record(Statement& row) {
  RunRecord r;
  r.id = row.column_text(0);
  r.label = row.column_text(1);
  r.status = parse_run_status(row.column_text(2));
  r.error = row.column_text(3);
  r.attempts = static_cast<int>(row.column_int64(4));
  r.slip = value(row, 5);
  r.amplitude = value(row, 6);
  r.wavenumber = value(row, 7);
  r.drawbar_pull = {value(row, 8), value(row, 9)};
  r.torque = {value(row, 10), value(row, 11)};
  r.sinkage = {value(row, 12), value(row, 13)};
  r.held_slip = value(row, 14);
  r.tracking_ok = row.column_is_null(15) ? -1 : static_cast<int>(row.column_int64(15));
  r.tracking_message = row.column_text(16);
  r.wall_seconds = value(row, 17);
  r.cpu_seconds = value(row, 18);
  r.started_at = value(row, 19);
  r.finished_at = value(row, 20);
  r.host = row.column_text(21);
  r.engine_version = row.column_text(22);
  r.git_commit = row.column_text(23);
  r.threads = static_cast<int>(row.column_int64(24));
  r.simulated_time = value(row, 25);
  r.soil_particles = row.column_int64(26);
  r.wheel_members = row.column_int64(27);
  r.window_start = value(row, 28);
  r.window_end = value(row, 29);
  r.resumed_from_step = row.column_int64(30);
  r.effects = row.column_text(31);
  r.experiment = row.column_text(32);
  r.has_series = row.column_int64(33) != 0;
  r.job_id = row.column_text(34);
  return r;
}

std::vector<RunRecord> read_runs(SqliteDb& db, const ReportInputs& in) {
  // runs.job_id exists from schema 5 on (a schema-4 database opened read-only stays 4)
  const std::string job_id = has_scheduler_records(db) ? "COALESCE(r.job_id, '')" : "''";
  Statement q = db.prepare(
      "SELECT m.run_id, m.label, r.status, COALESCE(r.error, ''), r.attempts, v.slip, v.amplitude, v.wavenumber, "
      "v.drawbar_pull, v.drawbar_pull_se, v.torque, v.torque_se, v.sinkage, v.sinkage_se, v.held_slip, "
      "r.tracking_ok, COALESCE(r.tracking_message, ''), r.wall_seconds, "
      // a run recorded before CPU time was: its wall seconds times its threads (as accuracy-cost)
      "COALESCE(NULLIF(r.cpu_seconds, 0), r.wall_seconds * r.threads), r.started_at, r.finished_at, "
      "COALESCE(r.host, ''), COALESCE(r.engine_version, ''), COALESCE(r.git_commit, ''), COALESCE(r.threads, 0), "
      "r.simulated_time, COALESCE(r.soil_particles, 0), COALESCE(r.wheel_members, 0), r.window_start, r.window_end, "
      "COALESCE(r.resumed_from_step, 0), COALESCE(r.effects, ''), r.experiment, "
      "EXISTS (SELECT 1 FROM series_samples s WHERE s.run_id = r.id), " + job_id + " "
      "FROM study_runs m JOIN runs r ON r.id = m.run_id "
      "JOIN run_results v ON v.study = m.study AND v.preset = m.preset AND v.run_id = m.run_id "
      "WHERE m.study = ? AND m.preset = ? ORDER BY m.position");
  q.bind(1, in.study).bind(2, in.preset);
  Statement params = db.prepare("SELECT name, text FROM run_params WHERE run_id = ? ORDER BY name");
  std::vector<RunRecord> runs;
  for (Statement& row : q.rows()) {
    RunRecord r = run_record(row);
    params.reset();
    params.bind(1, r.id);
    for (Statement& p : params.rows()) r.params.emplace_back(p.column_text(0), p.column_text(1));
    r.log_file = in.work_dir / "runs" / r.id / "log.txt";
    if (r.status == RunStatus::kFailed || r.status == RunStatus::kInterrupted) r.log_tail = last_lines(r.log_file, kLogLines);
    runs.push_back(std::move(r));
  }
  return runs;
}

void read_projection(SqliteDb& db, ReportModel& m) {
  const CostModel model = measured_cost_model(db);
  m.cost_source = model.source;
  m.cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto statuses = run_statuses(db);
  for (const Study& preset : m.in.presets)
    if (PresetCost cost = preset_cost(preset, statuses, model); cost.done < cost.runs)
      m.projection.push_back(std::move(cost));
}

}  // namespace

ReportModel read_report_model(SqliteDb& db, const ReportInputs& in) {
  if (const int version = schema_version(db); version < kSeriesSchema)
    throw std::runtime_error(fmt::format("{} has schema version {}; campaign report reads version {} or later "
                                         "(a `campaign run` or `campaign plot` on it brings it up to date)",
                                         db.path(), version, kSeriesSchema));
  ReportModel m;
  m.in = in;
  m.db_path = db.path();
  m.generated_at = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  m.runs = read_runs(db, in);
  if (m.runs.empty())
    throw NoRuns(fmt::format("study {} preset {} has no runs in {} (campaign run it first)", in.study, in.preset,
                             db.path()));
  for (const RunRecord& r : m.runs) ++m.counts[r.status];
  Statement study = db.prepare("SELECT COALESCE(description, ''), file FROM studies WHERE name = ?");
  study.bind(1, in.study);
  if (study.step()) {
    m.description = study.column_text(0);
    m.file = study.column_text(1);
  }
  read_projection(db, m);
  // the tables of the figures that apply (plot/figures.hpp): a ladder's runs of one
  // profile differ in resolution, not in profile, so it has no percent-change table
  plot::PlotContext ctx{db, in.study, in.preset, {}, ""};
  m.rough = plot::applies_to_rough(ctx).empty();
  if (m.rough) try {
      m.percent_change = percent_change_grid(db, in.study, in.preset);
      m.spread = spread_table(db, in.study, in.preset);
    } catch (const std::runtime_error& e) {
      m.percent_change_error = e.what();
    }
  if (plot::applies_to_flat_sweep(ctx).empty()) m.slip_curve = slip_curve_rows(db, in.study, in.preset);
  m.ladder = plot::applies_to_ladder(ctx).empty();
  if (m.ladder) m.accuracy_cost = accuracy_cost_rows(db, in.study, in.preset);
  return m;
}

}  // namespace campaign::html
