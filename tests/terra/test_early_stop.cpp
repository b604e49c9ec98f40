// Early stop at a target uncertainty: the checks fall where documented (whole profile
// periods on a rough bed, every early_stop_check seconds after half the window on a
// flat one), need two met in a row, and a real run stops there with its window cut.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <vector>

#include "terra/early_stop.hpp"
#include "terra/window_stats.hpp"
#include "terra/wheel_test.hpp"
#include "wheel_fixtures.hpp"

namespace {

struct Series {
  std::vector<double> time, pull, torque;
};

// 1 kHz white noise of unit spread (a fixed LCG: the same numbers on every machine)
Series noise(double end) {
  Series s;
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int k = 1; k <= static_cast<int>(std::lround(end * 1e3)); ++k) {
    s.time.push_back(k * 1e-3);
    s.pull.push_back(std::sqrt(12.0) * (uniform() - 0.5));
    s.torque.push_back(2.0 + std::sqrt(12.0) * (uniform() - 0.5));
  }
  return s;
}

// feeds the samples one by one, as a run does: the first window end it is given
std::optional<double> first_stop(const terra::EarlyStop& stop, const Series& s) {
  for (size_t n = 1; n <= s.time.size(); ++n) {
    const auto sub = [n](const std::vector<double>& v) { return std::span<const double>(v.data(), n); };
    if (auto end = stop.window_end(s.time[n - 1], sub(s.time), sub(s.pull), sub(s.torque))) return end;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("early stop: checks at the documented times, two targets met in a row", "[terra][early_stop]") {
  const Series s = noise(5.0);
  terra::WheelTestParams p = fixtures::drive(0.2);
  p.early_stop_check = 0.25;
  // white noise: the standard error over n samples is 1/sqrt(n), 0.02 at 2,500
  SECTION("flat: no target, no stop") {
    CHECK_FALSE(terra::EarlyStop(p, {}, {1.0, 5.0}, 1e-3).enabled());
    CHECK_FALSE(first_stop(terra::EarlyStop(p, {}, {1.0, 5.0}, 1e-3), s));
  }
  SECTION("flat: a loose target stops at the first check that has one before it") {
    p.target_pull_error = 0.1;
    // checks from half the window on (3.0 s), every 0.25 s: the earliest stop is 3.25 s
    const auto end = first_stop(terra::EarlyStop(p, {}, {1.0, 5.0}, 1e-3), s);
    REQUIRE(end);
    CHECK(*end == Approx(3.25).margin(1e-12));
  }
  SECTION("flat: a target only a longer window meets, at the first two checks in a row that meet it") {
    p.target_pull_error = 0.0125;  // first met at 4.25 s (batch-means estimates scatter)
    p.target_torque_error = 1.0;
    // the oracle: window_stats at each check, 3.0, 3.25, ... 4.75 s
    std::vector<bool> met;
    for (int k = 0; k < 8; ++k)
      met.push_back(terra::window_stats(s.time, s.pull, 1.0, 3.0 + 0.25 * k).std_error <= 0.0125);
    std::optional<double> expected;
    for (int k = 1; k < 8 && !expected; ++k)
      if (met[k] && met[k - 1]) expected = 3.0 + 0.25 * k;
    REQUIRE(expected);
    CHECK(*expected > 4.25);  // not met at once, and met alone at 4.25 s: two in a row
    const auto end = first_stop(terra::EarlyStop(p, {}, {1.0, 5.0}, 1e-3), s);
    REQUIRE(end);
    CHECK(*end == Approx(*expected).margin(1e-12));
  }
  SECTION("flat: an unreachable target runs the whole window") {
    p.target_torque_error = 1e-4;
    CHECK_FALSE(first_stop(terra::EarlyStop(p, {}, {1.0, 5.0}, 1e-3), s));
  }
  SECTION("rough: whole periods only, after min_periods") {
    p.experiment = terra::Experiment::kRoughDrive;
    p.min_periods = 2;
    p.target_pull_error = 0.1;
    const terra::TerrainProfile profile{0.006, 2 * M_PI / 0.025, 0.0};  // 0.5 s per period at 0.05 m/s
    const auto end = first_stop(terra::EarlyStop(p, profile, {1.0, 4.0}, 1e-3), s);
    REQUIRE(end);
    CHECK(*end == Approx(1.0 + 3 * 0.5).margin(1e-12));  // checks at 2 and 3 periods: the stop at 3
  }
}

TEST_CASE("early stop: a run that reaches its target ends there, its window cut", "[terra][early_stop]") {
  terra::WheelTestParams p = fixtures::drive(0.2);  // window 0.45-0.75 s of a 0.75 s run
  p.target_pull_error = 1e3;  // any error meets it: the stop is the first allowed check
  p.early_stop_check = 0.05;
  const terra::WheelTestResult r = terra::run_wheel_test(fixtures::bed(), fixtures::coarse_mer(8.155), p, 1);
  INFO(r.status.message);
  REQUIRE(r.completed);
  CHECK(r.stopped_early);
  // checks at 0.60, 0.65, 0.70 s; a standard error needs 200 samples (0.65 s on): stop at 0.70
  CHECK(r.window_end == Approx(0.70).margin(1e-9));
  CHECK(r.simulated_time == Approx(0.70).margin(2e-3));
  // samples every 33 steps of 3e-5 s (0.99 ms) over the 0.25 s window
  CHECK(r.stats.at("drawbar_pull").samples == Approx(0.25 / 0.99e-3).margin(1.5));
  CHECK_THAT(r.tracking_message, Catch::Matchers::Contains("stopped early at t = 0.7"));
}
