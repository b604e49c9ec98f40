#pragma once
// Early stop at a target uncertainty (WheelTestParams::target_pull_error and
// target_torque_error): the checks a wheel test makes while its window fills.
// Stateless on purpose: every decision is computed from the samples so far, so a
// run resumed from a checkpoint decides exactly as the uninterrupted run did.
#include <optional>
#include <span>
#include <utility>

#include "terra/profile.hpp"

namespace terra {

struct WheelTestParams;

class EarlyStop {
 public:
  // sample_interval: the run's real one (a whole number of steps, so not exactly p's)
  EarlyStop(const WheelTestParams& p, const TerrainProfile& profile, std::pair<double, double> window,
            double sample_interval);

  bool enabled() const { return enabled_; }

  // Called after each sample at time `now` with the series so far: the end of the
  // window when the targets are met at this check and the one before it, else none.
  std::optional<double> window_end(double now, std::span<const double> time, std::span<const double> pull,
                                   std::span<const double> torque) const;

 private:
  bool enabled_ = false;
  double pull_target_ = 0.0, torque_target_ = 0.0;
  double start_ = 0.0, first_check_ = 0.0, spacing_ = 0.0, planned_end_ = 0.0;
  double sample_interval_ = 0.0;

  bool targets_met(double end, std::span<const double> time, std::span<const double> pull,
                   std::span<const double> torque) const;
};

}  // namespace terra
