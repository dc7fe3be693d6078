#include "jobs/job_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "analysis/amplitude_scaling.hpp"
#include "analysis/analysis_json.hpp"
#include "engine/engine_json.hpp"
#include "scene/accuracy_presets.hpp"

namespace granlab::daemon {

FrequencySeries series_of(const std::vector<RunRecord>& runs, double amplitude, bool t_gran,
                          bool exponent_points) {
  FrequencySeries s;
  s.quantity = t_gran ? "T_gran" : "E_kin";
  bool all_sigma = true;
  for (const RunRecord& r : runs) {
    if (r.state != RunState::succeeded || r.amplitude != amplitude) continue;
    if (!exponent_points && r.purpose == RunPurpose::exponent) continue;
    const Estimate& e = t_gran ? r.t_gran : r.e_kin;
    if (e.count == 0) continue;
    // Two runs at one frequency (a repeated point): keep the first.
    if (std::any_of(s.points.begin(), s.points.end(),
                    [&](const FrequencyPoint& p) { return p.f == r.frequency; }))
      continue;
    all_sigma = all_sigma && std::isfinite(e.sigma) && e.sigma > 0;
    s.points.push_back({r.frequency, e.value, std::isfinite(e.sigma) ? e.sigma : 0});
  }
  if (!all_sigma)
    for (auto& p : s.points) p.sigma = 0;
  return validated(std::move(s));
}

AmplitudeAnalysis analyze_amplitude(const std::vector<RunRecord>& runs, double amplitude) {
  AmplitudeAnalysis a;
  a.amplitude = amplitude;
  const FrequencySeries t = series_of(runs, amplitude, true);
  a.runs = int(t.points.size());
  a.fc = critical_frequency(series_of(runs, amplitude, true, false));
  if (a.fc.determinable) {
    const double sigma = std::isfinite(a.fc.sigma_total) ? a.fc.sigma_total : a.fc.fc.sigma;
    a.t_gran = critical_exponent(t, a.fc.fc.value, sigma);
    a.e_kin = critical_exponent(series_of(runs, amplitude, false), a.fc.fc.value, sigma);
  }
  return a;
}

nlohmann::json job_cost(const std::vector<RunRecord>& runs, int grains) {
  double cpu = 0, first = INFINITY, last = -INFINITY;
  std::int64_t steps = 0, cached = 0, solid_stops = 0, converged_stops = 0;
  for (const RunRecord& r : runs) {
    cpu += r.cpu_seconds;
    steps += r.steps;
    if (r.cached_from) ++cached;
    if (r.summary.is_object() && r.summary.contains("solid_stop")) ++solid_stops;
    if (r.summary.is_object() && r.summary.contains("converged_stop")) ++converged_stops;
    if (std::isfinite(r.started_seconds)) first = std::min(first, r.started_seconds);
    if (std::isfinite(r.finished_seconds)) last = std::max(last, r.finished_seconds);
  }
  return {{"cpu_seconds", cpu},
          {"wall_seconds", last > first ? last - first : 0.0},
          {"steps", steps},
          {"grain_steps", double(steps) * grains},
          {"runs", runs.size()},
          {"cached_runs", cached},
          {"solid_stops", solid_stops},
          {"converged_stops", converged_stops}};
}

nlohmann::json job_result(JobKind kind, const Scene& scene, const std::vector<RunRecord>& runs) {
  nlohmann::json result = {{"kind", to_string(kind)}, {"cost", job_cost(runs, scene.grains.count)}};
  result["cost"]["shortcuts"] = shortcuts_of(scene);
  if (!scene.accuracy.empty()) {
    const AccuracyPreset& p = accuracy_preset(scene.accuracy);
    result["accuracy"] = {
        {"preset", p.name}, {"summary", accuracy_summary_line(p)}, {"figures", p.figures}};
    // The study measured the presets with the linear law; with another law its kn knob does
    // nothing and its error figures do not apply.
    if (scene.contact.law != ContactLawKind::linear)
      result["accuracy"]["figures_apply"] = {
          {"value", false},
          {"reason", std::string("the preset's figures were measured with contact.law \"linear\"; "
                                 "this scene uses \"") + to_string(scene.contact.law) + "\""}};
  }
  if (kind == JobKind::run) {
    const RunRecord& r = runs.front();
    result["run"] = to_json(r);
    return result;
  }
  std::set<double> amplitudes;
  for (const RunRecord& r : runs) amplitudes.insert(r.amplitude);
  std::vector<AmplitudePoint> scaling_points;
  nlohmann::json per = nlohmann::json::array();
  for (double a0 : amplitudes) {
    const AmplitudeAnalysis a = analyze_amplitude(runs, a0);
    nlohmann::json j = {{"amplitude", a0}, {"points", a.runs}};
    if (a.fc.determinable) {
      j["fc"] = value_sigma_json(a.fc.fc.value, a.fc.sigma_total);
      scaling_points.push_back({a0, a.fc.fc.value, a.fc.sigma_total});
    } else {
      j["fc"] = nullptr;
    }
    nlohmann::json ex = nlohmann::json::object();
    for (const auto& [name, e] : {std::pair{"e_kin", &a.e_kin}, std::pair{"t_gran", &a.t_gran}})
      ex[name] = (*e && (*e)->determinable)
                     ? value_sigma_json((*e)->exponent.value, (*e)->exponent.sigma)
                     : nlohmann::json(nullptr);
    j["exponents"] = ex;
    j["analysis"] = {{"fc", to_json(a.fc)}};
    if (a.e_kin) j["analysis"]["exponent_e_kin"] = to_json(*a.e_kin);
    if (a.t_gran) j["analysis"]["exponent_t_gran"] = to_json(*a.t_gran);
    per.push_back(std::move(j));
  }
  result["amplitudes"] = per;
  // The points the analysis lacks, and why: a failed run (a watchdog's diagnostic, an engine
  // error) leaves the rest of a sweep standing, and its absence is said, not hidden.
  nlohmann::json missing = nlohmann::json::array();
  for (const RunRecord& r : runs)
    if (r.state == RunState::failed || r.state == RunState::cancelled)
      missing.push_back({{"run", r.id},
                         {"amplitude", r.amplitude},
                         {"frequency", r.frequency},
                         {"state", to_string(r.state)},
                         {"error", r.error}});
  result["missing"] = missing;
  if (scaling_points.size() >= 2) {
    PocketGeometry geo;
    geo.grain_diameter = scene.grains.diameter;
    geo.bottom_diameter = scene.bottom.kind == BottomKind::glued_row ? scene.bottom.diameter : 0;
    geo.g = scene.gravity.g;
    result["scaling"] = to_json(amplitude_scaling(scaling_points, geo));
  } else {
    result["scaling"] = nullptr;
  }
  return result;
}

}  // namespace granlab::daemon
