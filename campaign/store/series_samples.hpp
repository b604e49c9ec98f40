#pragma once
// Time series in the database: table series_samples (store/README.md), at most
// kMaxSeriesRows rows per done run, each the mean of consecutive rows of the run's
// HDF5 series (engine/terra/time_series.hpp), so that figures of series need only
// the committed database. The coordinator stores them when it commits a done run;
// `campaign plot` backfills runs done before (or elsewhere) from their series files.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "store/sqlite_db.hpp"
#include "terra/time_series.hpp"

namespace campaign {

inline constexpr std::size_t kMaxSeriesRows = 1000;
// The series columns kept, in the table's column order.
inline constexpr std::array<const char*, 7> kSampledColumns{"time",   "x",       "z",   "drawbar_pull",
                                                            "torque", "sinkage", "slip"};

struct SeriesSamples {
  std::vector<int> source_rows;  // per sample: how many series rows it is the mean of
  std::vector<std::array<double, kSampledColumns.size()>> rows;  // NaN where the series lacks the column
};

// Means over runs of ceil(rows / max_rows) consecutive rows (the last run may be shorter).
SeriesSamples downsample(const terra::TimeSeries& series, std::size_t max_rows = kMaxSeriesRows);

// Replaces the run's samples (the caller's transaction, if any, covers it).
void store_series_samples(SqliteDb& db, const std::string& run_id, const SeriesSamples& samples);

// Done runs of the study's preset without samples, as "id (label)".
std::vector<std::string> runs_without_series(SqliteDb& db, const std::string& study, const std::string& preset);

// Stores the samples of every done run of the study's preset that has none and whose
// series file exists (work_dir/runs/<id>/series.h5, else runs.series_file, relative
// to work_dir). A series that fails its checks (terra::read_time_series: damaged, of
// another run) is moved aside and listed in `refused`; the others are stored. Returns
// how many runs it filled.
int backfill_series_samples(SqliteDb& db, const std::string& study, const std::string& preset,
                            const std::filesystem::path& work_dir, std::vector<std::string>& refused);

}  // namespace campaign
