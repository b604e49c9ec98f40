#pragma once
// The measured quantities of a wheel test (PAPER.md §5), one named column each: the
// samples a run records, its time series file and its checkpoints hold, and its window
// statistics are computed over. Code reads a column by its name (Column), never by a
// position in a list.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "terra/time_series.hpp"

namespace terra {

// In the order of the series file's columns.
enum class Column : std::size_t {
  kTime,
  kDrawbarPull,
  kTorque,
  kSinkage,
  kSlip,
  kX,
  kZ,
  kVx,
  kSpin,
  kContacts,
  kSoilKineticEnergy,
  kWallPerSimSecond,
  kCount,
};
inline constexpr std::size_t kColumnCount = static_cast<std::size_t>(Column::kCount);

// Name, unit and meaning of every column, in Column order.
const std::vector<SeriesColumn>& wheel_test_columns();
inline const std::string& column_name(Column c) { return wheel_test_columns()[static_cast<std::size_t>(c)].name; }
inline constexpr Column column_at(std::size_t index) { return static_cast<Column>(index); }
// The energy ledger's terms (WheelTestParams::energy_ledger): columns energy_<term> after
// the measured ones in the series file and checkpoints; not measurements, no statistics.
std::vector<SeriesColumn> energy_columns();

// One sample: a value per column.
class SampleRow {
 public:
  double& operator[](Column c) { return values_[static_cast<std::size_t>(c)]; }
  double operator[](Column c) const { return values_[static_cast<std::size_t>(c)]; }
  std::span<const double> values() const { return values_; }

 private:
  std::array<double, kColumnCount> values_{};
};

// Every sample so far, column by column; with the energy ledger, its terms too.
class WheelSeries {
 public:
  std::vector<std::vector<double>> energy;  // one per energy_columns(), or none
  std::vector<double>& operator[](Column c) { return columns_[static_cast<std::size_t>(c)]; }
  const std::vector<double>& operator[](Column c) const { return columns_[static_cast<std::size_t>(c)]; }
  std::size_t samples() const { return columns_[0].size(); }
  void append(const SampleRow& row) {
    for (std::size_t c = 0; c < kColumnCount; ++c) columns_[c].push_back(row[column_at(c)]);
  }
  SampleRow row(std::size_t sample) const {
    SampleRow r;
    for (std::size_t c = 0; c < kColumnCount; ++c) r[column_at(c)] = columns_[c][sample];
    return r;
  }

 private:
  std::array<std::vector<double>, kColumnCount> columns_;
};

}  // namespace terra
