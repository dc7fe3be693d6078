// The inverse-variance weighted mean of several estimates of one quantity (an exponent over
// amplitudes, f_c over seeds), with the χ² of "they are all the same".
#pragma once

#include <limits>
#include <span>

#include "engine/estimate.hpp"

namespace granlab {

struct WeightedMean {
  Estimate mean;  // σ = 1/sqrt(Σ 1/σ_i²); count: the estimates used
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  int dof = 0;  // used - 1
  // σ scaled by sqrt(max(1, χ²/dof)) (Birge): the scatter between them, if larger, sets it.
  double birge_sigma() const;
};

// Estimates without a finite σ > 0 are left out (they carry no weight); none left: count 0.
WeightedMean weighted_mean(std::span<const Estimate> estimates);

// The scatter of several estimates (f_c over packings) beside the σ each reports: the
// standard deviation of their values (n - 1), their mean, and the mean of their σ.
struct SampleSpread {
  double mean = 0, standard_deviation = 0, mean_sigma = 0;
  int count = 0;
};
SampleSpread sample_spread(std::span<const Estimate> estimates);  // needs 2 or more

}  // namespace granlab
