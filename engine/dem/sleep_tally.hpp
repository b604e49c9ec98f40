#pragma once
// How much of a run's soil slept (Numerics::sleeping): what a run records beside its effects.
#include <cstdint>

namespace dem {

struct SleepTally {
  std::int64_t fell_asleep = 0, woke = 0;  // events over the run
  std::int64_t checks = 0;                 // sleep/wake decisions made
  double awake_fraction_sum = 0.0;         // awake / (awake + asleep) free spheres, summed over checks
  double mean_awake_fraction() const { return checks > 0 ? awake_fraction_sum / static_cast<double>(checks) : 1.0; }
};

}  // namespace dem
