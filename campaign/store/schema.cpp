#include "store/schema.hpp"

#include <array>
#include <string>

namespace campaign {

namespace {

constexpr std::string_view kTables = R"sql(
CREATE TABLE studies(
  name TEXT PRIMARY KEY, file TEXT NOT NULL, description TEXT, registered_at REAL);
CREATE TABLE runs(
  id TEXT PRIMARY KEY,              -- content hash of the physics fields (key_text)
  experiment TEXT NOT NULL,         -- slip_drive | digging | rough_drive
  bed_key TEXT NOT NULL,
  spec_json TEXT NOT NULL,          -- the physics fields as canonical JSON
  key_text TEXT NOT NULL,           -- exactly what the id hashes
  status TEXT NOT NULL CHECK(status IN ('pending','running','done','failed','interrupted')),
  error TEXT,
  attempts INTEGER NOT NULL DEFAULT 0,
  started_at REAL, finished_at REAL,  -- unix seconds
  wall_seconds REAL,                 -- summed over attempts (a resumed run's parts)
  simulated_time REAL, threads INTEGER, host TEXT, engine_version TEXT, git_commit TEXT,
  effects TEXT, soil_particles INTEGER, wheel_members INTEGER, escaped_grains INTEGER,
  window_start REAL, window_end REAL, tracking_ok INTEGER, tracking_message TEXT,
  resumed_from_step INTEGER, series_file TEXT);
CREATE TABLE study_runs(
  study TEXT NOT NULL REFERENCES studies(name), preset TEXT NOT NULL,
  run_id TEXT NOT NULL REFERENCES runs(id), label TEXT, position INTEGER,
  PRIMARY KEY(study, preset, run_id));
CREATE TABLE run_params(
  run_id TEXT NOT NULL REFERENCES runs(id), name TEXT NOT NULL, value REAL, text TEXT NOT NULL,
  PRIMARY KEY(run_id, name));
CREATE TABLE metrics(
  run_id TEXT NOT NULL REFERENCES runs(id), quantity TEXT NOT NULL, statistic TEXT NOT NULL, value REAL,
  PRIMARY KEY(run_id, quantity, statistic));
CREATE TABLE beds(
  key TEXT PRIMARY KEY, key_text TEXT NOT NULL, file TEXT NOT NULL, particles INTEGER, frozen INTEGER,
  bulk_density REAL, solid_fraction REAL, coordination REAL, build_seconds REAL, recorded_at REAL);
)sql";

// One row per run of a study with the paper's quantities side by side (schema 2).
constexpr std::string_view kRunResultsV2 = R"sql(
CREATE VIEW run_results AS
SELECT m.study, m.preset, m.label, r.id AS run_id, r.experiment, r.status,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'drive.slip') AS slip,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.amplitude') AS amplitude,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.wavenumber') AS wavenumber,
  MAX(CASE WHEN x.quantity = 'drawbar_pull' AND x.statistic = 'mean' THEN x.value END) AS drawbar_pull,
  MAX(CASE WHEN x.quantity = 'drawbar_pull' AND x.statistic = 'std_error' THEN x.value END) AS drawbar_pull_se,
  MAX(CASE WHEN x.quantity = 'torque' AND x.statistic = 'mean' THEN x.value END) AS torque,
  MAX(CASE WHEN x.quantity = 'torque' AND x.statistic = 'std_error' THEN x.value END) AS torque_se,
  MAX(CASE WHEN x.quantity = 'sinkage' AND x.statistic = 'mean' THEN x.value END) AS sinkage,
  MAX(CASE WHEN x.quantity = 'sinkage' AND x.statistic = 'std_error' THEN x.value END) AS sinkage_se,
  MAX(CASE WHEN x.quantity = 'slip' AND x.statistic = 'mean' THEN x.value END) AS held_slip,
  r.wall_seconds, r.simulated_time, r.soil_particles, r.wheel_members
FROM study_runs m JOIN runs r ON r.id = m.run_id LEFT JOIN metrics x ON x.run_id = r.id
GROUP BY m.study, m.preset, r.id;
)sql";

// The views over run_results, unchanged since schema 2.
constexpr std::string_view kComparisonViews = R"sql(
-- Rough minus flat, in percent of |flat| (PAPER.md §7), per study, preset and slip;
-- the standard error propagated from both means (first order, independent runs).
CREATE VIEW percent_change AS
SELECT r.study, r.preset, r.slip, r.amplitude, r.wavenumber,
  100.0 * (r.drawbar_pull - f.drawbar_pull) / ABS(f.drawbar_pull) AS drawbar_pull_pct,
  100.0 * SQRT(r.drawbar_pull_se * r.drawbar_pull_se
               + (r.drawbar_pull / f.drawbar_pull) * (r.drawbar_pull / f.drawbar_pull) * f.drawbar_pull_se * f.drawbar_pull_se)
        / ABS(f.drawbar_pull) AS drawbar_pull_pct_se,
  100.0 * (r.torque - f.torque) / ABS(f.torque) AS torque_pct,
  100.0 * SQRT(r.torque_se * r.torque_se
               + (r.torque / f.torque) * (r.torque / f.torque) * f.torque_se * f.torque_se)
        / ABS(f.torque) AS torque_pct_se,
  r.run_id, f.run_id AS flat_run_id
FROM run_results r JOIN run_results f
  ON f.study = r.study AND f.preset = r.preset AND f.slip = r.slip AND f.amplitude = 0
WHERE r.amplitude > 0 AND r.status = 'done' AND f.status = 'done';

-- Min, quartiles and max of drawbar pull and torque per run (PAPER.md Figs. 12a, 13a).
CREATE VIEW spreads AS
SELECT m.study, m.preset, m.label, r.id AS run_id,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'drive.slip') AS slip,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.amplitude') AS amplitude,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.wavenumber') AS wavenumber,
  x.quantity,
  MAX(CASE WHEN x.statistic = 'min' THEN x.value END) AS min,
  MAX(CASE WHEN x.statistic = 'p25' THEN x.value END) AS p25,
  MAX(CASE WHEN x.statistic = 'p50' THEN x.value END) AS median,
  MAX(CASE WHEN x.statistic = 'p75' THEN x.value END) AS p75,
  MAX(CASE WHEN x.statistic = 'max' THEN x.value END) AS max
FROM study_runs m JOIN runs r ON r.id = m.run_id JOIN metrics x ON x.run_id = r.id
WHERE r.status = 'done' AND x.quantity IN ('drawbar_pull', 'torque')
GROUP BY m.study, m.preset, r.id, x.quantity;
)sql";

// Each worker's CPU seconds (all threads), summed over attempts like wall_seconds:
// what a run costs whatever else the machine was doing (accuracy-cost tables).
constexpr std::string_view kCpuSecondsColumn = R"sql(
ALTER TABLE runs ADD COLUMN cpu_seconds REAL;
DROP VIEW run_results;)sql";
constexpr std::string_view kRunResultsV3 = R"sql(
CREATE VIEW run_results AS
SELECT m.study, m.preset, m.label, r.id AS run_id, r.experiment, r.status,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'drive.slip') AS slip,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.amplitude') AS amplitude,
  (SELECT value FROM run_params p WHERE p.run_id = r.id AND p.name = 'bed.wavenumber') AS wavenumber,
  MAX(CASE WHEN x.quantity = 'drawbar_pull' AND x.statistic = 'mean' THEN x.value END) AS drawbar_pull,
  MAX(CASE WHEN x.quantity = 'drawbar_pull' AND x.statistic = 'std_error' THEN x.value END) AS drawbar_pull_se,
  MAX(CASE WHEN x.quantity = 'torque' AND x.statistic = 'mean' THEN x.value END) AS torque,
  MAX(CASE WHEN x.quantity = 'torque' AND x.statistic = 'std_error' THEN x.value END) AS torque_se,
  MAX(CASE WHEN x.quantity = 'sinkage' AND x.statistic = 'mean' THEN x.value END) AS sinkage,
  MAX(CASE WHEN x.quantity = 'sinkage' AND x.statistic = 'std_error' THEN x.value END) AS sinkage_se,
  MAX(CASE WHEN x.quantity = 'slip' AND x.statistic = 'mean' THEN x.value END) AS held_slip,
  r.wall_seconds, r.cpu_seconds, r.simulated_time, r.soil_particles, r.wheel_members
FROM study_runs m JOIN runs r ON r.id = m.run_id LEFT JOIN metrics x ON x.run_id = r.id
GROUP BY m.study, m.preset, r.id;
)sql";

// Downsampled time series of done runs (store/series_samples.hpp), so figures of
// series come from the database alone: the HDF5 files stay in the work folder.
constexpr std::string_view kSeriesSamples = R"sql(
CREATE TABLE series_samples(
  run_id TEXT NOT NULL REFERENCES runs(id),
  row INTEGER NOT NULL,             -- 0, 1, ... in time order
  source_rows INTEGER NOT NULL,     -- how many rows of the run's series this one is the mean of
  time REAL, x REAL, z REAL, drawbar_pull REAL, torque REAL, sinkage REAL, slip REAL,
  PRIMARY KEY(run_id, row)) WITHOUT ROWID;  -- rows stored once, in key order
)sql";

// Runs held by a scheduler (campaign run --executor slurm): status 'queued', which
// executor has the run and its job id, and the jobs submitted. SQLite cannot widen a
// CHECK in place, so runs is rebuilt (its rows copied as they are) with the views over it.
constexpr std::string_view kSchedulerJobs = R"sql(
DROP VIEW percent_change;
DROP VIEW spreads;
DROP VIEW run_results;
-- the rows wait in a copy; the drop leaves the other tables' rows without their run,
-- which the foreign keys (deferred to the commit) accept until the new runs has them
PRAGMA defer_foreign_keys = ON;
CREATE TEMP TABLE runs_v4 AS SELECT * FROM runs;
DROP TABLE runs;
CREATE TABLE runs(
  id TEXT PRIMARY KEY, experiment TEXT NOT NULL, bed_key TEXT NOT NULL, spec_json TEXT NOT NULL,
  key_text TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('pending','queued','running','done','failed','interrupted')),
  error TEXT, attempts INTEGER NOT NULL DEFAULT 0, started_at REAL, finished_at REAL, wall_seconds REAL,
  simulated_time REAL, threads INTEGER, host TEXT, engine_version TEXT, git_commit TEXT,
  effects TEXT, soil_particles INTEGER, wheel_members INTEGER, escaped_grains INTEGER,
  window_start REAL, window_end REAL, tracking_ok INTEGER, tracking_message TEXT,
  resumed_from_step INTEGER, series_file TEXT, cpu_seconds REAL,
  executor TEXT,                    -- local | slurm: who has (or last had) the run
  job_id TEXT);                     -- the scheduler's id of the last attempt: '4711_3' (array 4711, task 3)
INSERT INTO runs(id, experiment, bed_key, spec_json, key_text, status, error, attempts, started_at,
  finished_at, wall_seconds, simulated_time, threads, host, engine_version, git_commit, effects,
  soil_particles, wheel_members, escaped_grains, window_start, window_end, tracking_ok, tracking_message,
  resumed_from_step, series_file, cpu_seconds, executor)
SELECT id, experiment, bed_key, spec_json, key_text, status, error, attempts, started_at,
  finished_at, wall_seconds, simulated_time, threads, host, engine_version, git_commit, effects,
  soil_particles, wheel_members, escaped_grains, window_start, window_end, tracking_ok, tracking_message,
  resumed_from_step, series_file, cpu_seconds, CASE WHEN attempts > 0 THEN 'local' END FROM temp.runs_v4;
DROP TABLE temp.runs_v4;
CREATE TABLE scheduler_jobs(
  job_id TEXT PRIMARY KEY,          -- the scheduler's id (an array's own id)
  executor TEXT NOT NULL,           -- slurm
  kind TEXT NOT NULL CHECK(kind IN ('bed','runs')),
  study TEXT NOT NULL, preset TEXT NOT NULL,
  bed_key TEXT,                     -- the bed a bed job builds
  name TEXT NOT NULL,               -- the job name the scheduler shows
  script TEXT NOT NULL,             -- the job script, relative to work_dir
  work_dir TEXT NOT NULL,
  tasks INTEGER NOT NULL,           -- 1 for a bed job
  submitted_at REAL NOT NULL,
  ended_at REAL);                   -- when it was last seen gone from the queue (NULL: queued or running)
)sql";

}  // namespace

std::span<const Migration> schema_migrations() {
  // shipped migrations keep their exact text; later ones reuse the view definitions
  static const std::string views = std::string(kRunResultsV2) + std::string(kComparisonViews);
  static const std::string cpu_seconds = std::string(kCpuSecondsColumn) + std::string(kRunResultsV3);
  static const std::string scheduler_jobs =
      std::string(kSchedulerJobs) + std::string(kRunResultsV3) + std::string(kComparisonViews);
  static const std::array kMigrations{
      Migration{1, kTables},
      Migration{2, views},
      Migration{3, cpu_seconds},
      Migration{4, kSeriesSamples},
      Migration{5, scheduler_jobs},
  };
  return kMigrations;
}

}  // namespace campaign
