#include "analysis/analysis_json.hpp"

#include <cmath>

#include "engine/engine_json.hpp"

namespace granlab {
namespace {

using nlohmann::json;

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json estimate(const Estimate& e) {
  return value_sigma_json(e.value, e.sigma);
}

json points(const FrequencySeries& s) {
  json a = json::array();
  for (const FrequencyPoint& p : s.points) {
    json q = {{"f", p.f}, {"value", p.value}};
    if (s.has_sigma()) q["sigma"] = p.sigma;
    a.push_back(q);
  }
  return a;
}

json header(const std::string& quantity, bool determinable, const std::string& reason) {
  json j = {{"quantity", quantity}, {"determinable", determinable}};
  if (!determinable) j["reason"] = reason;
  return j;
}

json constant(const ConstantOverAmplitudes& c) {
  json j = estimate(c.mean);
  j["chi2"] = number(c.chi2);
  j["dof"] = c.dof;
  j["per_amplitude"] = json::array();
  for (size_t i = 0; i < c.values.size(); ++i)
    j["per_amplitude"].push_back(value_sigma_json(c.values[i], c.sigmas[i]));
  return j;
}

// Which points the line went through, and who chose them: the estimator's window, so that two
// f_c are compared over the same one (granlab analyze fc --window).
json window_json(const CriticalFrequency& r) {
  const auto& p = r.series.points;
  return {{"rule", r.window_fixed ? "fixed" : "join"},
          {"from", p[size_t(r.first_above_onset)].f},
          {"to", p[size_t(r.window_end - 1)].f},
          {"points", r.window_end - r.first_above_onset},
          {"points_above_window", int(p.size()) - r.window_end}};
}

}  // namespace

json to_json(const LineFit& f) {
  return {{"intercept", value_sigma_json(f.intercept, std::sqrt(f.cov(0, 0)))},
          {"slope", value_sigma_json(f.slope, std::sqrt(f.cov(1, 1)))},
          {"covariance", f.cov(0, 1)},
          {"chi2", f.chi2},
          {"dof", f.dof},
          {"scatter_estimated", f.scatter_estimated},
          {"scale", f.scale}};
}

json to_json(const CriticalFrequency& r) {
  json j = header(r.quantity, r.determinable, r.reason);
  j["points"] = points(r.series);
  if (r.determinable) {
    j["fc"] = estimate(r.fc);
    j["fc"]["sigma_fit"] = number(r.fc.sigma);
    j["fc"]["selection_shift"] = number(r.selection_shift);
    j["fc"]["sigma_total"] = number(r.sigma_total);
    j["fc"]["ci95"] = {r.ci95_low, r.ci95_high};
    j["line"] = to_json(r.line);
    j["above_onset_from"] = r.series.points[size_t(r.first_above_onset)].f;
    j["points_above_onset"] = r.window_end - r.first_above_onset;
    j["window"] = window_json(r);
    j["residuals"] = r.residuals;
    j["variations"] = json::array();
    for (const OnsetVariation& v : r.variations)
      j["variations"].push_back({{"change", v.change},
                                 {"points", v.points},
                                 {"fc", number(v.fc)},
                                 {"shift", number(v.shift)},
                                 {"adds_point_below_onset", v.adds_point_below_onset}});
  } else {
    if (std::isfinite(r.extrapolated)) j["extrapolated_fc"] = r.extrapolated;
    if (std::isfinite(r.below)) j["fc_below"] = r.below;
    if (std::isfinite(r.above)) j["fc_above"] = r.above;
  }
  return j;
}

json to_json(const CriticalExponent& r) {
  json j = header(r.quantity, r.determinable, r.reason);
  j["fc_used"] = value_sigma_json(r.fc, r.fc_sigma);
  if (!r.used.empty()) j["epsilon_range"] = {r.epsilon_low, r.epsilon_high};
  j["decades"] = r.decades;
  if (r.determinable) {
    j["exponent"] = estimate(r.exponent);
    j["exponent"]["sigma_fit"] = r.sigma_fit;
    j["exponent"]["sigma_from_fc"] = r.sigma_fc;
    j["exponent"]["at_fc_minus_sigma"] = number(r.at_fc_minus);
    j["exponent"]["at_fc_plus_sigma"] = number(r.at_fc_plus);
    j["exponent"]["ci95"] = {r.ci95_low, r.ci95_high};
    j["amplitude"] = estimate(r.amplitude);
    j["line"] = to_json(r.line);
    j["used"] = json::array();
    for (size_t k = 0; k < r.used.size(); ++k) {
      const FrequencyPoint& p = r.series.points[size_t(r.used[k])];
      j["used"].push_back({{"f", p.f},
                           {"epsilon", r.epsilon[k]},
                           {"value", p.value},
                           {"log_residual", r.log_residuals[k]}});
    }
  }
  return j;
}

json to_json(const PowerLawOnset& r) {
  json j = header(r.quantity, r.determinable, r.reason);
  j["points"] = r.points;
  j["f_range"] = {r.f_from, r.f_to};
  if (r.determinable) {
    j["fc"] = estimate(r.fc);
    j["fc"]["interval"] = {r.fc_low, r.fc_high};
    j["exponent"] = r.exponent;
  }
  return j;
}

json to_json(const AmplitudeScaling& r) {
  json j = header("fc", r.determinable, r.reason);
  j["theta_deg"] = r.theta_deg;
  j["amplitudes"] = json::array();
  for (const AmplitudePoint& p : r.points)
    j["amplitudes"].push_back({{"a0_m", p.a0}, {"fc_hz", p.fc}, {"fc_sigma_hz", p.fc_sigma}});
  if (!r.points.empty()) {
    j["a0_fc2"] = constant(r.a0_fc2);
    j["gamma_c"] = constant(r.gamma_c);
  }
  if (r.determinable) {
    j["slope"] = estimate(r.slope);
    j["prefactor_hz"] = estimate(r.prefactor);
    j["line"] = to_json(r.line);
    j["log_residuals"] = r.log_residuals;
  }
  return j;
}

json to_json(const Collapse& c) {
  return {{"rms_log_ratio", number(c.rms_log_ratio)},
          {"compared_points", c.compared_points},
          {"unscaled_rms_log_ratio", number(c.unscaled_rms_log_ratio)},
          {"unscaled_compared_points", c.unscaled_compared_points}};
}

json to_json(const Hysteresis& h) {
  json j = header("hysteresis", h.determinable, h.reason);
  j["unmatched_frequencies"] = h.unmatched;
  if (!h.determinable) return j;
  j["hysteretic"] = h.hysteretic;
  j["verdict"] = h.verdict;
  j["max_abs_z"] = h.max_abs_z;
  j["f_at_max"] = h.f_at_max;
  j["threshold_z"] = h.threshold;
  j["compared"] = json::array();
  for (const HysteresisPoint& p : h.points)
    j["compared"].push_back({{"f", p.f}, {"up", p.up}, {"down", p.down}, {"z", p.z}});
  return j;
}

json to_json(const std::vector<FrequencySuggestion>& s) {
  json a = json::array();
  for (const FrequencySuggestion& x : s)
    a.push_back({{"f", x.f}, {"predicted_fc_sigma", number(x.predicted_sigma)}, {"why", x.why}});
  return a;
}

}  // namespace granlab
