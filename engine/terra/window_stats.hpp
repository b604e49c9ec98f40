#pragma once
// Statistics of a measured signal over a time window (PAPER.md §5: drawbar pull,
// torque and sinkage are averaged over the last seconds or whole profile periods).
//
// Definitions, so numbers can be checked by hand:
//  - percentiles: linear interpolation between order statistics, numpy's default
//    ("linear", Hyndman & Fan type 7): with the n values sorted x[0] <= ... <= x[n-1],
//    the q-quantile is x[j] + (h - j) (x[j+1] - x[j]), h = (n - 1) q, j = floor(h).
//  - stddev: the sample standard deviation (divisor n - 1).
//  - std_error: the standard error of the mean by non-overlapping batch means. DEM
//    signals sampled at 1 kHz are strongly autocorrelated, so the naive
//    stddev / sqrt(n) understates the error by sqrt(integrated autocorrelation time).
#include <cstddef>
#include <span>
#include <vector>

namespace terra {

struct WindowStats {
  double mean, stddev, min, p05, p25, p50, p75, p95, max, std_error;
  std::size_t samples;
  int batches;  // batches behind std_error; 0 when there were too few samples (std_error NaN)
};

// Batch rule of window_stats: kWindowBatches batches of floor(n / kWindowBatches)
// consecutive samples. 20 batches sits in the 10-30 range recommended by Schmeiser
// (1982, Oper. Res. 30:556): fewer makes the error estimate itself noisy (its
// relative spread is ~1/sqrt(2 (k - 1)) = 16%), more makes each batch short next
// to the correlation time. Below kMinBatchSize samples per batch (n < 200) no
// error is reported. The batch must be longer than the signal's correlation time
// for the error to be right: at 1 kHz over a 2 s window a batch is 100 ms.
inline constexpr int kWindowBatches = 20;
inline constexpr std::size_t kMinBatchSize = 10;

// All fields of an empty span are NaN (samples 0, batches 0); stddev needs 2 samples.
// Throws std::invalid_argument on a non-finite value (a NaN would corrupt the sort).
WindowStats window_stats(std::span<const double> values);

// The statistics of values[i] for the samples whose time[i] lies in [t0, t1].
WindowStats window_stats(std::span<const double> time, std::span<const double> values, double t0,
                         double t1);

// The q-quantile (q in [0, 1]) of already sorted values, by the linear rule above.
double sorted_quantile(std::span<const double> sorted, double q);

// Standard error of the mean from `batches` non-overlapping batches of
// floor(n / batches) consecutive samples: sqrt(var(batch means) / batches), with
// the sample variance of the batch means. The n mod batches left-over samples are
// dropped from the start of the series (nearest the transient). Throws
// std::invalid_argument unless 2 <= batches <= values.size().
double batch_means_std_error(std::span<const double> values, int batches);

// The values whose time lies in [t0, t1] (inclusive), in order. Throws
// std::invalid_argument when the spans differ in length or t0 > t1.
std::vector<double> samples_in_window(std::span<const double> time,
                                      std::span<const double> values, double t0, double t1);

}  // namespace terra
