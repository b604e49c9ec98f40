// The statistics of a wheel test's window (wheel_test_parts.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "terra/wheel_test_parts.hpp"
#include "terra/window_stats.hpp"

namespace terra::wheel_test_detail {

namespace {

// Did the controllers hold what was asked over the window? The worst errors, and whether
// they are within the tolerances.
void check_tracking(const WheelTestParams& p, const Targets& want, const WheelSeries& series, const Window& window,
                    WheelTestResult& result) {
  const std::vector<double>& time = series[Column::kTime];
  for (size_t k = 0; k < time.size(); ++k) {
    if (time[k] < window.first || time[k] > window.second) continue;
    if (p.experiment == Experiment::kDigging) {
      result.worst_speed_error =
          std::max(result.worst_speed_error, std::abs(series[Column::kSpin][k] - want.spin) / want.spin);
    } else {
      result.worst_slip_error = std::max(result.worst_slip_error, std::abs(series[Column::kSlip][k] - want.slip));
      result.worst_speed_error =
          std::max(result.worst_speed_error, std::abs(series[Column::kVx][k] - want.speed) / want.speed);
    }
  }
  result.tracking_ok = result.completed && result.worst_slip_error <= p.slip_tolerance &&
                       result.worst_speed_error <= p.speed_tolerance;
  std::ostringstream os;
  os << "over the window, slip within " << result.worst_slip_error << " of " << want.slip
     << " (tolerance " << p.slip_tolerance << "), "
     << (p.experiment == Experiment::kDigging ? "spin" : "speed") << " within "
     << 100 * result.worst_speed_error << " % (tolerance " << 100 * p.speed_tolerance << " %)";
  if (result.stopped_early)
    os << "; stopped early at t = " << result.window_end << " s: standard errors " << result.stats["drawbar_pull"].std_error
       << " N and " << result.stats["torque"].std_error << " N m (targets " << p.target_pull_error << " N, "
       << p.target_torque_error << " N m; 0: none)";
  result.tracking_message = os.str();
}

// Digging: the series at the stated times too (nearest sample; NaN after an early stop).
void values_at_report_times(const WheelTestParams& p, const WheelSeries& series, WheelTestResult& result) {
  if (p.report_times.empty()) return;
  const std::vector<double>& time = series[Column::kTime];
  for (const Column column : {Column::kTorque, Column::kSinkage}) {
    std::vector<double>& values = result.at_times[column_name(column)];
    for (double t : p.report_times) {
      double best = NAN, gap = INFINITY;
      if (t > result.simulated_time + p.sample_interval) {  // after an early stop: not reached
        values.push_back(NAN);
        continue;
      }
      for (size_t k = 0; k < time.size(); ++k)
        if (std::abs(time[k] - t) < gap) {
          gap = std::abs(time[k] - t);
          best = series[column][k];
        }
      values.push_back(best);
    }
  }
}

}  // namespace

void summarise_wheel_test(const WheelTestParams& p, double radius, const WheelSeries& series, const Window& window,
                          WheelTestResult& result) {
  // window statistics of every quantity
  for (size_t c = 1; c < kColumnCount; ++c)
    result.stats[column_name(column_at(c))] =
        window_stats(series[Column::kTime], series[column_at(c)], window.first, window.second);
  const double total = p.rest_time + p.ramp_time + p.hold_time;
  check_tracking(p, targets(p, radius, total), series, window, result);
  values_at_report_times(p, series, result);
}

}  // namespace terra::wheel_test_detail
