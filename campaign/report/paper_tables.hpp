#pragma once
// The paper's tables from the database's views (PAPER.md §7; Figs. 5, 12, 13) as text
// cells: what `campaign export` prints and `campaign report` shows as HTML, computed
// once for both.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "report/table.hpp"
#include "store/sqlite_db.hpp"

namespace campaign {

// The runs of a slip curve: flat-soil drives (the smooth sweep, or the flat controls of
// the rough-terrain study), as an SQL condition on view run_results.
inline constexpr const char* kFlatDriveRuns =
    "(amplitude IS NULL OR amplitude = 0) AND experiment IN ('slip_drive', 'rough_drive')";

struct MeanWithError {
  double mean = 0.0, std_error = 0.0;  // NaN when missing
};

// A change, or a difference, within two standard errors of zero (or without a finite
// error) cannot be told from none: the "~" of every table.
bool within_two_standard_errors(double value, double std_error);

// One rough point against the flat control of its slip, in % (view percent_change's
// formula, on the means of each point's replicates: report/replicates.hpp).
struct PercentChangeCell {
  double drawbar_pull, drawbar_pull_se, torque, torque_se;
};

// Figs. 12b, 13b: slip -> (amplitude m, wavenumber rad/m) -> change.
struct PercentChangeGrid {
  std::map<double, std::map<std::pair<double, double>, PercentChangeCell>> by_slip;
  std::set<double> amplitudes, wavenumbers;  // every table's rows and columns, ascending
};

// Throws std::runtime_error when a cell has two rough points or flat controls (runs that
// differ in more than the bed's seed).
PercentChangeGrid percent_change_grid(SqliteDb& db, const std::string& study, const std::string& preset);

// One table per slip and quantity (drawbar pull, then torque): a row per amplitude, a
// column per wavenumber of the grid, in its order ("-" where a cell is missing).
struct PercentChangeTable {
  double slip;
  bool torque;
  std::string title;  // "slip 0.05: mean drawbar pull of the rough run against the flat control, %"
  Table table;
};
std::vector<PercentChangeTable> percent_change_tables(const PercentChangeGrid& grid, TableFormat format);
// "+12.3 ± 4.5", with " ~" when within two standard errors of zero; "-" when missing
std::string percent_change_text(double value, double std_error);
extern const char* const kPercentChangeNote;  // what the cells mean, below the tables

// Figs. 12a, 13a: min, quartiles and max per run (view spreads).
Table spread_table(SqliteDb& db, const std::string& study, const std::string& preset);

// Fig. 5: the means of the flat-soil drive points against slip (replicates combined).
struct SlipCurveRow {
  std::vector<std::string> run_ids;  // the point's runs, replicate 0 first
  std::string experiment;
  double slip, held_slip;
  MeanWithError drawbar_pull, torque, sinkage;
};
std::vector<SlipCurveRow> slip_curve_rows(SqliteDb& db, const std::string& study, const std::string& preset);
Table slip_curve_table(const std::vector<SlipCurveRow>& rows);

}  // namespace campaign
