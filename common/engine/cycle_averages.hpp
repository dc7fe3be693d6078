// E_kin and T_gran as the paper defines them: the sampled signals averaged over whole drive
// cycles after a transient (docs/model.md#cycle-averages). The uncertainty is the cycle-to-cycle
// scatter, corrected for correlation between consecutive cycles.
#pragma once

#include <utility>
#include <vector>

#include "engine/estimate.hpp"
#include "engine/sample.hpp"

namespace granlab {

struct CycleMean {
  int cycle = 0;
  int samples = 0;
  double e_kin = 0, t_gran = 0;
};

class CycleAverager final : public SampleSink {
 public:
  // The running sums, for a resumed run to continue from (drive_checkpoint.hpp).
  struct State {
    std::vector<CycleMean> cycles;
    std::vector<double> sum_e, sum_t;  // per cycle: the sums the means are divided from
  };

  CycleAverager() = default;
  explicit CycleAverager(State state) : s_(std::move(state)) {}
  const State& state() const { return s_; }

  void on_sample(const Sample& s) override;
  const std::vector<CycleMean>& cycles() const { return s_.cycles; }
  // Mean over cycles [first, first + count) of the per-cycle means, with the standard error
  // (mean_with_correlated_error).
  Estimate e_kin(int first, int count) const;
  Estimate t_gran(int first, int count) const;

 private:
  Estimate over(int first, int count, double CycleMean::*field) const;
  State s_;
};

// Mean and standard error of independent values.
Estimate mean_with_error(const std::vector<double>& values);

// Mean and standard error of a sequence whose consecutive values may be correlated (cycle
// means of a slowly relaxing layer): the independent-values error times
// sqrt((1 + ρ)/(1 − ρ)), ρ the lag-1 autocorrelation (the AR(1) model's integrated
// correlation), clamped to [0, 0.95]: anti-correlation never shrinks the error, and a nearly
// frozen sequence is not credited with more than ~6 effective values per 40. Needs 4 values to
// estimate ρ; fewer are treated as independent.
Estimate mean_with_correlated_error(const std::vector<double>& values);
double lag1_autocorrelation(const std::vector<double>& values);

}  // namespace granlab
