#include "store/series_samples.hpp"

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "io/sealed_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace campaign {

namespace {

constexpr const char* kDoneRunsWithoutSamples =
    "SELECT r.id, m.label, COALESCE(r.series_file, '') FROM study_runs m JOIN runs r ON r.id = m.run_id "
    "WHERE m.study = ? AND m.preset = ? AND r.status = 'done' "
    "AND NOT EXISTS (SELECT 1 FROM series_samples s WHERE s.run_id = r.id) ORDER BY m.position";

}  // namespace

SeriesSamples downsample(const terra::TimeSeries& series, std::size_t max_rows) {
  std::array<std::optional<std::size_t>, kSampledColumns.size()> index;
  for (std::size_t c = 0; c < kSampledColumns.size(); ++c)
    for (std::size_t k = 0; k < series.columns.size(); ++k)
      if (series.columns[k].name == kSampledColumns[c]) index[c] = k;
  const std::size_t n = series.rows();
  const std::size_t stride = max_rows == 0 ? n : (n + max_rows - 1) / max_rows;
  SeriesSamples out;
  for (std::size_t begin = 0; begin < n; begin += stride) {
    const std::size_t end = std::min(n, begin + stride);
    std::array<double, kSampledColumns.size()> row{};
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (!index[c]) {
        row[c] = NAN;
        continue;
      }
      const std::vector<double>& v = series.values[*index[c]];
      double sum = 0;
      for (std::size_t k = begin; k < end; ++k) sum += v[k];
      row[c] = sum / static_cast<double>(end - begin);
    }
    out.source_rows.push_back(static_cast<int>(end - begin));
    out.rows.push_back(row);
  }
  return out;
}

void store_series_samples(SqliteDb& db, const std::string& run_id, const SeriesSamples& samples) {
  db.prepare("DELETE FROM series_samples WHERE run_id = ?").bind(1, run_id).run();
  Statement insert = db.prepare(
      "INSERT INTO series_samples(run_id, row, source_rows, time, x, z, drawbar_pull, torque, sinkage, slip) "
      "VALUES(?,?,?,?,?,?,?,?,?,?)");
  for (std::size_t k = 0; k < samples.rows.size(); ++k) {
    insert.reset();
    insert.bind(1, run_id).bind(2, static_cast<std::int64_t>(k)).bind(3, samples.source_rows[k]);
    for (std::size_t c = 0; c < kSampledColumns.size(); ++c) {
      const double v = samples.rows[k][c];
      if (std::isfinite(v)) insert.bind(static_cast<int>(4 + c), v);
      else insert.bind(static_cast<int>(4 + c), nullptr);
    }
    insert.run();
  }
}

std::vector<std::string> runs_without_series(SqliteDb& db, const std::string& study, const std::string& preset) {
  Statement q = db.prepare(kDoneRunsWithoutSamples);
  q.bind(1, study).bind(2, preset);
  std::vector<std::string> out;
  for (Statement& row : q.rows()) out.push_back(fmt::format("{} ({})", row.column_text(0), row.column_text(1)));
  return out;
}

int backfill_series_samples(SqliteDb& db, const std::string& study, const std::string& preset,
                            const std::filesystem::path& work_dir, std::vector<std::string>& refused) {
  std::vector<std::pair<std::string, std::filesystem::path>> found;
  {
    Statement q = db.prepare(kDoneRunsWithoutSamples);
    q.bind(1, study).bind(2, preset);
    for (Statement& row : q.rows()) {
      const std::filesystem::path in_work = work_dir / "runs" / row.column_text(0) / "series.h5";
      const std::filesystem::path recorded = work_dir / row.column_text(2);  // relative (absolute: older rows)
      if (std::filesystem::exists(in_work)) found.emplace_back(row.column_text(0), in_work);
      else if (!row.column_text(2).empty() && std::filesystem::exists(recorded))
        found.emplace_back(row.column_text(0), recorded);
    }
  }
  std::vector<std::pair<std::string, SeriesSamples>> samples;
  for (const auto& [id, file] : found) try {
      // runs done before series were sealed have unsealed files: read them as they are
      samples.emplace_back(id, downsample(terra::read_time_series(file, "/series", dem::io::is_sealed(file) ? id : "")));
    } catch (const wheelsoil::Error& e) {
      refused.push_back(std::string(e.what()) + "; moved aside to " + wheelsoil::set_aside(file).string());
    }
  Transaction t(db);
  for (const auto& [id, s] : samples) store_series_samples(db, id, s);
  t.commit();
  return static_cast<int>(samples.size());
}

}  // namespace campaign
