#include "engine/cycle_averages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granlab {

void CycleAverager::on_sample(const Sample& s) {
  if (s.cycle < 0) return;
  while (int(s_.cycles.size()) <= s.cycle) {
    s_.cycles.push_back({int(s_.cycles.size()), 0, 0.0, 0.0});
    s_.sum_e.push_back(0.0);
    s_.sum_t.push_back(0.0);
  }
  CycleMean& c = s_.cycles[s.cycle];
  s_.sum_e[s.cycle] += s.e_kin;
  s_.sum_t[s.cycle] += s.t_gran;
  ++c.samples;
  c.e_kin = s_.sum_e[s.cycle] / c.samples;
  c.t_gran = s_.sum_t[s.cycle] / c.samples;
}

Estimate mean_with_error(const std::vector<double>& v) {
  Estimate e;
  e.count = int(v.size());
  if (v.empty()) {
    e.value = e.sigma = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double sum = 0;
  for (double x : v) sum += x;
  e.value = sum / double(v.size());
  if (v.size() < 2) {
    e.sigma = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double ss = 0;
  for (double x : v) ss += (x - e.value) * (x - e.value);
  e.sigma = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
  return e;
}

double lag1_autocorrelation(const std::vector<double>& v) {
  const size_t n = v.size();
  if (n < 2) return 0.0;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= double(n);
  double c0 = 0, c1 = 0;
  for (size_t i = 0; i < n; ++i) c0 += (v[i] - mean) * (v[i] - mean);
  for (size_t i = 1; i < n; ++i) c1 += (v[i] - mean) * (v[i - 1] - mean);
  return c0 > 0 ? c1 / c0 : 0.0;
}

Estimate mean_with_correlated_error(const std::vector<double>& v) {
  Estimate e = mean_with_error(v);
  if (v.size() < 4 || !std::isfinite(e.sigma)) return e;
  const double rho = std::clamp(lag1_autocorrelation(v), 0.0, 0.95);
  e.sigma *= std::sqrt((1.0 + rho) / (1.0 - rho));
  return e;
}

Estimate CycleAverager::over(int first, int count, double CycleMean::*field) const {
  std::vector<double> values;
  for (int c = first; c < first + count && c < int(s_.cycles.size()); ++c)
    if (s_.cycles[c].samples > 0) values.push_back(s_.cycles[c].*field);
  return mean_with_correlated_error(values);
}

Estimate CycleAverager::e_kin(int first, int count) const {
  return over(first, count, &CycleMean::e_kin);
}
Estimate CycleAverager::t_gran(int first, int count) const {
  return over(first, count, &CycleMean::t_gran);
}

}  // namespace granlab
