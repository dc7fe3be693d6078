#include "paper_window_comparison.hpp"

#include <cmath>
#include <cstdio>

#include "analysis/critical_frequency.hpp"
#include "engine/engine_json.hpp"
#include "paper_figure_4b.hpp"
#include "scene/field_error.hpp"
#include "study_plan.hpp"

namespace granlab::client {

namespace {

using nlohmann::json;

// The estimate as the study reports f_c: the fit's σ with the point selection's in quadrature.
json reading(const CriticalFrequency& c) {
  if (!c.determinable) return {{"value", nullptr}, {"sigma", nullptr}, {"reason", c.reason}};
  json j = value_sigma_json(c.fc.value, std::isfinite(c.sigma_total) ? c.sigma_total : c.fc.sigma);
  j["window_hz"] = {c.series.points[c.first_above_onset].f, c.series.points[c.window_end - 1].f};
  j["points"] = c.window_end - c.first_above_onset;
  return j;
}

// Every run of the amplitude's job that measured T_gran, with its error bar when all have one.
FrequencySeries our_points(const StudyJob& job) {
  FrequencySeries s{"T_gran", {}};
  bool all_sigma = true;
  for (const api::RunReply& r : job.runs) {
    const std::optional<Estimate>& t = r.t_gran;
    if (!r.succeeded() || !t) continue;
    const bool has_sigma = std::isfinite(t->sigma) && t->sigma > 0;
    all_sigma = all_sigma && has_sigma;
    s.points.push_back({r.frequency, t->value, has_sigma ? t->sigma : 0.0});
  }
  if (!all_sigma)
    for (auto& p : s.points) p.sigma = 0;
  return s;
}

}  // namespace

json paper_window_comparison(const StudyStatus& status) {
  json out = json::object();
  for (double a0 : text_amplitudes()) {
    const auto it = status.jobs.find(amplitude_key(a0));
    if (it == status.jobs.end() || !it->second.ended_read) continue;
    FrequencySeries paper{"T_gran", {}};
    for (const DigitizedPoint& p : paper_fig4b_tgran(a0))
      paper.points.push_back({p.f_hz, p.value, 0});
    json entry;
    try {
      const CriticalFrequency theirs = critical_frequency(validated(paper));
      entry["paper"] = reading(theirs);
      const FrequencySeries ours = validated(our_points(it->second));
      if (theirs.determinable) {
        OnsetOptions window;
        window.window_low = theirs.series.points[theirs.first_above_onset].f;
        window.window_high = theirs.series.points[theirs.window_end - 1].f;
        entry["ours"] = reading(critical_frequency(ours, window));
        const auto o = estimate_from_json(entry["ours"]), p = estimate_from_json(entry["paper"]);
        if (o && p && std::isfinite(o->sigma))
          entry["difference"] =
              value_sigma_json(o->value - p->value, std::hypot(o->sigma, p->sigma));
      }
    } catch (const InvalidInput& e) {
      entry = {{"reason", e.errors().front().message()}};
    }
    out[amplitude_name(a0)] = entry;
  }
  return out;
}

}  // namespace granlab::client
