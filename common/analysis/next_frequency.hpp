// Where to measure next, for an adaptive f_c search. When f_c is not yet bracketed the answer
// is the side the data leave open (from below: one point under the line's root, since one is
// all the estimator needs); otherwise it is the frequency whose new point (predicted on the
// current line, with the typical error bar) most reduces σ(f_c) — a greedy D-optimal-style
// step on the line's Fisher matrix, repeated for several suggestions — never below the
// highest point that does not join the line, where a new point could not join it either.
#pragma once

#include <string>
#include <vector>

#include "analysis/critical_frequency.hpp"

namespace granlab {

struct FrequencySuggestion {
  double f = 0;
  double predicted_sigma = 0;  // σ(f_c) expected after adding this point (0 when unknown)
  std::string why;
};

struct SearchRange {
  double f_low = 0, f_high = 0;  // Hz: never suggest outside
  double epsilon_min = 0.0;      // and from f_c (1 + ε_min) (the rounded onset lies below)
  double epsilon_max = 3.0;      // the line holds up to f_c (1 + ε_max)
  double min_spacing = 0.01;     // relative: never within this of a measured frequency
};

// Up to `count` frequencies, best first. Throws InvalidInput for a malformed range.
std::vector<FrequencySuggestion> next_frequencies(const CriticalFrequency& current,
                                                  const SearchRange& range, int count);

}  // namespace granlab
