// A measured number with its standard error: the engine's cycle averages produce it, the
// analysis fits consume it. It lives in the lowest layer that needs it (docs/ARCHITECTURE.md).
#pragma once

#include <cmath>

namespace granlab {

// sigma is NaN when it cannot be estimated (one cycle); count 0 means nothing was measured.
struct Estimate {
  double value = 0;
  double sigma = 0;
  int count = 0;  // independent pieces it was estimated from
};

// Its σ as an error bar: 0 when it has none (a point of one cycle).
inline double sigma_or_zero(const Estimate& e) {
  return std::isfinite(e.sigma) ? e.sigma : 0.0;
}

}  // namespace granlab
