// f_c of one amplitude (docs/model.md#critical-frequency): above onset T_gran rises linearly with
// f; fit that line to the points above onset and extrapolate it to T_gran = 0.
//
// Which points are above onset is decided by rule, from the top down: the highest points start
// the line; the next lower point joins while it lies above the line's current root and within
// the line's 99.9 % prediction interval. The first point that fails ends the range, and the
// points below it are the solid (or creeping) branch.
//
// Or the caller fixes the window: every point with window_low <= f <= window_high is on the
// line, the others are not. T_gran is convex near onset, so which points enter the line moves
// f_c: two analyses compare like with like only over the same window.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/frequency_series.hpp"
#include "analysis/line_fit.hpp"

namespace granlab {

struct OnsetOptions {
  int min_points = 3;  // points above onset a line needs
  // Prediction interval a point must fall in to join the line. 0.999, not 0.99: a series of
  // ~15 points above onset tested at 1 % each stops early in ~10 % of series, and those early
  // stops are the ones whose scatter estimate came out small (their error bars then lie).
  double join_probability = 0.999;
  // A fixed window (Hz) instead of the join rule; NaN for an open end (both NaN: the rule).
  double window_low = std::numeric_limits<double>::quiet_NaN();
  double window_high = std::numeric_limits<double>::quiet_NaN();
  bool fixed_window() const { return !std::isnan(window_low) || !std::isnan(window_high); }
};

// The same line fitted to a changed set of points: how much f_c depends on the choice.
struct OnsetVariation {
  std::string change;  // "without the lowest point", ...
  int points = 0;
  double fc = std::numeric_limits<double>::quiet_NaN();
  double shift = std::numeric_limits<double>::quiet_NaN();  // fc − the result's fc
  bool adds_point_below_onset = false;                      // not counted in selection_shift
};

struct CriticalFrequency {
  std::string quantity;
  bool determinable = false;
  std::string reason;  // why not, when not determinable
  Estimate fc;         // sigma: from the fit (the statistical error)
  double selection_shift = std::numeric_limits<double>::quiet_NaN();  // max |shift| of subsets
  double sigma_total = std::numeric_limits<double>::quiet_NaN();      // fit ⊕ selection
  double ci95_low = std::numeric_limits<double>::quiet_NaN();
  double ci95_high = std::numeric_limits<double>::quiet_NaN();
  LineFit line;
  FrequencySeries series;         // validated, sorted by f
  int first_above_onset = 0;      // index of the lowest point on the line
  int window_end = 0;             // one past the highest point on the line
  bool window_fixed = false;      // the caller's window, not the join rule
  std::vector<double> residuals;  // of every point against the line (value − line)
  std::vector<OnsetVariation> variations;
  // When not determinable, what the data do say (NaN when they say nothing):
  double extrapolated = std::numeric_limits<double>::quiet_NaN();  // root of a line not bracketed
  double below = std::numeric_limits<double>::quiet_NaN();         // f_c lies below this frequency
  double above = std::numeric_limits<double>::quiet_NaN();         // f_c lies above this frequency
};

// Throws InvalidInput for malformed points (see validated()); every other case, including
// too few points, returns a result, with determinable = false and the reason when it must.
CriticalFrequency critical_frequency(const FrequencySeries& series, const OnsetOptions& = {});

}  // namespace granlab
