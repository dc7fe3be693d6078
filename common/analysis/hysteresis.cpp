#include "analysis/hysteresis.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/student_t.hpp"
#include "scene/field_error.hpp"

namespace granlab {

Hysteresis hysteresis(const FrequencySeries& up_in, const FrequencySeries& down_in) {
  const FrequencySeries up = validated(up_in);
  const FrequencySeries down = validated(down_in);
  std::vector<FieldError> bad;
  for (const FrequencySeries* s : {&up, &down})
    if (!s->points.empty() && !s->has_sigma())
      bad.push_back({s->quantity + "[].sigma", "missing",
                     "a standard error on every point: a difference needs its uncertainty"});
  if (!bad.empty()) throw InvalidInput(std::move(bad));

  Hysteresis h;
  size_t j = 0;
  for (const FrequencyPoint& u : up.points) {
    while (j < down.points.size() && down.points[j].f < u.f * (1 - 1e-9)) {
      h.unmatched.push_back(down.points[j].f);
      ++j;
    }
    if (j < down.points.size() && std::abs(down.points[j].f - u.f) <= 1e-9 * u.f) {
      const FrequencyPoint& d = down.points[j++];
      const double z = (u.value - d.value) / std::hypot(u.sigma, d.sigma);
      h.points.push_back({u.f, u.value, d.value, z});
    } else {
      h.unmatched.push_back(u.f);
    }
  }
  for (; j < down.points.size(); ++j) h.unmatched.push_back(down.points[j].f);
  std::sort(h.unmatched.begin(), h.unmatched.end());
  if (h.points.empty()) {
    h.reason = "no frequency was measured in both directions";
    return h;
  }
  h.determinable = true;
  h.max_abs_z = 0;
  for (const HysteresisPoint& p : h.points)
    if (std::abs(p.z) >= h.max_abs_z) {
      h.max_abs_z = std::abs(p.z);
      h.f_at_max = p.f;
    }
  h.threshold = normal_quantile(1.0 - 0.025 / double(h.points.size()));
  h.hysteretic = h.max_abs_z > h.threshold;
  std::ostringstream v;
  v.precision(3);
  v << (h.hysteretic ? "hysteretic: " : "no hysteresis detected: ") << "largest difference "
    << h.max_abs_z << " σ at f = " << h.f_at_max << " Hz, " << (h.hysteretic ? "above" : "within")
    << " the 95 % threshold " << h.threshold << " σ for " << h.points.size()
    << " compared frequencies";
  h.verdict = v.str();
  return h;
}

}  // namespace granlab
