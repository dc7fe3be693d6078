#include "analysis/frequency_series.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/number_text.hpp"
#include "scene/field_error.hpp"

namespace granlab {

bool FrequencySeries::has_sigma() const {
  return !points.empty() && points.front().sigma > 0.0;
}

FrequencySeries validated(FrequencySeries s) {
  std::vector<FieldError> errors;
  const std::string& q = s.quantity;
  auto at = [&](size_t i, const char* field) { return q + "[" + std::to_string(i) + "]." + field; };
  size_t with_sigma = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const FrequencyPoint& p = s.points[i];
    if (!std::isfinite(p.f) || p.f <= 0.0)
      errors.push_back({at(i, "f"), number_text(p.f, 10), "a finite frequency > 0 (Hz)"});
    if (!std::isfinite(p.value))
      errors.push_back({at(i, "value"), number_text(p.value, 10), "a finite number"});
    if (!std::isfinite(p.sigma) || p.sigma < 0.0)
      errors.push_back(
          {at(i, "sigma"), number_text(p.sigma, 10), "a finite standard error >= 0 (0: none)"});
    if (p.sigma > 0.0) ++with_sigma;
  }
  if (with_sigma != 0 && with_sigma != s.points.size()) {
    for (size_t i = 0; i < s.points.size(); ++i)
      if (!(s.points[i].sigma > 0.0)) {
        errors.push_back(
            {at(i, "sigma"), number_text(s.points[i].sigma, 10),
             "a standard error > 0 like the other points' (" + std::to_string(with_sigma) + " of " +
                 std::to_string(s.points.size()) + " have one), or none on every point"});
        break;
      }
  }
  if (errors.empty()) {
    std::vector<size_t> order(s.points.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return s.points[a].f < s.points[b].f; });
    for (size_t k = 1; k < order.size(); ++k)
      if (s.points[order[k]].f == s.points[order[k - 1]].f)
        errors.push_back({at(order[k], "f"), number_text(s.points[order[k]].f, 10),
                          "a frequency not already measured (" + at(order[k - 1], "f") +
                              " has it); average repeated runs into one point first"});
    FrequencySeries sorted{s.quantity, {}};
    for (size_t i : order) sorted.points.push_back(s.points[i]);
    s = std::move(sorted);
  }
  if (!errors.empty()) throw InvalidInput(std::move(errors));
  return s;
}

}  // namespace granlab
