// Sequential estimation (run.target_sigma): a run's measurement ends once the cycle means of
// E_kin and T_gran both have a standard error of at most target_sigma times their mean. A
// fluid layer's cycle means scatter by a few per cent, so it needs few cycles; a layer near
// onset, whose T_gran comes in bursts, keeps measuring up to measured_cycles.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "engine/cycle_averages.hpp"
#include "scene/scene.hpp"

namespace granlab {

// Fewer measured cycles give a standard error with one degree of freedom: its own scatter
// would decide when to stop. Three give two, and the lag-1 correlation is not estimated
// below four (mean_with_correlated_error), so three is the least that is trusted.
inline constexpr int kMinConvergedCycles = 3;

// Why a run with run.target_sigma ended before its measured_cycles: the evidence.
struct ConvergedStop {
  int measured_cycles = 0;  // cycles averaged, from run.transient_cycles on
  double target = 0;
  double e_kin_relative_sigma = 0, t_gran_relative_sigma = 0;
  std::int64_t planned_drive_steps = 0;
};

class ConvergenceWatch {
 public:
  // `allowed`: false when the caller fixes the drive's length (RunControl::drive_steps).
  ConvergenceWatch(const Scene& sc, bool allowed)
      : target_(allowed && sc.run.target_sigma ? *sc.run.target_sigma : 0.0),
        first_(sc.run.transient_cycles),
        most_(sc.run.measured_cycles) {}

  // Called after `averager` took the sample: the first sample of cycle c closes cycle c - 1.
  void on_sample(const Sample& smp, const CycleAverager& averager) {
    if (!(target_ > 0) || stop_ || smp.cycle == seen_) return;
    seen_ = smp.cycle;
    const int measured = smp.cycle - first_;
    if (measured < kMinConvergedCycles || measured >= most_) return;
    const double e = relative_sigma(averager.e_kin(first_, measured));
    const double t = relative_sigma(averager.t_gran(first_, measured));
    if (e <= target_ && t <= target_) stop_ = ConvergedStop{measured, target_, e, t};
  }

  bool stopped() const { return stop_.has_value(); }
  // The last cycle it looked at: all a watch that has not stopped remembers, for a resumed
  // run to continue from (drive_checkpoint.hpp).
  int last_cycle_seen() const { return seen_; }
  void restore(int last_cycle_seen) { seen_ = last_cycle_seen; }
  const std::optional<ConvergedStop>& evidence() const { return stop_; }

 private:
  static double relative_sigma(const Estimate& x) {
    if (!(x.count >= kMinConvergedCycles) || !(std::fabs(x.value) > 0)) return INFINITY;
    return x.sigma / std::fabs(x.value);  // NaN sigma compares false: no stop
  }

  double target_;
  int first_, most_;
  int seen_ = -1;
  std::optional<ConvergedStop> stop_;
};

}  // namespace granlab
