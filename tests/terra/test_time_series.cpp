// TimeSeriesWriter: exact round trip, buffering, sampling and error messages.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "temp_paths.hpp"
#include "terra/time_series.hpp"

using Catch::Matchers::Contains;
using terra::SeriesColumn;
using terra::TimeSeriesOptions;
using terra::TimeSeriesWriter;

namespace {

std::vector<SeriesColumn> wheel_columns() {
  return {{"time", "s", "simulated time"},
          {"drawbar_pull", "N", "longitudinal force the velocity controller applies, sign flipped"},
          {"sinkage", "m", "eq. 7 against the original profile"}};
}

// Values with full mantissas, so a float conversion anywhere would show.
std::vector<double> row_at(int i) {
  return {i * 1e-3, std::sin(i * 0.37) * 12.345678901234567, -1e-3 / 3.0 * i};
}

}  // namespace

TEST_CASE("rows written are read back exactly, with units and descriptions", "[series]") {
  const auto path = fixtures::temp_path("series_roundtrip.h5");
  const int rows = 2503;  // not a multiple of flush_rows: the last partial buffer must land
  {
    TimeSeriesOptions options;
    options.flush_rows = 100;
    TimeSeriesWriter out(path, wheel_columns(), options);
    for (int i = 0; i < rows; ++i) out.append(row_at(i));
    CHECK(out.rows() == static_cast<std::size_t>(rows));
    CHECK(out.column("sinkage")[7] == row_at(7)[2]);  // the in-memory copy
  }  // the destructor writes the remainder
  const terra::TimeSeries series = terra::read_time_series(path);
  REQUIRE(series.columns.size() == 3);
  REQUIRE(series.rows() == static_cast<std::size_t>(rows));
  CHECK(series.columns[1].name == "drawbar_pull");
  CHECK(series.columns[1].unit == "N");
  CHECK(series.columns[2].description == "eq. 7 against the original profile");
  for (int i = 0; i < rows; ++i) {
    const std::vector<double> expected = row_at(i);
    for (std::size_t c = 0; c < expected.size(); ++c) {
      REQUIRE(series.values[c][static_cast<std::size_t>(i)] == expected[c]);
    }
  }
  // The layout other tools read: one 1-D dataset per column under /series.
  const dem::io::Hdf5File file = dem::io::Hdf5File::open_read(path);
  CHECK(file.read<double>("/series/time").size() == static_cast<std::size_t>(rows));
  CHECK(file.read_attribute<std::string>("/series/sinkage", "unit") == "m");
}

TEST_CASE("flushed rows are on disk before close, buffered ones are not", "[series]") {
  const auto path = fixtures::temp_path("series_partial.h5");
  TimeSeriesOptions options;
  options.flush_rows = 10;
  TimeSeriesWriter out(path, wheel_columns(), options);
  for (int i = 0; i < 25; ++i) out.append(row_at(i));
  CHECK(terra::read_time_series(path).rows() == 20);
  out.flush();
  CHECK(terra::read_time_series(path).rows() == 25);
  out.close();
  CHECK_THROWS_WITH(out.append(row_at(0)), Contains("after close"));
}

TEST_CASE("a wrong row size is refused with the expected columns named", "[series]") {
  const auto path = fixtures::temp_path("series_row_size.h5");
  TimeSeriesWriter out(path, wheel_columns());
  CHECK_THROWS_AS(out.append({1.0, 2.0}), std::invalid_argument);
  CHECK_THROWS_WITH(out.append({1.0, 2.0}),
                    Contains("row of 2 values, expected 3 (time,drawbar_pull,sinkage)"));
  CHECK_THROWS_WITH(out.append({1.0, 2.0, 3.0, 4.0}), Contains("row of 4 values"));
  CHECK(out.rows() == 0);
  CHECK_THROWS_WITH(out.column("torque"), Contains("no column 'torque'"));
}

TEST_CASE("bad column sets are refused", "[series]") {
  const auto path = fixtures::temp_path("series_bad_columns.h5");
  CHECK_THROWS_WITH(TimeSeriesWriter(path, {}), Contains("no columns"));
  CHECK_THROWS_WITH(TimeSeriesWriter(path, {{"a", "", ""}, {"a", "", ""}}),
                    Contains("given twice"));
  CHECK_THROWS_WITH(TimeSeriesWriter(path, {{"bad/name", "", ""}}), Contains("bad/name"));
  TimeSeriesOptions sampled;
  sampled.sample_interval = 1e-3;
  CHECK_THROWS_WITH(TimeSeriesWriter(path, {{"t", "s", ""}}, sampled),
                    Contains("no column 'time'"));
}

TEST_CASE("due() samples at each multiple of the interval, whatever the step", "[series]") {
  const auto path = fixtures::temp_path("series_sampling.h5");
  TimeSeriesOptions options;
  options.sample_interval = 1e-3;
  TimeSeriesWriter out(path, {{"time", "s", ""}, {"step", "1", ""}}, options);
  // dt = 3e-5 does not divide 1 ms: samples land on the first step past each ms.
  const double dt = 3e-5;
  for (int step = 0; step <= 10000; ++step) {
    const double t = step * dt;
    if (out.due(t)) out.append({t, static_cast<double>(step)});
  }
  const std::vector<double>& t = out.column("time");
  REQUIRE(t.size() == 301);  // t = 0 and one per ms up to 0.3 s
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double ms = static_cast<double>(k) * 1e-3;
    CHECK(t[k] >= ms - 1e-12);
    CHECK(t[k] < ms + dt);
  }
}

TEST_CASE("a series can be added to an existing file", "[series]") {
  const auto path = fixtures::temp_path("series_existing.h5");
  {
    dem::io::Hdf5File file = dem::io::Hdf5File::create(path);
    file.write_attribute("/", "run", "wheel 1");
  }
  TimeSeriesOptions options;
  options.truncate = false;
  options.group = "/results/series";
  {
    TimeSeriesWriter out(path, {{"time", "s", ""}}, options);
    out.append({0.5});
  }
  const dem::io::Hdf5File file = dem::io::Hdf5File::open_read(path);
  CHECK(file.read_attribute<std::string>("/", "run") == "wheel 1");
  CHECK(terra::read_time_series(path, "/results/series").column("time") ==
        std::vector<double>{0.5});
}
