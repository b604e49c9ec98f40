#include "terra/time_series.hpp"

#include "common/error.hpp"
#include "io/sealed_file.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <utility>

namespace terra {

namespace {

constexpr char kColumnSeparator = ',';

std::string dataset_path(std::string_view group, std::string_view name) {
  std::string path(group);
  while (!path.empty() && path.back() == '/') path.pop_back();
  return path + "/" + std::string(name);
}

bool valid_column_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string joined_names(const std::vector<SeriesColumn>& columns) {
  std::string out;
  for (const SeriesColumn& c : columns) {
    if (!out.empty()) out += kColumnSeparator;
    out += c.name;
  }
  return out;
}

template <class Columns>
std::size_t find_column(const Columns& columns, std::string_view name, std::string_view where) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].name == name) return c;
  }
  std::string names;
  for (const auto& c : columns) names += (names.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument(std::string(where) + ": no column '" + std::string(name) +
                              "' (columns: " + names + ")");
}

constexpr std::string_view kSealKind = "series";

dem::io::Hdf5File open_for_writing(const std::filesystem::path& path, bool truncate) {
  if (truncate || !std::filesystem::exists(path)) return dem::io::Hdf5File::create(path);
  return dem::io::Hdf5File::open_rw(path);
}

}  // namespace

TimeSeriesWriter::TimeSeriesWriter(const std::filesystem::path& path,
                                   std::vector<SeriesColumn> columns, TimeSeriesOptions options)
    : path_(path), columns_(std::move(columns)), options_(std::move(options)) {
  const std::string where = "TimeSeriesWriter(" + path_.string() + ")";
  if (columns_.empty()) throw std::invalid_argument(where + ": no columns");
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (!valid_column_name(columns_[c].name)) {
      throw std::invalid_argument(where + ": column name '" + columns_[c].name +
                                  "' is not letters, digits and '_'");
    }
    for (std::size_t d = 0; d < c; ++d) {
      if (columns_[d].name == columns_[c].name) {
        throw std::invalid_argument(where + ": column '" + columns_[c].name + "' given twice");
      }
    }
  }
  if (!(options_.sample_interval >= 0.0 && std::isfinite(options_.sample_interval))) {
    throw std::invalid_argument(where + ": sample_interval " +
                                std::to_string(options_.sample_interval) + " s is not >= 0");
  }
  if (options_.flush_rows == 0) throw std::invalid_argument(where + ": flush_rows is 0");
  if (options_.sample_interval > 0.0) {
    time_index_ = find_column(columns_, options_.time_column, where);
  }

  file_.emplace(open_for_writing(path_, options_.truncate));
  for (const SeriesColumn& c : columns_) {
    const std::string name = dataset_path(options_.group, c.name);
    // Chunks of one flush: the extendible dataset grows by whole chunks.
    datasets_.push_back(file_->create_appendable<double>(name, 0, {0, options_.flush_rows}));
    file_->write_attribute(name, "unit", c.unit);
    file_->write_attribute(name, "description", c.description);
  }
  file_->write_attribute(options_.group, "columns", joined_names(columns_));
  file_->write_attribute(options_.group, "sample_interval", options_.sample_interval);
  values_.resize(columns_.size());
}

TimeSeriesWriter::~TimeSeriesWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "TimeSeriesWriter(" << path_.string() << "): rows lost on close: " << e.what()
              << '\n';
  }
}

bool TimeSeriesWriter::due(double time) const {
  if (!sampled_ || options_.sample_interval <= 0.0) return true;
  // A relative slack so that time = k * dt landing a rounding error short of a
  // multiple of the interval still counts as reaching it.
  return time >= next_due_ - 1e-9 * options_.sample_interval;
}

void TimeSeriesWriter::append(std::span<const double> row) {
  const std::string where = "TimeSeriesWriter(" + path_.string() + ")";
  if (!file_) throw std::invalid_argument(where + ": append after close()");
  if (row.size() != columns_.size()) {
    throw std::invalid_argument(where + ": row of " + std::to_string(row.size()) +
                                " values, expected " + std::to_string(columns_.size()) + " (" +
                                joined_names(columns_) + ")");
  }
  if (time_index_) {
    const double t = row[*time_index_];
    if (!std::isfinite(t)) throw std::invalid_argument(where + ": non-finite time in a row");
    const double interval = options_.sample_interval;
    next_due_ = (std::floor(t / interval + 1e-9) + 1.0) * interval;
  }
  sampled_ = true;
  for (std::size_t c = 0; c < row.size(); ++c) values_[c].push_back(row[c]);
  ++rows_;
  if (rows_ - written_rows_ >= options_.flush_rows) flush();
}

void TimeSeriesWriter::flush() {
  if (!file_) return;
  if (rows_ > written_rows_) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      datasets_[c].append_rows(std::span<const double>(values_[c]).subspan(written_rows_));
    }
    written_rows_ = rows_;
  }
  file_->flush();
}

void TimeSeriesWriter::close() {
  if (!file_) return;
  flush();
  datasets_.clear();  // datasets before the file: HDF5 keeps a file open while objects are
  dem::io::Hdf5File file = std::move(*file_);  // closed (or failed to) for good
  file_.reset();
  file.close();
  if (options_.truncate && !options_.identity.empty()) dem::io::seal_file(path_, kSealKind, options_.identity);
}

std::size_t TimeSeriesWriter::column_index(std::string_view name) const {
  return find_column(columns_, name, "TimeSeriesWriter(" + path_.string() + ")");
}

std::size_t TimeSeries::column_index(std::string_view name) const {
  return find_column(columns, name, "TimeSeries");
}

TimeSeries read_time_series(const std::filesystem::path& path, std::string_view group, const std::string& identity) {
  if (!identity.empty() || dem::io::is_sealed(path)) {
    const dem::io::Seal seal = dem::io::verify_seal(path, kSealKind);
    if (!identity.empty() && seal.identity != identity)
      throw wheelsoil::IntegrityError(path.string() + ": the series of run " + seal.identity + ", not of run " +
                                      identity);
  }
  const dem::io::Hdf5File file = dem::io::Hdf5File::open_read(path);
  const std::string names = file.read_attribute<std::string>(group, "columns");
  TimeSeries series;
  std::size_t begin = 0;
  while (begin <= names.size()) {
    const std::size_t end = std::min(names.find(kColumnSeparator, begin), names.size());
    const std::string name = names.substr(begin, end - begin);
    const std::string dataset = dataset_path(group, name);
    series.columns.push_back({name, file.read_attribute<std::string>(dataset, "unit"),
                              file.read_attribute<std::string>(dataset, "description")});
    series.values.push_back(file.read<double>(dataset));
    if (series.values.back().size() != series.values.front().size()) {
      throw dem::io::Hdf5Error(path.string() + ": '" + dataset + "' has " +
                               std::to_string(series.values.back().size()) + " rows, '" +
                               series.columns.front().name + "' " +
                               std::to_string(series.values.front().size()));
    }
    begin = end + 1;
  }
  return series;
}

}  // namespace terra
