#include "terra/window_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace terra {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(std::span<const double> values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Two-pass sample variance: subtracting the mean first avoids the cancellation
// of sum(x^2) - n mean^2 for signals with a large offset (e.g. a position).
double sample_variance(std::span<const double> values, double mean) {
  double sum = 0.0;
  for (const double v : values) sum += (v - mean) * (v - mean);
  return sum / static_cast<double>(values.size() - 1);
}

}  // namespace

double sorted_quantile(std::span<const double> sorted, double q) {
  if (sorted.empty()) return kNaN;
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("sorted_quantile: q = " + std::to_string(q) +
                                " is outside [0, 1]");
  }
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const auto j = static_cast<std::size_t>(std::floor(h));
  const std::size_t next = std::min(j + 1, sorted.size() - 1);
  return sorted[j] + (h - static_cast<double>(j)) * (sorted[next] - sorted[j]);
}

double batch_means_std_error(std::span<const double> values, int batches) {
  if (batches < 2 || static_cast<std::size_t>(batches) > values.size()) {
    throw std::invalid_argument("batch_means_std_error: " + std::to_string(batches) +
                                " batches for " + std::to_string(values.size()) +
                                " samples (need 2 <= batches <= samples)");
  }
  const auto k = static_cast<std::size_t>(batches);
  const std::size_t size = values.size() / k;
  const std::size_t skip = values.size() - size * k;
  std::vector<double> means(k);
  for (std::size_t b = 0; b < k; ++b) means[b] = mean_of(values.subspan(skip + b * size, size));
  const double grand = mean_of(means);
  return std::sqrt(sample_variance(means, grand) / static_cast<double>(k));
}

WindowStats window_stats(std::span<const double> values) {
  WindowStats s{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, values.size(), 0};
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("window_stats: sample " + std::to_string(i) + " of " +
                                  std::to_string(values.size()) + " is not finite");
    }
  }
  if (values.empty()) return s;

  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  s.mean = mean_of(values);
  if (values.size() >= 2) s.stddev = std::sqrt(sample_variance(values, s.mean));
  s.min = sorted.front();
  s.max = sorted.back();
  s.p05 = sorted_quantile(sorted, 0.05);
  s.p25 = sorted_quantile(sorted, 0.25);
  s.p50 = sorted_quantile(sorted, 0.50);
  s.p75 = sorted_quantile(sorted, 0.75);
  s.p95 = sorted_quantile(sorted, 0.95);
  if (values.size() >= kMinBatchSize * static_cast<std::size_t>(kWindowBatches)) {
    s.std_error = batch_means_std_error(values, kWindowBatches);
    s.batches = kWindowBatches;
  }
  return s;
}

WindowStats window_stats(std::span<const double> time, std::span<const double> values, double t0,
                         double t1) {
  const std::vector<double> window = samples_in_window(time, values, t0, t1);
  return window_stats(window);
}

std::vector<double> samples_in_window(std::span<const double> time,
                                      std::span<const double> values, double t0, double t1) {
  if (time.size() != values.size()) {
    throw std::invalid_argument("samples_in_window: " + std::to_string(time.size()) +
                                " times for " + std::to_string(values.size()) + " values");
  }
  if (!(t0 <= t1)) {
    throw std::invalid_argument("samples_in_window: empty window [" + std::to_string(t0) + ", " +
                                std::to_string(t1) + "]");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] >= t0 && time[i] <= t1) out.push_back(values[i]);
  }
  return out;
}

}  // namespace terra
