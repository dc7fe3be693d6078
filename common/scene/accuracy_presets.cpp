#include "scene/accuracy_presets.hpp"

#include <cmath>
#include <cstdio>

#include "scene/field_error.hpp"
#include "scene/scene_presets.hpp"

namespace granlab {

using nlohmann::json;

namespace {

// The knobs a preset sets, as a scene patch: every preset sets all of them, so that a preset
// means the same whatever scene preset it is applied over.
struct Knobs {
  double kn;
  const char* integrator;
  json steps;  // {integrator: steps per contact}; one not listed (or all, for {}) uses "auto"
  int transient, measured;
  bool stop_when_solid;
};

json steps_for(const json& steps, const std::string& integrator) {
  return steps.contains(integrator) ? steps[integrator] : json("auto");
}

json patch_of(const Knobs& k) {
  return {{"contact", {{"kn", k.kn}}},
          {"integrator",
           {{"kind", k.integrator}, {"steps_per_contact", steps_for(k.steps, k.integrator)}}},
          {"run",
           {{"transient_cycles", k.transient},
            {"measured_cycles", k.measured},
            {"samples_per_cycle", 100},
            {"stop_when_solid", k.stop_when_solid}}}};
}

AccuracyPreset preset(const char* name, const char* description, const Knobs& k, double tolerance) {
  return {name, description, patch_of(k), k.steps, tolerance, {}};
}

std::vector<AccuracyPreset> build() {
  const json figures = json::parse(accuracy_figures_text());
  // t_c/25 (Gear: t_c/40; its stability floor with six contacts at e_n = 0.75 is t_c/36.3):
  // e_n averaged over where in a step a contact starts is within 0.1 % (Gear 0.25 %), the
  // worst start within 2.2 %, where "auto" holds every start to 1 % (t_c/50, Gear t_c/80;
  // bench/restitution_by_touch_phase). Grains touch at random points of a step, so the mean
  // is what a layer feels: at k_n = 1e6 the 3 cm search moved f_c by +0.85 % (1.0 sigma) in
  // 0.53x the wall (docs/PERFORMANCE.md, docs/ACCURACY.md#presets).
  const json coarse = {{"verlet", 25}, {"gear5", 40}};
  std::vector<AccuracyPreset> out = {
      preset("quick",
             "a first look: springs 100x softer than the paper's, velocity Verlet at t_c/25, "
             "1 + 3 cycles, solid runs stopped early",
             {1e4, "verlet", coarse, 1, 3, true}, 0.03),
      preset("standard",
             "results to quote with their error bars: springs 10x softer than the paper's, "
             "velocity Verlet at t_c/25, 1 + 5 cycles, solid runs stopped early",
             {1e5, "verlet", coarse, 1, 5, true}, 0.02),
      // standard's shortcuts at the paper's springs: the accuracy study's reference, and the
      // study preset whose verdicts do not rest on soft springs (issue 37).
      preset("stiff",
             "the paper's springs (k_n = 1e6 N/m) with standard's shortcuts: velocity Verlet "
             "at t_c/25, 1 + 5 cycles, solid runs stopped early",
             {1e6, "verlet", coarse, 1, 5, true}, 0.02),
      preset("paper",
             "the paper's own settings: k_n = 1e6 N/m, Gear predictor-corrector (dt \"auto\"), "
             "5 + 10 cycles, every run to its end",
             {1e6, "gear5", json::object(), 5, 10, false}, 0.02),
  };
  for (auto& p : out) p.figures = figures.value(p.name, json::object());
  return out;
}

std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g %%", 100 * x);
  return b;
}

}  // namespace

const std::vector<AccuracyPreset>& accuracy_presets() {
  static const std::vector<AccuracyPreset> presets = build();
  return presets;
}

std::vector<std::string> accuracy_preset_names() {
  std::vector<std::string> n;
  for (const auto& p : accuracy_presets()) n.push_back(p.name);
  return n;
}

json patch_for(const AccuracyPreset& p, const json& user) {
  json patch = p.scene_patch;
  if (!user.is_object() || !user.contains("integrator") || !user["integrator"].is_object())
    return patch;
  const json& ui = user["integrator"];
  if (!ui.contains("kind") || !ui["kind"].is_string() || ui.contains("steps_per_contact") ||
      ui.contains("dt"))
    return patch;
  patch["integrator"]["steps_per_contact"] =
      steps_for(p.steps_per_contact, ui["kind"].get<std::string>());
  return patch;
}

const AccuracyPreset& accuracy_preset(std::string_view name) {
  for (const auto& p : accuracy_presets())
    if (p.name == name) return p;
  throw InvalidInput({{"accuracy", json(std::string(name)).dump(),
                       accuracy_preset_choices() + " (granlab presets)"}});
}

std::string accuracy_preset_choices() {
  const auto names = accuracy_preset_names();
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) s += i + 1 == names.size() ? " or " : ", ";
    s += "\"" + names[i] + "\"";
  }
  return s;
}

std::string accuracy_summary_line(const AccuracyPreset& p) {
  const json& f = p.figures;
  std::string s = p.name + ": ";
  if (!f.is_object() || !f.contains("fc_error") || f["fc_error"].is_null()) {
    s += "error not measured";
    if (f.is_object() && f.contains("why")) s += " (" + f["why"].get<std::string>() + ")";
  } else {
    s += "f_c within " + percent(f["fc_error"]);
    // One seed's error: its sigma says how far the figure itself can be trusted.
    if (f.value("fc_error_sigma", json()).is_number())
      s += " (± " + percent(f["fc_error_sigma"]) + ")";
    s += " of the study's reference";
    if (f.contains("reference")) s += " (" + f["reference"].get<std::string>() + ")";
    if (f.contains("fc_sigma")) s += ", its own σ " + percent(f["fc_sigma"]);
    char b[96];
    if (f.value("lambda_e_error", json()).is_number() &&
        f.value("lambda_t_error", json()).is_number()) {
      std::snprintf(b, sizeof b, ", λ(E_kin) within %.2f, λ(T_gran) within %.2f",
                    f["lambda_e_error"].get<double>(), f["lambda_t_error"].get<double>());
      s += b;
    }
  }
  if (f.is_object() && f.value("cpu_seconds_per_amplitude", json()).is_number()) {
    char b[96];
    std::snprintf(b, sizeof b, ", %s%.0f CPU-min per amplitude",
                  f.value("cost_estimated", false) ? "~" : "",
                  f["cpu_seconds_per_amplitude"].get<double>() / 60.0);
    s += b;
    if (f.value("runs_per_amplitude", json()).is_number())
      s += " (" + std::to_string(f["runs_per_amplitude"].get<int>()) + " runs)";
    if (f.value("cost_estimated", false)) s += " (estimated, not run)";
  }
  if (f.is_object() && f.contains("measured"))
    s += " [docs/ACCURACY.md, " + f["measured"].get<std::string>() + "]";
  return s;
}

json to_json(const AccuracyPreset& p) {
  return {{"name", p.name},
          {"description", p.description},
          {"knobs", p.scene_patch},
          {"steps_per_contact_by_integrator", p.steps_per_contact},
          {"fc_tolerance", p.fc_tolerance},
          {"figures", p.figures},
          {"summary", accuracy_summary_line(p)}};
}

json shortcuts_of(const Scene& s) {
  static const json paper = preset_json("ristow1997");
  json out = json::array();
  auto add = [&](const char* knob, json value, json reference) {
    out.push_back({{"knob", knob}, {"value", std::move(value)}, {"paper", std::move(reference)}});
  };
  // The Hertz law reads no kn: the law itself is then the departure from the paper.
  if (s.contact.law != ContactLawKind::linear)
    add("contact.law", to_string(s.contact.law), "linear");
  else if (s.contact.kn < paper["contact"]["kn"].get<double>())
    add("contact.kn", s.contact.kn, paper["contact"]["kn"]);
  if (s.integrator.kind != IntegratorKind::gear5)
    add("integrator.kind", to_string(s.integrator.kind), "gear5");
  if (s.integrator.steps_per_contact)
    add("integrator.steps_per_contact", *s.integrator.steps_per_contact, "auto");
  if (s.integrator.dt) add("integrator.dt", *s.integrator.dt, "auto");
  const json& run = paper["run"];
  if (s.run.transient_cycles < run["transient_cycles"].get<int>())
    add("run.transient_cycles", s.run.transient_cycles, run["transient_cycles"]);
  if (s.run.measured_cycles < run["measured_cycles"].get<int>())
    add("run.measured_cycles", s.run.measured_cycles, run["measured_cycles"]);
  if (s.run.samples_per_cycle < run["samples_per_cycle"].get<int>())
    add("run.samples_per_cycle", s.run.samples_per_cycle, run["samples_per_cycle"]);
  if (s.run.stop_when_solid) add("run.stop_when_solid", true, false);
  // The paper averages every run over all its measured cycles.
  if (s.run.target_sigma) add("run.target_sigma", *s.run.target_sigma, nullptr);
  return out;
}

}  // namespace granlab
