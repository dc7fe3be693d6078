#include "analysis/cycle_averages.hpp"

#include <cmath>
#include <limits>

namespace granlab {

nlohmann::json to_json(const Estimate& e) {
  nlohmann::json j = {{"value", e.value}, {"count", e.count}};
  j["sigma"] = std::isfinite(e.sigma) ? nlohmann::json(e.sigma) : nlohmann::json(nullptr);
  return j;
}

void CycleAverager::on_sample(const Sample& s) {
  if (s.cycle < 0) return;
  while (int(cycles_.size()) <= s.cycle) {
    cycles_.push_back({int(cycles_.size()), 0, 0.0, 0.0});
    sum_e_.push_back(0.0);
    sum_t_.push_back(0.0);
  }
  CycleMean& c = cycles_[s.cycle];
  sum_e_[s.cycle] += s.e_kin;
  sum_t_[s.cycle] += s.t_gran;
  ++c.samples;
  c.e_kin = sum_e_[s.cycle] / c.samples;
  c.t_gran = sum_t_[s.cycle] / c.samples;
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

Estimate CycleAverager::over(int first, int count, double CycleMean::*field) const {
  std::vector<double> values;
  for (int c = first; c < first + count && c < int(cycles_.size()); ++c)
    if (cycles_[c].samples > 0) values.push_back(cycles_[c].*field);
  return mean_with_error(values);
}

Estimate CycleAverager::e_kin(int first, int count) const {
  return over(first, count, &CycleMean::e_kin);
}
Estimate CycleAverager::t_gran(int first, int count) const {
  return over(first, count, &CycleMean::t_gran);
}

}  // namespace granlab
