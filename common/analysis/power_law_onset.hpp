// f_c as the onset of a power law h = A (f − f_c)^λ, all three free: the cross-check of the
// linear T_gran extrapolation from E_kin, which rises faster than linearly (λ ≈ 1.25), so a
// straight line through it would not extrapolate to f_c. For each trial f_c the best A and λ
// are a straight line in log–log; f_c minimises the residual sum of squares (a profile fit),
// and its 1σ interval is where that sum rises by the factor 1 + 1/dof (scatter estimated) or
// by Δχ² = 1 (error bars given).
#pragma once

#include <limits>
#include <string>

#include "analysis/frequency_series.hpp"
#include "analysis/line_fit.hpp"

namespace granlab {

struct PowerLawOnset {
  std::string quantity;
  bool determinable = false;
  std::string reason;
  Estimate fc;  // sigma: half the profile interval
  double fc_low = std::numeric_limits<double>::quiet_NaN();
  double fc_high = std::numeric_limits<double>::quiet_NaN();
  double exponent = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
  double f_from = 0, f_to = 0;  // range of the points used
};

// Uses the points with f in [f_from, f_to] and value > 0.
PowerLawOnset power_law_onset(const FrequencySeries& series, double f_from, double f_to);

}  // namespace granlab
