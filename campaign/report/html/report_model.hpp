#pragma once
// What a study report shows, read from the database alone (and the study file's presets
// for the cost projection): the study, every run of its preset with its status, means,
// tracking and cost, and the paper's tables as `campaign export` computes them.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "report/accuracy_cost.hpp"
#include "run/cost_model.hpp"
#include "run/run_status.hpp"
#include "report/paper_tables.hpp"
#include "store/sqlite_db.hpp"
#include "study/study.hpp"

namespace campaign::html {

struct RunRecord {
  std::string id, label, error, experiment, tracking_message, host, engine_version, git_commit, effects;
  RunStatus status = RunStatus::kPending;
  std::string job_id;  // the scheduler job of its last attempt (queued or run by SLURM), else empty
  int attempts = 0, threads = 0;
  int tracking_ok = -1;  // 1 held, 0 did not, -1 not recorded
  double slip, amplitude, wavenumber, held_slip;  // NaN when missing
  MeanWithError drawbar_pull, torque, sinkage;
  double wall_seconds, cpu_seconds, started_at, finished_at, simulated_time, window_start, window_end;
  long soil_particles = 0, wheel_members = 0, resumed_from_step = 0;
  bool has_series = false;
  std::vector<std::pair<std::string, std::string>> params;  // physics fields, as stored
  std::filesystem::path log_file;      // <work>/runs/<id>/log.txt
  std::vector<std::string> log_tail;  // failed or interrupted: its last lines, when the file is at hand
};

struct ReportInputs {
  std::string study, preset;
  std::vector<Study> presets;      // the study file's presets, for the projection (empty: none)
  std::filesystem::path work_dir;  // where runs' logs are
  std::string generator;           // "campaign 0.1.0 (engine ..., commit ...)"
  std::string command;             // the command line that writes the report
};

struct ReportModel {
  ReportInputs in;
  std::string description, file;
  std::string db_path;
  double generated_at = 0;  // unix seconds
  std::vector<RunRecord> runs;
  std::map<RunStatus, int> counts;  // status -> runs
  // the projection of the presets with runs left
  std::vector<PresetCost> projection;
  std::string cost_source;
  int cores = 1;
  // the paper's tables, as campaign export computes them, where the study's figures apply
  bool rough = false;  // rough profiles against flat controls: percent change and spread
  PercentChangeGrid percent_change;
  std::string percent_change_error;  // why there is no table (two runs for one cell)
  Table spread;
  std::vector<SlipCurveRow> slip_curve;
  bool ladder = false;
  std::vector<AccuracyCostRow> accuracy_cost;
};

// Throws std::runtime_error when the database's schema is too old or the study's preset
// has no runs in it (NoRuns).
struct NoRuns : std::runtime_error {
  using std::runtime_error::runtime_error;
};
ReportModel read_report_model(SqliteDb& db, const ReportInputs& inputs);

}  // namespace campaign::html
