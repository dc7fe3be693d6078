// One order parameter measured at several drive frequencies: the input of every analysis.
// Validated once here, so the fits can assume finite values and distinct frequencies.
#pragma once

#include <string>
#include <vector>

namespace granlab {

struct FrequencyPoint {
  double f = 0;      // Hz
  double value = 0;  // E_kin or T_gran (any unit; the fits are scale-free)
  double sigma = 0;  // standard error; 0 = not given (then every point must leave it out)
};

struct FrequencySeries {
  std::string quantity;  // "T_gran", "E_kin": names the fields in errors and results
  std::vector<FrequencyPoint> points;
  bool has_sigma() const;
};

// Throws InvalidInput naming `<quantity>[i].f|value|sigma` for: a non-finite value, f <= 0,
// a negative or non-finite sigma, sigmas given for some points but not others, and two
// points at the same frequency. Returns the points sorted by frequency.
FrequencySeries validated(FrequencySeries s);

}  // namespace granlab
