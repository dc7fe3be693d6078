#include "study_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_presets.hpp"
#include "set_assignment.hpp"

namespace granlab::client {

namespace {

// ε of the high-ε sweep: above the exponent fits' ε_max = 3, up to the paper's "very high
// excitation", half a decade for a line of its own.
const std::vector<double> kHighEpsilon = {3.0, 4.0, 5.0, 6.5, 8.0, 10.0};
// f/f_c of the hysteresis chains: through the transition, both ways.
const std::vector<double> kHysteresisRatios = {0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3};
// f/f_c of the slow chains: where the fast chains' loop is (at and below f_c), and past it.
const std::vector<double> kSlowHysteresisRatios = {0.9, 0.95, 1.0, 1.05, 1.1};

const nlohmann::json& field(const nlohmann::json& scene, const std::string& dotted) {
  const nlohmann::json* node = &scene;
  std::size_t start = 0;
  for (;;) {
    const auto dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    static const nlohmann::json none;
    if (!node->is_object() || !node->contains(part)) return none;
    node = &(*node)[part];
    if (dot == std::string::npos) return *node;
    start = dot + 1;
  }
}

// A chained sweep at 3 cm through the 3 cm search's f_c, f up (or down) over f/f_c = ratios,
// each run from the previous one's end state; null until that search has an f_c.
std::function<nlohmann::json(const api::JobResult&)> chain_through_fc(
    nlohmann::json scene, const std::vector<double>& ratios, bool up) {
  return [scene = std::move(scene), ratios, up](const api::JobResult& result) -> nlohmann::json {
    const api::AmplitudeResult* a = result.first_amplitude();
    if (!a || !a->fc) return nullptr;
    const double fc = a->fc->value;
    nlohmann::json f = nlohmann::json::array();
    for (double r : ratios) f.push_back(fc * r);
    if (!up) std::reverse(f.begin(), f.end());
    return {{"kind", "sweep"},
            {"scene", scene},
            {"amplitudes", {kBaseAmplitude}},
            {"frequencies", f},
            {"chain", true}};
  };
}

}  // namespace

std::string amplitude_name(double a0) {
  char text[48];
  std::snprintf(text, sizeof text, "A0=%gcm", std::round(a0 * 1e6) / 1e4);
  return text;
}

std::string amplitude_key(double a0) {
  return kFcSearchPrefix + amplitude_name(a0);
}

std::string channel_length_name(double length_m) {
  char name[48];
  std::snprintf(name, sizeof name, "L=%gcm", length_m * 100);
  return name;
}

const StudyItem* StudyPlan::find(const std::string& key) const {
  for (const auto& item : items)
    if (item.key == key) return &item;
  return nullptr;
}

StudyPlan study_plan(const std::string& name, const StudyOptions& o) {
  if (name != "ristow1997")
    throw InvalidInput({{"study", "\"" + name + "\"", "\"ristow1997\" (the paper's study)"}});
  accuracy_preset(o.accuracy);  // throws InvalidInput naming the presets
  StudyPlan plan{name, o, {}};
  nlohmann::json base = {{"preset", "ristow1997"}, {"accuracy", o.accuracy}};
  for (const auto& [key, value] : o.sets) set_field(base, key, value);
  auto fc_search = [](nlohmann::json scene, double a0) {
    return nlohmann::json{{"kind", "fc_search"}, {"scene", std::move(scene)}, {"amplitude", a0}};
  };
  for (double a0 : o.amplitudes)
    plan.items.push_back(
        {amplitude_key(a0), "f_c and the exponents at A0", fc_search(base, a0), "", {}});
  if (!o.sensitivity) return plan;

  // The layer's length and grains as the base scene has them (the preset's unless set).
  const nlohmann::json preset = preset_json("ristow1997");
  const nlohmann::json& set_length = field(base, "channel.length");
  const nlohmann::json& set_count = field(base, "grains.count");
  const double length =
      set_length.is_number() ? set_length.get<double>() : preset["channel"]["length"].get<double>();
  const int count =
      set_count.is_number() ? set_count.get<int>() : preset["grains"]["count"].get<int>();
  struct Variant {
    std::string key, claim;
    std::vector<std::pair<std::string, nlohmann::json>> fields;
  };
  const double paper_length = preset["channel"]["length"];  // 10.08 cm
  std::vector<Variant> variants = {{kSensitivityPrefix + kMuZeroName,
                                    "μ = 0 lowers f_c by roughly 0.5 Hz",
                                    {{"friction.mu", 0.0}, {"friction.mu_wall", 0.0}}},
                                   {kSensitivityPrefix + kMuOneName,
                                    "μ = 1 raises f_c by up to 1 Hz",
                                    {{"friction.mu", 1.0}, {"friction.mu_wall", 1.0}}},
                                   {kSensitivityPrefix + kRestitutionName,
                                    "e_n does not change f_c (it changes E_kin and T_gran)",
                                    {{"contact.restitution", 0.9}}}};
  for (double paper_l : size_check_lengths()) {
    // The same depth of layer: grains in proportion to the length.
    const double scale = paper_l / paper_length;
    variants.push_back(
        {kSensitivityPrefix + channel_length_name(paper_l),
         "the system size changes neither f_c nor E_kin and T_gran",
         {{"channel.length", length * scale}, {"grains.count", int(std::lround(count * scale))}}});
  }
  // Candidate causes of a difference from the paper's f_c at 3 cm, each a search of its own:
  // the reading of γ_n (the paper's eq. (1) has one), more measured cycles, its integrator,
  // another bottom row, the paper's own check of its shear force (a tangential spring matched
  // to glass collisions), and other seeds (is the spread of f_c larger than its σ?).
  if (o.causes) {
    variants.push_back({kCausePrefix + "damping=mean_pair",
                        "one γ_n for every contact, as eq. (1) writes it",
                        {{"contact.damping", "mean_pair"}}});
    variants.push_back({kCausePrefix + "cycles=10",
                        "10 measured cycles (the paper averages 5 to 10)",
                        {{"run.measured_cycles", 10}}});
    variants.push_back({kCausePrefix + "gear5",
                        "the paper's integrator, Gear's predictor-corrector",
                        {{"integrator.kind", "gear5"}, {"integrator.steps_per_contact", "auto"}}});
    variants.push_back({kCausePrefix + "bottom=0.12mm",
                        "a bottom row of 0.12 mm spheres instead of 0.14",
                        {{"bottom.diameter", 0.12e-3}}});
    variants.push_back({kCausePrefix + "tangential=spring",
                        "a tangential spring matched to glass (β₀ = 0.44, Foerster et al.): "
                        "the paper's check, which \"shifted slightly\" the transition",
                        {{"friction.model", "spring"}}});
    for (int seed = 2; seed <= 5; ++seed)
      variants.push_back({kCausePrefix + kSeedCausePrefix + std::to_string(seed),
                          "another random packing",
                          {{"seed", seed}}});
  }
  for (const auto& v : variants) {
    nlohmann::json scene = base;
    for (const auto& [k, value] : v.fields) set_field(scene, k, value);
    plan.items.push_back({v.key, v.claim, fc_search(scene, kBaseAmplitude), "", {}});
  }
  // The high-ε regime at 3 cm: frequencies from that amplitude's own f_c, once it is known.
  StudyItem high{
      kHighEpsKey, "another exponent for ε > 3", nullptr, amplitude_key(kBaseAmplitude), {}};
  high.plan_after = [base](const api::JobResult& result) -> nlohmann::json {
    const api::AmplitudeResult* a = result.first_amplitude();
    if (!a || !a->fc) return nullptr;
    const double fc = a->fc->value;
    nlohmann::json f = nlohmann::json::array();
    for (double e : kHighEpsilon) f.push_back(fc * (1 + e));
    return {
        {"kind", "sweep"}, {"scene", base}, {"amplitudes", {kBaseAmplitude}}, {"frequencies", f}};
  };
  if (!plan.find(high.after)) return plan;
  plan.items.push_back(std::move(high));
  // Hysteresis at 3 cm: f up and f down through f_c, each run from the previous one's end.
  for (const bool up : {true, false}) {
    StudyItem h{hysteresis_key(up),
                "no hysteresis: f increasing and decreasing give the same curve",
                nullptr,
                amplitude_key(kBaseAmplitude),
                {}};
    h.plan_after = chain_through_fc(base, kHysteresisRatios, up);
    plan.items.push_back(std::move(h));
  }
  // The same chains slowly, one per packing: each step lasts the waiting time plus a 4-cycle
  // window, and its per-cycle means give the loop at every waiting time up to it (issue 37:
  // hysteresis told from slow relaxation, and the relaxation time against ε).
  for (int seed = 1; seed <= o.hysteresis_seeds; ++seed)
    for (const bool up : {true, false}) {
      StudyItem h{slow_hysteresis_key(up, seed),
                  "no hysteresis at steady state: slow ramps, f up and f down, several packings",
                  nullptr,
                  amplitude_key(kBaseAmplitude),
                  {}};
      nlohmann::json scene = base;
      set_field(scene, "seed", seed);
      set_field(scene, "run.measured_cycles", o.hysteresis_wait_cycles + kSlowWindowCycles);
      h.plan_after = chain_through_fc(scene, kSlowHysteresisRatios, up);
      plan.items.push_back(std::move(h));
    }
  return plan;
}

}  // namespace granlab::client
