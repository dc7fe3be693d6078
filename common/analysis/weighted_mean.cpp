#include "analysis/weighted_mean.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace granlab {

double WeightedMean::birge_sigma() const {
  return mean.sigma * std::sqrt(dof > 0 ? std::max(1.0, chi2 / dof) : 1.0);
}

WeightedMean weighted_mean(std::span<const Estimate> estimates) {
  std::vector<Estimate> used;
  for (const Estimate& e : estimates)
    if (std::isfinite(e.value) && std::isfinite(e.sigma) && e.sigma > 0) used.push_back(e);
  WeightedMean m;
  m.mean.count = int(used.size());
  if (used.empty()) {
    m.mean.value = m.mean.sigma = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  double sw = 0, swx = 0;
  for (const Estimate& e : used) {
    const double w = 1.0 / (e.sigma * e.sigma);
    sw += w;
    swx += w * e.value;
  }
  m.mean.value = swx / sw;
  m.mean.sigma = std::sqrt(1.0 / sw);
  m.dof = int(used.size()) - 1;
  double chi2 = 0;
  for (const Estimate& e : used) {
    const double w = 1.0 / (e.sigma * e.sigma);
    chi2 += w * (e.value - m.mean.value) * (e.value - m.mean.value);
  }
  m.chi2 = chi2;
  return m;
}

SampleSpread sample_spread(std::span<const Estimate> estimates) {
  SampleSpread s;
  s.count = int(estimates.size());
  if (s.count < 2) {
    s.mean = s.standard_deviation = s.mean_sigma = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ss = 0;
  for (const Estimate& e : estimates) s.mean += e.value, s.mean_sigma += e.sigma;
  s.mean /= double(s.count);
  s.mean_sigma /= double(s.count);
  for (const Estimate& e : estimates) ss += (e.value - s.mean) * (e.value - s.mean);
  s.standard_deviation = std::sqrt(ss / double(s.count - 1));
  return s;
}

}  // namespace granlab
