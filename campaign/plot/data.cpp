#include "plot/data.hpp"

#include <fmt/format.h>

#include "store/campaign_store.hpp"
#include "store/series_samples.hpp"

namespace campaign::plot {

std::ofstream data_file(const PlotContext& ctx, const std::string& file, const std::string& columns) {
  std::ofstream out(ctx.out_dir / file);
  if (!out) throw std::runtime_error("cannot write " + (ctx.out_dir / file).string());
  out << "# study " << ctx.study << " preset " << ctx.preset << "; columns: " << columns << '\n';
  return out;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

double value_or_nan(Statement& row, int c) { return row.column_is_null(c) ? NAN : row.column_double(c); }

int count_runs(PlotContext& ctx, const std::string& where) {
  Statement q = ctx.db.prepare("SELECT COUNT(*) FROM run_results WHERE study = ? AND preset = ? AND (" + where + ")");
  q.bind(1, ctx.study).bind(2, ctx.preset);
  q.step();
  return static_cast<int>(q.column_int64(0));
}

void missing(PlotContext& ctx, std::string_view figure, const std::string& what) {
  const std::vector<std::string> not_done = runs_not_done(ctx.db, ctx.study, ctx.preset);
  std::string text = fmt::format("{}: {}", figure, what);
  if (!not_done.empty())
    text += fmt::format("; {} run(s) of {} preset {} are not done: {}", not_done.size(), ctx.study, ctx.preset,
                        fmt::join(not_done, "; "));
  throw MissingData(text);
}

std::string not_done_note(PlotContext& ctx) {
  const std::vector<std::string> not_done = runs_not_done(ctx.db, ctx.study, ctx.preset);
  if (not_done.empty()) return "";
  return fmt::format("{} run(s) of {} preset {} are not done and left out: {}", not_done.size(), ctx.study,
                     ctx.preset, fmt::join(not_done, "; "));
}

std::vector<Sample> series_of(PlotContext& ctx, std::string_view figure, const std::string& run_id) {
  Statement q = ctx.db.prepare(
      "SELECT time, x, z, drawbar_pull, torque, sinkage, slip FROM series_samples WHERE run_id = ? ORDER BY row");
  q.bind(1, run_id);
  std::vector<Sample> out;
  for (Statement& r : q.rows())
    out.push_back({value_or_nan(r, 0), value_or_nan(r, 1), value_or_nan(r, 2), value_or_nan(r, 3),
                   value_or_nan(r, 4), value_or_nan(r, 5), value_or_nan(r, 6)});
  if (out.empty()) {
    Statement status = ctx.db.prepare("SELECT status FROM runs WHERE id = ?");
    status.bind(1, run_id);
    if (!status.step()) throw MissingData(fmt::format("{}: no run {} in the database", figure, run_id));
    if (status.column_text(0) != "done")
      throw MissingData(fmt::format("{}: run {} is {}, not done", figure, run_id, status.column_text(0)));
    throw MissingData(fmt::format(
        "{}: run {} has no series samples in the database, and no series file to store them from (looked for "
        "<work-dir>/runs/{}/series.h5; pass --work-dir); done runs of {} preset {} without series: {}",
        figure, run_id, run_id, ctx.study, ctx.preset, fmt::join(runs_without_series(ctx.db, ctx.study, ctx.preset), "; ")));
  }
  return out;
}

double run_param(PlotContext& ctx, const std::string& run_id, const std::string& name) {
  Statement q = ctx.db.prepare("SELECT value FROM run_params WHERE run_id = ? AND name = ?");
  q.bind(1, run_id).bind(2, name);
  return q.step() ? value_or_nan(q, 0) : NAN;
}

}  // namespace campaign::plot
