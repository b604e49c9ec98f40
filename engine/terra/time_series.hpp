#pragma once
// Scalar time series of a run (drawbar pull, torque, sinkage, slip, ...), one
// appendable 1-D double dataset per column under a group ("/series/<name>"),
// each with "unit" and "description" attributes. The group's "columns" attribute
// lists the names in order, separated by ','.
//
//   terra::TimeSeriesWriter out("run.h5", {{"time", "s", "simulated time"},
//                                          {"drawbar_pull", "N", "..."}}, {.sample_interval = 1e-3});
//   if (out.due(state.time)) out.append({state.time, pull});
//
// Rows are buffered and written every flush_rows rows (and by close() or the
// destructor), so a 1 kHz series costs one HDF5 write per column per flush. Every
// row is also kept in memory (8 bytes per value: 10^5 rows of 12 columns = 10 MB)
// for window statistics at the end of the run.
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/hdf5_file.hpp"

namespace terra {

struct SeriesColumn {
  std::string name;  // letters, digits and '_' only (it is an HDF5 name and a list entry)
  std::string unit;  // e.g. "N", "N m", "m", "1"
  std::string description;
};

struct TimeSeriesOptions {
  std::string group = "/series";
  double sample_interval = 0.0;   // s; due() is true at most once per interval, 0 = always
  std::string time_column = "time";  // the column due() and append() read the time from
  std::size_t flush_rows = 1000;  // rows buffered between writes to the file
  bool truncate = true;           // false: add the group to an existing file (created if absent)
  // Non-empty (with truncate): close() seals the file (io/sealed_file.hpp) under this
  // identity (the run id), and only a sealed series reads back as complete.
  std::string identity;
};

class TimeSeriesWriter {
 public:
  // Throws std::invalid_argument on a bad column set and dem::io::Hdf5Error on file errors.
  TimeSeriesWriter(const std::filesystem::path& path, std::vector<SeriesColumn> columns,
                   TimeSeriesOptions options = {});
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;
  ~TimeSeriesWriter();  // close(); an error there is printed, not thrown

  // True when a sample is due at `time`: the first call, then the first time at or
  // past each next multiple of sample_interval (multiples of the interval from 0,
  // so sampling does not drift with the time step).
  [[nodiscard]] bool due(double time) const;
  // Appends one row (one value per column, in column order). Throws
  // std::invalid_argument on a wrong row size or after close().
  void append(std::span<const double> row);
  void append(std::initializer_list<double> row) {
    append(std::span<const double>(row.begin(), row.size()));
  }
  // Writes the buffered rows and flushes the file, so a partial run is readable.
  void flush();
  // flush() and release the file; later appends throw. Idempotent.
  void close();

  [[nodiscard]] const std::vector<SeriesColumn>& columns() const { return columns_; }
  [[nodiscard]] std::size_t column_index(std::string_view name) const;  // throws if absent
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const {
    return values_[column_index(name)];
  }
  [[nodiscard]] std::size_t rows() const { return rows_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<SeriesColumn> columns_;
  TimeSeriesOptions options_;
  std::optional<std::size_t> time_index_;  // set when sample_interval > 0
  std::optional<dem::io::Hdf5File> file_;  // empty after close()
  std::vector<dem::io::AppendableDataset<double>> datasets_;
  std::vector<std::vector<double>> values_;  // every row, per column
  std::size_t rows_ = 0;
  std::size_t written_rows_ = 0;
  double next_due_ = 0.0;
  bool sampled_ = false;
};

// A series read back from a file: the columns in their written order.
struct TimeSeries {
  std::vector<SeriesColumn> columns;
  std::vector<std::vector<double>> values;  // per column, values[c].size() == rows()

  [[nodiscard]] std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  [[nodiscard]] std::size_t column_index(std::string_view name) const;  // throws if absent
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const {
    return values[column_index(name)];
  }
};

// Reads what a TimeSeriesWriter wrote (flushed rows only). A sealed file is verified
// first (whole-file checksum; `identity`, when given, must be its seal's): a damaged,
// truncated or foreign series throws wheelsoil::IntegrityError naming it. An unsealed
// file (a series still being written, or one whose writer set no identity) is read
// only when `identity` is empty. Throws dem::io::Hdf5Error for what HDF5 cannot read.
TimeSeries read_time_series(const std::filesystem::path& path, std::string_view group = "/series",
                            const std::string& identity = "");

}  // namespace terra
