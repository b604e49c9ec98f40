// Window statistics against hand-computed values and analytic standard errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "terra/window_stats.hpp"

using terra::batch_means_std_error;
using terra::window_stats;

namespace {

// Wilson-Hilferty (1931): the p-quantile of chi^2 with k degrees of freedom from
// the standard normal quantile z; within 2% of tables for k >= 19 and |z| <= 3.3.
double chi_square_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

// Standard normal 0.9995 quantile: 99.9% two-sided intervals, so that the dozen
// statistical checks here rarely false-alarm for another seed or standard library.
constexpr double kZ = 3.2905;

// For k batch means of i.i.d. normal data, (k - 1) s^2 / sigma^2 ~ chi^2(k - 1), so
// estimate / truth lies in this interval with 99.9% probability. Over r independent
// series, the root mean square of the ratios has r (k - 1) degrees of freedom.
std::pair<double, double> ratio_interval(int batches, int replicas = 1) {
  const double dof = replicas * (batches - 1.0);
  return {std::sqrt(chi_square_quantile(dof, -kZ) / dof),
          std::sqrt(chi_square_quantile(dof, kZ) / dof)};
}

std::vector<double> normal_samples(std::size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

// x[t] = phi x[t-1] + e[t], started from the stationary distribution, so that
// var(x) = sigma_x^2 and e has variance sigma_x^2 (1 - phi^2).
std::vector<double> ar1_samples(std::size_t n, double phi, double sigma_x, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double innovation = sigma_x * std::sqrt(1.0 - phi * phi);
  std::vector<double> x(n);
  x[0] = sigma_x * normal(rng);
  for (std::size_t t = 1; t < n; ++t) x[t] = phi * x[t - 1] + innovation * normal(rng);
  return x;
}

}  // namespace

TEST_CASE("percentiles follow numpy's linear rule on hand-computed vectors", "[stats]") {
  // sorted {1, 3, 4, 7, 10}: h = 4 q; p05 = 1 + 0.2 * 2, p95 = 7 + 0.8 * 3
  const std::vector<double> five{7.0, 1.0, 3.0, 10.0, 4.0};
  const terra::WindowStats a = window_stats(five);
  CHECK(a.min == 1.0);
  CHECK(a.max == 10.0);
  CHECK(a.p05 == Approx(1.4).epsilon(1e-14));
  CHECK(a.p25 == 3.0);
  CHECK(a.p50 == 4.0);
  CHECK(a.p75 == 7.0);
  CHECK(a.p95 == Approx(9.4).epsilon(1e-14));
  CHECK(a.mean == 5.0);                                // 25 / 5
  CHECK(a.stddev == Approx(std::sqrt(12.5)).epsilon(1e-15));  // (4+16+4+25+1) / 4
  CHECK(a.samples == 5);

  // n = 8, h = 7 q, every percentile falls between order statistics
  const std::vector<double> eight{9.0, 0.5, 20.0, 2.0, 6.0, 3.5, 2.0, 8.0};
  const terra::WindowStats b = window_stats(eight);
  CHECK(b.p05 == Approx(1.025).epsilon(1e-14));  // 0.5 + 0.35 * 1.5
  CHECK(b.p25 == Approx(2.0).epsilon(1e-14));    // 2 + 0.75 * 0
  CHECK(b.p50 == Approx(4.75).epsilon(1e-14));   // 3.5 + 0.5 * 2.5
  CHECK(b.p75 == Approx(8.25).epsilon(1e-14));   // 8 + 0.25 * 1
  CHECK(b.p95 == Approx(16.15).epsilon(1e-14));  // 9 + 0.65 * 11
  CHECK(b.mean == 6.375);                        // 51 / 8
}

TEST_CASE("small and invalid inputs give NaN or errors, never invented numbers", "[stats]") {
  const terra::WindowStats empty = window_stats(std::vector<double>{});
  CHECK(empty.samples == 0);
  CHECK(std::isnan(empty.mean));
  CHECK(std::isnan(empty.p50));
  CHECK(empty.batches == 0);

  const terra::WindowStats one = window_stats(std::vector<double>{2.5});
  CHECK(one.mean == 2.5);
  CHECK(one.p05 == 2.5);
  CHECK(one.p95 == 2.5);
  CHECK(std::isnan(one.stddev));

  // 199 samples: one short of 20 batches of 10
  const terra::WindowStats short_window = window_stats(normal_samples(199, 1.0, 3));
  CHECK(std::isnan(short_window.std_error));
  CHECK(short_window.batches == 0);
  const terra::WindowStats enough = window_stats(normal_samples(200, 1.0, 3));
  CHECK(std::isfinite(enough.std_error));
  CHECK(enough.batches == terra::kWindowBatches);

  CHECK_THROWS_AS(batch_means_std_error(std::vector<double>{1.0, 2.0}, 1),
                  std::invalid_argument);
  CHECK_THROWS_AS(batch_means_std_error(std::vector<double>{1.0, 2.0}, 3),
                  std::invalid_argument);
  CHECK_THROWS_AS(window_stats(std::vector<double>{1.0, NAN}), std::invalid_argument);
}

TEST_CASE("batch means of two constant halves give the exact standard error", "[stats]") {
  // batch means 0 and 2: sample variance 2, standard error sqrt(2 / 2) = 1
  const std::vector<double> x{5.0, 0.0, 0.0, 2.0, 2.0};  // the odd first sample is dropped
  CHECK(batch_means_std_error(x, 2) == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("batch-means error of i.i.d. normal samples matches sigma / sqrt(n)", "[stats]") {
  const std::size_t n = 20000;
  const double sigma = 2.0;
  const std::vector<double> x = normal_samples(n, sigma, 20130901);
  const double truth = sigma / std::sqrt(static_cast<double>(n));

  const terra::WindowStats s = window_stats(x);
  CHECK(s.stddev == Approx(sigma).epsilon(0.03));  // relative spread of s: 1/sqrt(2n) = 0.5%
  const auto [lo20, hi20] = ratio_interval(terra::kWindowBatches);
  CHECK(s.std_error / truth > lo20);
  CHECK(s.std_error / truth < hi20);

  const auto [lo200, hi200] = ratio_interval(200);  // more batches: a tighter check
  const double se200 = batch_means_std_error(x, 200);
  CHECK(se200 / truth > lo200);
  CHECK(se200 / truth < hi200);
}

TEST_CASE("batch-means error of an AR(1) series matches the analytic error", "[stats]") {
  // sigma_mean = sigma_x sqrt((1 + phi) / (1 - phi) / n): the naive error is
  // sqrt(19) = 4.4 times smaller at phi = 0.9.
  const std::size_t n = 200000;
  const double phi = 0.9, sigma_x = 1.5;
  const double truth = sigma_x * std::sqrt((1.0 + phi) / (1.0 - phi) / static_cast<double>(n));

  // Batches of 10^4 (default) and 2000 samples are >> the correlation time of
  // ~19 samples: the bias of the batch variance is 2 phi / (m (1 - phi)^2) / 19 < 0.5%,
  // and adjacent batch means are nearly independent, so the chi^2 interval holds.
  // Pooling 8 seeded series tightens it to about +-19% for the 20-batch default.
  const int replicas = 8;
  double sum_default = 0.0, sum_100 = 0.0;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<double> x = ar1_samples(n, phi, sigma_x, 77 + static_cast<std::uint64_t>(r));
    const terra::WindowStats s = window_stats(x);
    REQUIRE(s.batches == terra::kWindowBatches);
    sum_default += std::pow(s.std_error / truth, 2);
    const double se100 = batch_means_std_error(x, 100);
    sum_100 += std::pow(se100 / truth, 2);
    const double naive = s.stddev / std::sqrt(static_cast<double>(n));
    CHECK(naive < se100 / 3.0);
  }
  const double rms_default = std::sqrt(sum_default / replicas);
  const auto [lo20, hi20] = ratio_interval(terra::kWindowBatches, replicas);
  CHECK(rms_default > lo20);
  CHECK(rms_default < hi20);
  const double rms_100 = std::sqrt(sum_100 / replicas);
  const auto [lo100, hi100] = ratio_interval(100, replicas);
  CHECK(rms_100 > lo100);
  CHECK(rms_100 < hi100);
}

TEST_CASE("samples_in_window keeps the closed interval [t0, t1]", "[stats]") {
  const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.4};
  const std::vector<double> v{10.0, 11.0, 12.0, 13.0, 14.0};
  CHECK(terra::samples_in_window(t, v, 0.1, 0.3) == std::vector<double>{11.0, 12.0, 13.0});
  CHECK(window_stats(t, v, 0.2, 1.0).mean == 13.0);
  CHECK(terra::samples_in_window(t, v, 5.0, 6.0).empty());
  CHECK_THROWS_AS(terra::samples_in_window(t, std::vector<double>{1.0}, 0.0, 1.0),
                  std::invalid_argument);
  CHECK_THROWS_AS(terra::samples_in_window(t, v, 0.3, 0.1), std::invalid_argument);
}
