#include "study_slow_hysteresis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "analysis/relaxation.hpp"
#include "engine/engine_json.hpp"
#include "scene/accuracy_presets.hpp"
#include "study_plan.hpp"

namespace granlab::client {

namespace {

using nlohmann::json;

// One step of a chain: its frequency, per-cycle T_gran, and the cycle it stopped solid at.
struct Step {
  double f = 0;
  std::vector<double> t_gran;
  int solid_at = -1;
};

std::vector<Step> steps_of(const StudyJob& job) {
  std::vector<Step> out;
  for (const api::RunReply& r : job.runs) {
    if (!r.succeeded()) continue;
    Step s{r.frequency, r.cycle_t_gran, r.solid_stop_cycle.value_or(-1)};
    if (!s.t_gran.empty()) out.push_back(std::move(s));
  }
  return out;
}

const Step* at(const std::vector<Step>& steps, double f) {
  for (const Step& s : steps)
    if (std::fabs(s.f - f) <= 1e-9 * f) return &s;
  return nullptr;
}

// The mean of a step's cycles from `from` to its end (the last 4 if it ended before).
double late_mean(const std::vector<double>& v, int from) {
  if (int(v.size()) >= from + 2 * kSlowWindowCycles) {
    double s = 0;
    for (std::size_t i = std::size_t(from); i < v.size(); ++i) s += v[i];
    return s / double(v.size() - std::size_t(from));
  }
  return window_mean(v, from, kSlowWindowCycles);
}

std::string fmt(const char* format, double a, double b = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

}  // namespace

json slow_hysteresis(const StudyPlan& plan, const StudyStatus& status) {
  const auto base = status.jobs.find(amplitude_key(kBaseAmplitude));
  if (base == status.jobs.end() || !base->second.result)
    return {{"computed", false}, {"reason", "the 3 cm search has not ended"}};
  const api::AmplitudeResult* a = base->second.result->first_amplitude();
  if (!a || !a->fc) return {{"computed", false}, {"reason", "the 3 cm search gave no f_c"}};
  const double fc = a->fc->value;
  // The waiting times the chains' steps reach: the standard ones up to the plan's, and it.
  std::vector<int> waits;
  for (int w : slow_hysteresis_waits())
    if (w < plan.options.hysteresis_wait_cycles) waits.push_back(w);
  waits.push_back(plan.options.hysteresis_wait_cycles);
  std::vector<std::vector<double>> widths;  // [seed][wait]
  // ln(down/up) per (packing, f) over the second half of each step: the loop once relaxed.
  const int late_from = plan.options.hysteresis_wait_cycles / 2;
  std::vector<double> late;
  json late_points = json::array();
  json seeds = json::array(), curves = json::array(), relaxation = json::array();
  // ln T at the longest wait, per (direction, f), over seeds: the packings' own scatter.
  std::map<std::pair<bool, double>, std::vector<double>> last_window;
  for (int seed = 1; seed <= plan.options.hysteresis_seeds; ++seed) {
    const auto up = status.jobs.find(slow_hysteresis_key(true, seed));
    const auto down = status.jobs.find(slow_hysteresis_key(false, seed));
    if (up == status.jobs.end() || down == status.jobs.end() || up->second.state != "succeeded" ||
        down->second.state != "succeeded")
      continue;
    const std::vector<Step> su = steps_of(up->second), sd = steps_of(down->second);
    std::vector<double> per_wait;
    for (int w : waits) {
      RampPair pair;
      for (const Step& u : su)
        if (const Step* d = at(sd, u.f)) {
          const double tu = window_mean(u.t_gran, w, kSlowWindowCycles);
          const double td = window_mean(d->t_gran, w, kSlowWindowCycles);
          if (tu > 0 && td > 0) {
            pair.f.push_back(u.f);
            pair.up.push_back(tu);
            pair.down.push_back(td);
          }
        }
      if (pair.f.empty()) break;
      per_wait.push_back(loop_log_width(pair));
      if (w == waits.front() || w == waits.back())
        for (std::size_t i = 0; i < pair.f.size(); ++i)
          curves.push_back({{"seed", seed},
                            {"wait", w},
                            {"f", pair.f[i]},
                            {"up", pair.up[i]},
                            {"down", pair.down[i]}});
      if (w == waits.back())
        for (std::size_t i = 0; i < pair.f.size(); ++i) {
          last_window[{true, pair.f[i] / fc}].push_back(std::log(pair.up[i]));
          last_window[{false, pair.f[i] / fc}].push_back(std::log(pair.down[i]));
        }
    }
    if (per_wait.size() != waits.size()) continue;
    for (const Step& u : su)
      if (const Step* d = at(sd, u.f)) {
        const double tu = late_mean(u.t_gran, late_from), td = late_mean(d->t_gran, late_from);
        if (tu > 0 && td > 0) {
          late.push_back(std::log(td / tu));
          late_points.push_back({{"seed", seed}, {"f", u.f}, {"ln_down_over_up", late.back()}});
        }
      }
    widths.push_back(per_wait);
    seeds.push_back(seed);
    for (const auto* steps : {&su, &sd})
      for (const Step& s : *steps) {
        const Relaxation r = relaxation_time(s.t_gran);
        const bool known = s.solid_at >= 0 || std::isfinite(r.level);
        relaxation.push_back({{"seed", seed},
                              {"determined", known},
                              {"direction", steps == &su ? "up" : "down"},
                              {"f", s.f},
                              {"epsilon", s.f / fc - 1},
                              {"cycles", s.solid_at >= 0 ? json(s.solid_at) : json(r.cycles)},
                              {"steady", s.solid_at >= 0 || r.steady},
                              {"solid_at", s.solid_at >= 0 ? json(s.solid_at) : json(nullptr)},
                              {"measured_cycles", int(s.t_gran.size())}});
      }
  }
  if (widths.empty()) return {{"computed", false}, {"reason", "no slow chain pair has ended"}};
  const LoopAgainstWait loop = loop_against_wait(waits, widths);
  json width = json::array();
  for (std::size_t w = 0; w < waits.size(); ++w)
    width.push_back({{"wait", waits[w]},
                     {"value", loop.width[w].value},
                     {"sigma", loop.width[w].sigma},
                     {"per_seed", [&] {
                        json v = json::array();
                        for (const auto& s : widths) v.push_back(s[w]);
                        return v;
                      }()}});
  // The packings' scatter: rms over (direction, f) of the seeds' sd of ln T at the last wait.
  double ss = 0;
  int n = 0;
  for (const auto& [k, v] : last_window) {
    if (v.size() < 2) continue;
    double m = 0, q = 0;
    for (double x : v) m += x;
    m /= double(v.size());
    for (double x : v) q += (x - m) * (x - m);
    ss += q / double(v.size() - 1);
    ++n;
  }
  json out = {{"computed", true},
              {"fc", fc},
              {"seeds", seeds},
              {"waits", waits},
              {"window_cycles", kSlowWindowCycles},
              {"width", width},
              {"quantity", "T_gran: mean over the shared frequencies of ln(down/up)"},
              {"packing_scatter", n ? json(std::sqrt(ss / n)) : json(nullptr)},
              {"curves", curves},
              {"relaxation", relaxation}};
  // Where a step relaxes more slowly than one run of the preset lasts, the preset's points are
  // transients: the search's and exponent fits' points in that ε range are listed.
  const json& run = accuracy_preset(plan.options.accuracy).scene_patch["run"];
  const int preset_cycles = run["transient_cycles"].get<int>() + run["measured_cycles"].get<int>();
  double eps_lo = INFINITY, eps_hi = -INFINITY;
  for (const json& r : relaxation)
    if (r["determined"].get<bool>() &&
        (r["cycles"].get<int>() > preset_cycles || !r["steady"].get<bool>())) {
      eps_lo = std::min(eps_lo, r["epsilon"].get<double>());
      eps_hi = std::max(eps_hi, r["epsilon"].get<double>());
    }
  json slower = {{"preset_cycles", preset_cycles},
                 {"epsilon_range", nullptr},
                 {"search_points", json::array()}};
  if (eps_lo <= eps_hi) {
    slower["epsilon_range"] = {eps_lo, eps_hi};
    for (const api::RunReply& r : base->second.runs)
      if (r.succeeded()) {
        const double eps = r.frequency / fc - 1;
        if (eps >= eps_lo - 1e-9 && eps <= eps_hi + 1e-9)
          slower["search_points"].push_back(
              {{"f", r.frequency}, {"epsilon", eps}, {"purpose", r.purpose}});
      }
  }
  out["slower_than_preset"] = slower;
  if (loop.determinable)
    out["infinite_wait"] = value_sigma_json(loop.infinite_wait.value, loop.infinite_wait.sigma);
  // The verdict rests on the relaxed loop, measured: ln(down/up) over each step's second half,
  // one value per (packing, f), their mean and standard error. A loop remains when that mean
  // is beyond 2σ; else the bound is |mean| + 2σ.
  const Estimate relaxed = mean_and_standard_error(late);
  out["late_from_cycle"] = late_from;
  out["relaxed_loop"] = value_sigma_json(relaxed.value, relaxed.sigma);
  out["relaxed_loop"]["values"] = late_points;
  if (late.size() >= 4 && relaxed.sigma > 0) {
    const bool remains = std::fabs(relaxed.value) > 2 * relaxed.sigma;
    const double bound = std::fabs(relaxed.value) + 2 * relaxed.sigma;
    out["hysteretic"] = remains;
    out["verdict"] =
        remains ? fmt("hysteretic: once relaxed the loop remains, ln(down/up) = %.3g ± %.2g",
                      relaxed.value, relaxed.sigma)
                : fmt("relaxation, no hysteresis within a factor %.3g of T_gran once relaxed "
                      "(|ln(down/up)| < %.2g, 2σ)",
                      std::exp(bound), bound);
  } else {
    out["hysteretic"] = nullptr;
    out["verdict"] = "not determined: fewer than 4 (packing, f) pairs after the relaxation";
  }
  return out;
}

void slow_hysteresis_markdown(std::ostream& out, const json& s) {
  if (!s.is_object() || !s.value("computed", false)) return;
  out << "\n## Hysteresis or slow relaxation: the loop against the waiting time\n\n"
      << "Two chains through f_c at 3 cm per packing (f up and f down over f/f_c = 0.9–1.1, each "
         "step from the previous step's end state), each step "
      << s["waits"].back().get<int>() + s["window_cycles"].get<int>()
      << " cycles long. The loop at a waiting time W is ln(T_down/T_up) averaged over the "
         "frequencies, each side the mean over cycles W to W + "
      << s["window_cycles"].get<int>()
      << " after the step: a waiting time is a ramp rate. f_c = " << fmt("%.4g", s["fc"])
      << " Hz (the 3 cm search).\n\n| W (cycles) | loop per packing | mean ± σ (packings) |\n"
         "|---:|---|---|\n";
  for (const json& w : s["width"]) {
    std::string per;
    for (const json& v : w["per_seed"]) per += (per.empty() ? "" : ", ") + fmt("%.3f", v);
    out << "| " << w["wait"].get<int>() << " | " << per << " | "
        << fmt("%.3f ± %.2g", w["value"], w["sigma"]) << " |\n";
  }
  out << "\nPackings: seeds";
  for (const json& v : s["seeds"]) out << " " << v.get<int>();
  if (s["packing_scatter"].is_number())
    out << "; their own scatter of ln T_gran at one f and direction after the longest wait: "
        << fmt("%.3f", s["packing_scatter"]);
  if (s.contains("infinite_wait"))
    out << ". The loop against the wait, extrapolated as w∞ + b/(W + 2) over every "
           "(packing, wait): w∞ = "
        << fmt("%.3f ± %.2g", s["infinite_wait"]["value"], s["infinite_wait"]["sigma"]);
  const json& relaxed = s["relaxed_loop"];
  if (relaxed["value"].is_number()) {
    out << ". Once relaxed (each step's cycles " << s["late_from_cycle"].get<int>()
        << " to its end), ln(T_down/T_up) per (packing, f):";
    for (const json& v : relaxed["values"]) out << " " << fmt("%+.2f", v["ln_down_over_up"]);
    out << "; mean " << fmt("%.3f ± %.2g", relaxed["value"], relaxed["sigma"]);
  }
  out << ". Verdict: **" << s["verdict"].get<std::string>() << "**.\n\n"
      << "Relaxation time after each step (cycles until the 4-cycle means stay within 3σ of "
         "the last 12 cycles' level; a step that froze: the cycle it went solid):\n\n"
         "| ε = f/f_c − 1 | up (per packing) | down (per packing) |\n|---:|---|---|\n";
  std::map<double, std::pair<std::string, std::string>> by_eps;
  for (const json& r : s["relaxation"]) {
    const double eps = std::round(r["epsilon"].get<double>() * 1000) / 1000;
    std::string v =
        r["solid_at"].is_number()
            ? "solid at " + std::to_string(r["solid_at"].get<int>())
            : (r["steady"].get<bool>() ? "" : "≥ ") + std::to_string(r["cycles"].get<int>());
    if (!r.value("determined", true)) v = "— (run too short)";
    auto& cell = r["direction"] == "up" ? by_eps[eps].first : by_eps[eps].second;
    cell += (cell.empty() ? "" : ", ") + v;
  }
  for (const auto& [eps, c] : by_eps)
    out << "| " << fmt("%+.3f", eps) << " | " << c.first << " | " << c.second << " |\n";
  const json& slower = s["slower_than_preset"];
  if (slower["epsilon_range"].is_array()) {
    out << "\nSteps at ε = " << fmt("%+.3f", slower["epsilon_range"][0]) << " to "
        << fmt("%+.3f", slower["epsilon_range"][1]) << " take longer to relax than one run of "
        << "the preset lasts (" << slower["preset_cycles"].get<int>() << " cycles, transient and "
        << "measured): the preset's points there are transients, not steady states. Of the 3 cm "
        << "search, " << slower["search_points"].size()
        << (slower["search_points"].size() == 1 ? " point lies" : " points lie") << " there";
    std::string list;
    for (const json& p : slower["search_points"])
      list += (list.empty() ? "" : ", ") + fmt("%.4g Hz", p["f"]) + " (" +
              p["purpose"].get<std::string>() + ")";
    out << (list.empty() ? "" : ": " + list) << ".\n";
  } else {
    out << "\nEvery step whose relaxation was determined relaxed within one run of the preset ("
        << slower["preset_cycles"].get<int>() << " cycles): its points are steady states.\n";
  }
}

}  // namespace granlab::client
