#include "report/replicates.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace campaign {

namespace {

double column(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

}  // namespace

ReplicateSummary summarize_replicates(std::span<const MeanWithError> runs) {
  ReplicateSummary s;
  s.replicates = static_cast<int>(runs.size());
  if (runs.empty()) {
    s.combined = {NAN, NAN};
    return s;
  }
  const double n = static_cast<double>(runs.size());
  double mean = 0, within = 0;
  for (const MeanWithError& r : runs) {
    mean += r.mean / n;
    within += r.std_error * r.std_error / n;  // NaN when a run has no error
  }
  s.within_se = std::sqrt(within);
  if (runs.size() == 1) {
    s.combined = runs.front();
    return s;
  }
  double between = 0;
  for (const MeanWithError& r : runs) between += (r.mean - mean) * (r.mean - mean) / (n - 1);
  s.between_sd = std::sqrt(between);
  // without every run's error the between-bed spread alone is the estimate
  const double variance = std::isfinite(within) ? std::max(between, within) : between;
  s.combined = {mean, std::sqrt(variance / n)};
  return s;
}

std::vector<std::vector<std::size_t>> replicate_groups(SqliteDb& db, const std::vector<std::string>& run_ids) {
  Statement params = db.prepare("SELECT name, text FROM run_params WHERE run_id = ? AND name <> 'bed.seed' ORDER BY name");
  std::map<std::string, std::size_t> group_of;  // physics but the seed -> group
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < run_ids.size(); ++i) {
    params.reset();
    params.bind(1, run_ids[i]);
    std::string key;
    for (Statement& p : params.rows()) key += p.column_text(0) + "=" + p.column_text(1) + "\n";
    // a run without recorded parameters is a point of its own
    if (key.empty()) key = "run " + run_ids[i];
    const auto [it, fresh] = group_of.try_emplace(key, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

std::vector<PointResult> point_results(SqliteDb& db, const std::string& study, const std::string& preset,
                                       const std::string& where, const std::string& order_by) {
  Statement q = db.prepare(
      "SELECT v.run_id, v.label, v.experiment, v.slip, v.amplitude, v.wavenumber, v.held_slip, v.drawbar_pull, "
      "v.drawbar_pull_se, v.torque, v.torque_se, v.sinkage, v.sinkage_se FROM run_results v "
      "JOIN study_runs m ON m.study = v.study AND m.preset = v.preset AND m.run_id = v.run_id "
      "WHERE v.study = ? AND v.preset = ? AND v.status = 'done' AND (" + where + ") ORDER BY " + order_by);
  q.bind(1, study).bind(2, preset);
  struct Run {
    std::string id, label, experiment;
    double slip, amplitude, wavenumber, held_slip;
    MeanWithError drawbar_pull, torque, sinkage;
  };
  std::vector<Run> runs;
  std::vector<std::string> ids;
  for (Statement& row : q.rows()) {
    runs.push_back({row.column_text(0), row.column_text(1), row.column_text(2), column(row, 3), column(row, 4),
                    column(row, 5), column(row, 6), {column(row, 7), column(row, 8)}, {column(row, 9), column(row, 10)},
                    {column(row, 11), column(row, 12)}});
    ids.push_back(runs.back().id);
  }
  std::vector<PointResult> out;
  for (const std::vector<std::size_t>& group : replicate_groups(db, ids)) {
    const Run& first = runs[group.front()];
    PointResult p;
    p.label = first.label;
    p.experiment = first.experiment;
    p.slip = first.slip;
    p.amplitude = first.amplitude;
    p.wavenumber = first.wavenumber;
    for (std::size_t i : group) {
      p.run_ids.push_back(runs[i].id);
      p.held_slip += runs[i].held_slip / static_cast<double>(group.size());
    }
    const ReplicateMeans means = combine_rows(runs, group);
    p.drawbar_pull = means.drawbar_pull;
    p.torque = means.torque;
    p.sinkage = means.sinkage;
    out.push_back(std::move(p));
  }
  return out;
}

std::string runs_cell(const std::vector<std::string>& run_ids) {
  if (run_ids.empty()) return "-";
  return run_ids.size() == 1 ? run_ids.front() : fmt::format("{} +{}", run_ids.front(), run_ids.size() - 1);
}

const char* const kReplicatesNote =
    "Per point (runs alike but for the bed's seed): beds, the mean over beds ± the combined standard error "
    "sqrt(max(s², w²)/N); s, the standard deviation of the beds' means; w, the root mean square of the runs' "
    "batch-means errors (one run's error). Without a bed effect s²/w² follows F(N − 1, ∞): s/w above 1.61 (N = 4) "
    "or 1.42 (N = 8) says, at 95 %, that one run's error is too small for the spread between beds.";

Table replicates_table(const std::vector<PointResult>& points, TableFormat format) {
  const bool csv = format == TableFormat::kCsv;
  Table t;
  t.header = {"point", "beds"};
  const struct {
    const char* name;
    const char* unit;
    double scale;
    int digits;
    ReplicateSummary PointResult::*field;
  } quantities[] = {{"drawbar pull", "N", 1, 2, &PointResult::drawbar_pull},
                    {"torque", "N m", 1, 3, &PointResult::torque},
                    {"sinkage", "mm", 1e3, 2, &PointResult::sinkage}};
  for (const auto& q : quantities) {
    t.header.push_back(fmt::format("{} ({})", q.name, q.unit));
    for (const char* what : {"s", "w", "s/w"}) t.header.push_back(fmt::format("{} {}", q.name, what));
  }
  t.header.push_back("runs");
  for (const PointResult& p : points) {
    std::vector<std::string> row = {p.label, std::to_string(p.run_ids.size())};
    for (const auto& q : quantities) {
      const ReplicateSummary& s = p.*q.field;
      row.push_back(csv ? fmt::format("{:.8g}±{:.4g}", s.combined.mean * q.scale, s.combined.std_error * q.scale)
                        : error_cell(s.combined.mean * q.scale, s.combined.std_error * q.scale, q.digits));
      const auto number = [csv](double v, int digits) {
        return csv ? (std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string()) : number_cell(v, digits);
      };
      row.push_back(number(s.between_sd * q.scale, q.digits + 1));
      row.push_back(number(s.within_se * q.scale, q.digits + 1));
      row.push_back(number(s.between_sd / s.within_se, 2));
    }
    std::string all;
    for (const std::string& id : p.run_ids) all += (all.empty() ? "" : " ") + id;
    row.push_back(csv ? all : runs_cell(p.run_ids));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace campaign
