#include "terra/early_stop.hpp"

#include <cmath>

#include "terra/wheel_test.hpp"
#include "terra/window_stats.hpp"

namespace terra {

EarlyStop::EarlyStop(const WheelTestParams& p, const TerrainProfile& profile, std::pair<double, double> window,
                     double sample_interval)
    : enabled_(p.target_pull_error > 0 || p.target_torque_error > 0),
      pull_target_(p.target_pull_error),
      torque_target_(p.target_torque_error),
      start_(window.first),
      planned_end_(window.second),
      sample_interval_(sample_interval) {
  if (!profile.flat() && p.experiment == Experiment::kRoughDrive) {
    // whole periods only: a part-period mean is biased by where on the profile it ends
    spacing_ = profile.period() / p.forward_speed;
    first_check_ = start_ + std::max(1, p.min_periods) * spacing_;
  } else {
    spacing_ = p.early_stop_check;
    first_check_ = start_ + 0.5 * (planned_end_ - start_);
  }
}

bool EarlyStop::targets_met(double end, std::span<const double> time, std::span<const double> pull,
                            std::span<const double> torque) const {
  const auto met = [&](std::span<const double> values, double target) {
    if (!(target > 0)) return true;
    const double se = window_stats(time, values, start_, end).std_error;
    return std::isfinite(se) && se <= target;  // NaN: too few samples to say
  };
  return met(pull, pull_target_) && met(torque, torque_target_);
}

std::optional<double> EarlyStop::window_end(double now, std::span<const double> time, std::span<const double> pull,
                                            std::span<const double> torque) const {
  if (!enabled_ || now < first_check_ + spacing_ - 1e-9 || now >= planned_end_ - 1e-9) return std::nullopt;
  // the latest check at or before now; act only in the sample that reaches it
  const double k = std::floor((now - first_check_) / spacing_ + 1e-9);
  const double check = first_check_ + k * spacing_;
  if (now - check >= sample_interval_ - 1e-9) return std::nullopt;
  if (!targets_met(check, time, pull, torque) || !targets_met(check - spacing_, time, pull, torque))
    return std::nullopt;
  return check;
}

}  // namespace terra
