#pragma once
// Replicates combined (issue #15): the runs of one point on soil beds of different seeds
// (study/replicates.hpp) give one mean ± standard error in every table and figure, whose
// error sees both the noise inside a run and the spread between beds.
//
// The estimator (one-way random-effects model, y_i = mu + b_i + e_i: b_i the bed's
// effect, variance s_bed^2; e_i the run's window noise, variance w_i^2, which the
// batch-means standard error estimates):
//   mean  = (1/N) sum y_i
//   s^2   = sample variance of the N replicate means (N - 1 in the denominator);
//           E[s^2] = s_bed^2 + mean(w_i^2): it already holds the within-run noise
//   w^2   = mean of the runs' squared batch-means errors (the within-run part)
//   s_bed^2 = max(0, s^2 - w^2)  (the between-bed component, truncated at zero)
//   SE^2  = (s_bed^2 + w^2) / N = max(s^2, w^2) / N
// This is the ANOVA (method-of-moments) estimator of the variance of a balanced design's
// grand mean, with a negative variance component set to zero (Searle, Casella &
// McCulloch 1992, Variance Components, ch. 3; the equal-weights form of DerSimonian &
// Laird 1986). Why the truncation: with 2-4 replicates s^2 has 1-3 degrees of freedom
// and may fall below the within-run noise by chance, while w^2 comes from every run's
// batches; the combined error is never below what one bed's noise alone implies. With
// N = 1 it is the run's own batch-means error, so a study without replicates reads as
// it always did.
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "report/paper_tables.hpp"
#include "report/table.hpp"
#include "store/sqlite_db.hpp"

namespace campaign {

struct ReplicateSummary {
  int replicates = 0;
  MeanWithError combined;   // what the tables show
  double between_sd = NAN;  // s: the standard deviation of the replicate means (N >= 2)
  double within_se = NAN;   // w: root mean square of the runs' batch-means errors
};
ReplicateSummary summarize_replicates(std::span<const MeanWithError> runs);
inline MeanWithError combine_replicates(std::span<const MeanWithError> runs) {
  return summarize_replicates(runs).combined;
}

// The drawbar pull, torque and sinkage of one group of rows (anything with those three
// MeanWithError members: a table's per-run rows), each combined over the group.
struct ReplicateMeans {
  ReplicateSummary drawbar_pull, torque, sinkage;
};
template <class Row>
ReplicateMeans combine_rows(const std::vector<Row>& rows, const std::vector<std::size_t>& group) {
  std::vector<MeanWithError> dp, torque, sinkage;
  for (std::size_t i : group) {
    dp.push_back(rows[i].drawbar_pull);
    torque.push_back(rows[i].torque);
    sinkage.push_back(rows[i].sinkage);
  }
  return {summarize_replicates(dp), summarize_replicates(torque), summarize_replicates(sinkage)};
}

// The runs of one point are those whose physics fields (run_params) agree in everything
// but bed.seed. Groups of indices into run_ids, each in the order given, the groups in
// the order of their first run.
std::vector<std::vector<std::size_t>> replicate_groups(SqliteDb& db, const std::vector<std::string>& run_ids);

// One point of a study preset: its done runs' means combined.
struct PointResult {
  std::vector<std::string> run_ids;  // in study order: replicate 0 first
  std::string label, experiment;     // the first run's
  double slip = 0, amplitude = 0, wavenumber = 0, held_slip = 0;  // held slip: mean over replicates
  ReplicateSummary drawbar_pull, torque, sinkage;
};
// The done runs of view run_results for the study preset that meet `where` (an SQL
// condition on the view), as points, in order of their first run in `order_by`.
std::vector<PointResult> point_results(SqliteDb& db, const std::string& study, const std::string& preset,
                                       const std::string& where = "1", const std::string& order_by = "m.position");

// A point's runs in a table's "run" cell: the first id, and "+3" for three replicates more.
std::string runs_cell(const std::vector<std::string>& run_ids);

// `campaign export --table replicates`: per point, its beds, the combined mean ± SE of
// drawbar pull, torque and sinkage, the between-bed standard deviation s and the
// within-run error w (the question: is one run's batch-means error, w, too small?).
Table replicates_table(const std::vector<PointResult>& points, TableFormat format);
extern const char* const kReplicatesNote;

}  // namespace campaign
