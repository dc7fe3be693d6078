#include "study_results.hpp"

#include <cmath>
#include <numbers>

#include "analysis/amplitude_scaling.hpp"
#include "analysis/analysis_json.hpp"
#include "analysis/critical_frequency.hpp"
#include "analysis/hysteresis.hpp"
#include "analysis/line_fit.hpp"
#include "analysis/weighted_mean.hpp"
#include "engine/engine_json.hpp"
#include "paper_figure_4a.hpp"
#include "paper_values.hpp"
#include "paper_window_comparison.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "study_cost.hpp"
#include "study_slow_hysteresis.hpp"

namespace granlab::client {

namespace {

using nlohmann::json;

// The job's one amplitude entry of its result (fc, exponents, analysis), or none.
const api::AmplitudeResult* amplitude_entry(const StudyJob& job) {
  return job.result ? job.result->first_amplitude() : nullptr;
}

// f_c of the job's amplitude, when it has one.
std::optional<Estimate> fc_of(const StudyJob& job) {
  const api::AmplitudeResult* a = amplitude_entry(job);
  return a ? a->fc : std::nullopt;
}

struct Point {
  double f, e_kin, t_gran;
};
std::vector<Point> points_of(const StudyJob& job) {
  std::vector<Point> p;
  for (const api::RunReply& r : job.runs)
    if (r.succeeded() && r.e_kin && r.t_gran)
      p.push_back({r.frequency, r.e_kin->value, r.t_gran->value});
  std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.f < b.f; });
  return p;
}

// Weighted mean over amplitudes of one exponent, with the χ² of "the same at every A0".
json exponent_mean(const json& amplitudes, const char* name) {
  std::vector<Estimate> v;
  for (const json& a : amplitudes)
    if (const auto e = estimate_from_json(a["exponents"][name])) v.push_back(*e);
  const WeightedMean m = weighted_mean(v);
  if (m.mean.count == 0) return nullptr;
  json j = value_sigma_json(m.mean.value, m.mean.sigma);
  j["chi2"] = m.chi2;
  j["dof"] = m.dof;
  j["amplitudes"] = m.mean.count;
  return j;
}

// E_kin/A0 against Γ' = A0 f²/(g tan Θ) near onset (0 < ε ≤ 1 at each amplitude's own f_c):
// the straight line's zero, on the text's axis (f²) and on the figure's (ω²).
json collapse(const StudyPlan& plan, const StudyStatus& status, double tan_theta, double g) {
  std::vector<AmplitudeCurve> curves;
  std::vector<double> x, y;
  json used = json::array();
  for (double a0 : collapse_amplitudes()) {
    const auto it = status.jobs.find(amplitude_key(a0));
    if (!plan.find(amplitude_key(a0)) || it == status.jobs.end()) continue;
    const auto fc_estimate = fc_of(it->second);
    if (!fc_estimate) continue;
    const double fc = fc_estimate->value;
    AmplitudeCurve c{a0, {}, {}};
    for (const Point& p : points_of(it->second)) {
      c.f.push_back(p.f);
      c.e_kin.push_back(p.e_kin);
      const double eps = (p.f - fc) / fc;
      if (eps > 0 && eps <= 1) {
        x.push_back(a0 * p.f * p.f / (g * tan_theta));
        y.push_back(p.e_kin / a0);
      }
    }
    curves.push_back(std::move(c));
    used.push_back(a0);
  }
  json j = {{"amplitudes_m", used}, {"rule", "points with 0 < ε ≤ 1 at each amplitude's f_c"}};
  if (curves.size() >= 2) j["quality"] = to_json(collapse_quality(curves));
  const double four_pi2 = 4 * std::numbers::pi * std::numbers::pi;
  if (x.size() >= 3) {
    const LineFit line = fit_line(x, y, {});
    const Estimate zero = line.root();
    j["gamma_c_f2"] = value_sigma_json(zero.value, zero.sigma);
    j["gamma_c_omega2"] = value_sigma_json(four_pi2 * zero.value, four_pi2 * zero.sigma);
    j["points"] = int(x.size());
    // On the figure's ω² axis: E_kin/A0 = intercept + slope Γ'.
    j["line_omega2"] = {{"intercept", line.intercept}, {"slope", line.slope / four_pi2}};
  }
  // The paper's own fig. 4a points (3 and 7 cm) by the same rule at the text's f_c: where its
  // data put the zero, beside the Γ'_c ≈ 1.07 it states (its units of E_kin; Γ' is unitless).
  std::vector<double> px, py;
  for (double a0 : text_amplitudes()) {
    const double fc = paper_fc(a0)->value;
    for (const DigitizedPoint& p : paper_fig4a_ekin(a0)) {
      const double eps = (p.f_hz - fc) / fc;
      if (eps > 0 && eps <= 1) {
        px.push_back(four_pi2 * a0 * p.f_hz * p.f_hz / (g * tan_theta));
        py.push_back(p.value / (100 * a0));  // per cm of A0, as the figure's units are unknown
      }
    }
  }
  if (px.size() >= 3) {
    const LineFit line = fit_line(px, py, {});
    const Estimate zero = line.root();
    j["paper_points"] = {{"source", "its fig. 4a at 3 and 7 cm, 0 < ε ≤ 1 at the text's f_c"},
                         {"points", int(px.size())},
                         {"gamma_c_omega2", value_sigma_json(zero.value, zero.sigma)},
                         {"line_omega2", {{"intercept", line.intercept}, {"slope", line.slope}}},
                         {"units", "E_kin in the figure's units per cm of A0"}};
  }
  return j;
}

// λ above ε = 3 at 3 cm, from the high-ε sweep, against the fit below it.
json high_epsilon(const StudyStatus& status) {
  const auto sweep = status.jobs.find(kHighEpsKey);
  const auto base = status.jobs.find(amplitude_key(kBaseAmplitude));
  if (sweep == status.jobs.end() || base == status.jobs.end()) return nullptr;
  const api::AmplitudeResult* a = amplitude_entry(base->second);
  if (!a || !a->fc) return nullptr;
  const double fc = a->fc->value;
  json j = {{"fc_used", value_sigma_json(fc, a->fc->sigma)}, {"below_3", a->exponents}};
  for (const char* name : {"e_kin", "t_gran"}) {
    std::vector<double> x, y;
    for (const Point& p : points_of(sweep->second)) {
      const double eps = (p.f - fc) / fc;
      const double h = std::string(name) == "e_kin" ? p.e_kin : p.t_gran;
      if (eps >= 3 && h > 0) x.push_back(std::log(eps)), y.push_back(std::log(h));
    }
    if (x.size() < 3) {
      j["above_3"][name] = nullptr;
      continue;
    }
    const LineFit line = fit_line(x, y, {});
    j["above_3"][name] = value_sigma_json(line.slope, std::sqrt(line.cov(1, 1)));
    j["above_3"]["points"] = int(x.size());
  }
  return j;
}

// f up against f down at 3 cm, each point from the previous run's end state.
json hysteresis_of(const StudyStatus& status) {
  const auto up = status.jobs.find(hysteresis_key(true));
  const auto down = status.jobs.find(hysteresis_key(false));
  if (up == status.jobs.end() || down == status.jobs.end() || !up->second.ended_read ||
      !down->second.ended_read)
    return {{"computed", false}, {"reason", "the chained sweeps at 3 cm did not run"}};
  json j = {{"computed", true}, {"jobs", {up->second.id, down->second.id}}};
  for (const char* name : {"t_gran", "e_kin"}) {
    auto series = [&](const StudyJob& job) {
      FrequencySeries s;
      s.quantity = std::string(name) == "t_gran" ? "T_gran" : "E_kin";
      for (const api::RunReply& r : job.runs) {
        const std::optional<Estimate>& e = std::string(name) == "t_gran" ? r.t_gran : r.e_kin;
        if (r.succeeded() && e) s.points.push_back({r.frequency, e->value, sigma_or_zero(*e)});
      }
      return s;
    };
    // The transition point itself, read from each branch alone (T_gran, as the paper reads it).
    if (std::string(name) == "t_gran") {
      json fc_branch = json::object();
      for (const auto& [branch, job] :
           {std::pair{"up", &up->second}, std::pair{"down", &down->second}}) {
        try {
          const CriticalFrequency c = critical_frequency(validated(series(*job)));
          fc_branch[branch] =
              c.determinable ? value_sigma_json(c.fc.value, c.sigma_total) : json(nullptr);
        } catch (const InvalidInput&) {
          fc_branch[branch] = nullptr;
        }
      }
      const auto up_fc = estimate_from_json(fc_branch["up"]);
      const auto down_fc = estimate_from_json(fc_branch["down"]);
      if (up_fc && down_fc)
        fc_branch["difference"] = value_sigma_json(up_fc->value - down_fc->value,
                                                   std::hypot(up_fc->sigma, down_fc->sigma));
      j["fc"] = fc_branch;
    }
    try {
      j[name] = to_json(hysteresis(series(up->second), series(down->second)));
      // Where the branches part: in the fluid above f_c, or in the solid at and below it.
      const auto base_fc = fc_of(status.jobs.at(amplitude_key(kBaseAmplitude)));
      if (j[name].contains("compared") && base_fc) {
        const double fc = base_fc->value;
        double above = 0, below = 0;
        for (const json& p : j[name]["compared"])
          (p["f"].get<double>() > fc ? above : below) =
              std::max(p["f"].get<double>() > fc ? above : below, std::fabs(p["z"].get<double>()));
        j[name]["max_abs_z_above_fc"] = above;
        j[name]["max_abs_z_at_or_below_fc"] = below;
      }
    } catch (const InvalidInput& e) {
      // Runs of one measured cycle have no error bar, and the test needs them.
      j[name] = {{"determinable", false}, {"reason", e.errors().front().message()}};
    }
  }
  return j;
}

}  // namespace

json study_results(const StudyPlan& plan, const StudyStatus& status) {
  json out = {{"study", plan.name}, {"preset", plan.options.accuracy}};
  const AccuracyPreset& preset = accuracy_preset(plan.options.accuracy);
  out["accuracy"] = {{"summary", accuracy_summary_line(preset)}, {"figures", preset.figures}};
  json amplitudes = json::array();
  std::vector<AmplitudePoint> points;
  double cpu = 0;
  long long runs = 0, cached = 0;
  for (const auto& [key, job] : status.jobs) {
    if (!job.result) continue;
    cpu += job.result->cost.cpu_seconds;
    runs += job.result->cost.runs;
    cached += job.result->cost.cached_runs;
  }
  for (double a0 : plan.options.amplitudes) {
    const auto it = status.jobs.find(amplitude_key(a0));
    json entry = {
        {"A0_m", a0}, {"fc", nullptr}, {"exponents", {{"e_kin", nullptr}, {"t_gran", nullptr}}}};
    if (it != status.jobs.end()) {
      entry["job"] = it->second.id;
      entry["state"] = it->second.state;
      if (const api::AmplitudeResult* a = amplitude_entry(it->second)) {
        entry["fc"] = a->fc ? value_sigma_json(a->fc->value, a->fc->sigma) : json(nullptr);
        entry["exponents"] = a->exponents;
        if (a->fc) points.push_back({a0, a->fc->value, sigma_or_zero(*a->fc)});
      }
    }
    amplitudes.push_back(entry);
  }
  out["amplitudes"] = amplitudes;
  PocketGeometry geo;  // the preset's grains and bottom row
  if (points.size() >= 2) {
    const AmplitudeScaling s = amplitude_scaling(points, geo);
    out["scaling"] = to_json(s);
    // Γ'_c as the text writes it (f²): the figure's axis (ω²) divided by 4π².
    const double four_pi2 = 4 * std::numbers::pi * std::numbers::pi;
    out["scaling"]["gamma_c_f2"] =
        value_sigma_json(s.gamma_c.mean.value / four_pi2, s.gamma_c.mean.sigma / four_pi2);
  } else {
    out["scaling"] = nullptr;
  }
  out["exponent_means"] = {{"e_kin", exponent_mean(amplitudes, "e_kin")},
                           {"t_gran", exponent_mean(amplitudes, "t_gran")}};
  out["collapse"] = collapse(plan, status, std::tan(geo.theta()), geo.g);
  out["high_epsilon"] = high_epsilon(status);
  json sensitivity = json::object();
  const auto base = status.jobs.find(amplitude_key(kBaseAmplitude));
  json causes = json::object();
  std::vector<Estimate> seeds;  // f_c of each seed, the base's first
  const auto base_estimate = base == status.jobs.end() ? std::nullopt : fc_of(base->second);
  if (base_estimate && std::isfinite(base_estimate->sigma)) seeds.push_back(*base_estimate);
  for (const StudyItem& item : plan.items) {
    const bool cause = has_prefix(item.key, kCausePrefix);
    if (!cause && !has_prefix(item.key, kSensitivityPrefix)) continue;
    const std::string name = item.key.substr(item.key.find('/') + 1);
    json s = {{"claim", item.claim}, {"fc", nullptr}, {"shift", nullptr}};
    const auto it = status.jobs.find(item.key);
    const api::AmplitudeResult* a = it == status.jobs.end() ? nullptr : amplitude_entry(it->second);
    if (const auto fc = a ? a->fc : std::nullopt) {
      s["fc"] = value_sigma_json(fc->value, fc->sigma);
      if (base_estimate)
        s["shift"] = value_sigma_json(fc->value - base_estimate->value,
                                      std::hypot(fc->sigma, base_estimate->sigma));
      s["exponents"] = a->exponents;
      if (has_prefix(name, kSeedCausePrefix) && std::isfinite(fc->sigma)) seeds.push_back(*fc);
    }
    (cause ? causes : sensitivity)[name] = s;
  }
  out["sensitivity"] = sensitivity;
  if (seeds.size() >= 3) {
    // The scatter of f_c over seeds against the σ each search reports.
    const SampleSpread spread = sample_spread(seeds);
    const double mean = spread.mean, sd = spread.standard_deviation, sigma_mean = spread.mean_sigma;
    json values = json::array();
    for (const Estimate& e : seeds) values.push_back(value_sigma_json(e.value, e.sigma));
    causes["seeds"] = {{"fc", values},
                       {"mean", mean},
                       {"standard_deviation", sd},
                       {"mean_sigma", sigma_mean},
                       {"spread_over_sigma", sd / sigma_mean}};
  }
  out["causes"] = causes;
  out["hysteresis"] = hysteresis_of(status);
  out["hysteresis_slow"] = slow_hysteresis(plan, status);
  out["paper_window"] = paper_window_comparison(status);
  out["cost"] = study_cost(status);
  out["cost"]["cpu_seconds_this_call"] = cpu;  // the jobs' own CPU: cached runs cost nothing
  (void)runs;
  (void)cached;
  return out;
}

}  // namespace granlab::client
