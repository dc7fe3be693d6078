#include "analyze_commands.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "analysis/analysis_json.hpp"
#include "engine/engine_json.hpp"
#include "analysis/csv_table.hpp"
#include "input_text.hpp"
#include "refusal_output.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

using nlohmann::json;

struct AnalyzeArgs {
  std::string file, second_file, curves, column = "T_gran";
  bool json = false;
  double fc = NAN, fc_sigma = 0.0;
  int next = 0;
  std::string window;  // LOW:HIGH in Hz, either end may be empty
  double grain_diameter = 0.56e-3, bottom_diameter = 0.14e-3;
};

CsvTable load(const std::string& path) {
  return CsvTable::parse(read_input_text(path), path);
}

// The series of `name` (with `name_err` as sigma when present) against f_Hz.
FrequencySeries series_of(const CsvTable& t, const std::string& name) {
  FrequencySeries s{name, {}};
  const auto& f = t.column("f_Hz");
  const auto& v = t.column(name);
  const std::vector<double>* err = t.has(name + "_err") ? &t.column(name + "_err") : nullptr;
  for (size_t i = 0; i < t.rows(); ++i) s.points.push_back({f[i], v[i], err ? (*err)[i] : 0.0});
  return s;
}

std::string pm(const Estimate& e, const char* unit = "") {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g ± %.2g%s", e.value, e.sigma, unit);
  return buf;
}

// Metres from A0_m or A0_cm.
std::vector<double> amplitudes(const CsvTable& t) {
  const auto name = t.first_of({"A0_m", "A0_cm"});
  if (!name) t.column("A0_m");  // throws, listing the columns present
  std::vector<double> a = t.column(*name);
  if (*name == "A0_cm")
    for (double& x : a) x *= 0.01;
  return a;
}

int finish(const json& out, bool as_json, bool determinable, const std::string& text) {
  if (as_json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << text;
  return determinable ? 0 : 4;
}

// --window LOW:HIGH (Hz; "1.45:", ":2.5" leave an end open) into the estimator's options.
OnsetOptions onset_options(const std::string& window) {
  OnsetOptions o;
  if (window.empty()) return o;
  const auto colon = window.find(':');
  auto end = [&](const std::string& part) -> double {
    if (part.empty()) return NAN;
    std::size_t used = 0;
    double f = NAN;
    try {
      f = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || !std::isfinite(f) || f < 0)
      throw InvalidInput(
          {{"--window", "\"" + window + "\"", "LOW:HIGH in Hz, e.g. 1.45:2.5, 1.45: or :2.5"}});
    return f;
  };
  if (colon == std::string::npos || window.find(':', colon + 1) != std::string::npos)
    end("x");  // throws: the form is wrong
  o.window_low = end(window.substr(0, colon));
  o.window_high = end(window.substr(colon + 1));
  return o;
}

int fc_command(const AnalyzeArgs& a) {
  const CsvTable t = load(a.file);
  const CriticalFrequency r = critical_frequency(series_of(t, "T_gran"), onset_options(a.window));
  json out = to_json(r);
  std::ostringstream text;
  text.precision(4);
  if (r.determinable) {
    text << "f_c = " << pm(r.fc, " Hz") << " (fit; 95 % interval " << r.ci95_low << " – "
         << r.ci95_high << " Hz) from " << out["points_above_onset"] << " T_gran points above "
         << "onset, f >= " << out["above_onset_from"] << " Hz\n"
         << "  window: " << out["window"]["from"] << " – " << out["window"]["to"] << " Hz, "
         << (r.window_fixed ? "fixed by --window" : "chosen by the join rule");
    if (const int above = out["window"]["points_above_window"]; above > 0)
      text << "; " << above << " points above it not used";
    text << "\n"
         << "  point selection moves f_c by up to " << r.selection_shift
         << " Hz; total σ = " << r.sigma_total << " Hz\n";
    for (const OnsetVariation& v : r.variations)
      text << "    " << v.change << ": " << v.fc << " Hz (" << (v.shift >= 0 ? "+" : "") << v.shift
           << ")\n";
  } else {
    text << "f_c not determinable from T_gran: " << r.reason << "\n";
  }
  if (t.has("E_kin") && r.determinable) {
    const FrequencyPoint& first = r.series.points[size_t(r.first_above_onset)];
    const PowerLawOnset e = power_law_onset(series_of(t, "E_kin"), first.f, 1e300);
    out["cross_check_e_kin"] = to_json(e);
    if (e.determinable)
      text << "  cross-check from E_kin (power-law onset, λ = " << e.exponent
           << "): f_c = " << pm(e.fc, " Hz") << "\n";
    else
      text << "  cross-check from E_kin: " << e.reason << "\n";
  }
  if (a.next > 0) {
    const double lo = r.series.points.front().f / 2, hi = r.series.points.back().f * 2;
    const auto next = next_frequencies(r, {lo, hi}, a.next);
    out["next_frequencies"] = to_json(next);
    for (const FrequencySuggestion& s : next)
      text << "  next: " << s.f << " Hz — " << s.why << "\n";
  }
  return finish(out, a.json, r.determinable, text.str());
}

int exponent_command(const AnalyzeArgs& a) {
  if (!std::isfinite(a.fc))
    throw InvalidInput({{"--fc", "missing", "the critical frequency in Hz (granlab analyze fc)"}});
  const CsvTable t = load(a.file);
  json out = {{"fc_used", value_sigma_json(a.fc, a.fc_sigma)}, {"exponent", json::object()}};
  std::ostringstream text;
  text.precision(4);
  bool all = true;
  int found = 0;
  for (const char* q : {"E_kin", "T_gran"}) {
    if (!t.has(q)) continue;
    ++found;
    const CriticalExponent r = critical_exponent(series_of(t, q), a.fc, a.fc_sigma);
    out["exponent"][q] = to_json(r);
    out["exponent"][q].erase("fc_used");
    all = all && r.determinable;
    if (r.determinable)
      text << "λ(" << q << ") = " << pm(r.exponent) << " (fit " << r.sigma_fit << ", from f_c "
           << r.sigma_fc << "; 95 % " << r.ci95_low << " – " << r.ci95_high
           << ") over ε = " << r.epsilon_low << " – " << r.epsilon_high << ", " << r.used.size()
           << " points\n";
    else
      text << "λ(" << q << ") not determinable: " << r.reason << "\n";
  }
  if (found == 0) t.column("E_kin");  // throws, naming the columns present
  return finish(out, a.json, all, text.str());
}

int scaling_command(const AnalyzeArgs& a) {
  const CsvTable t = load(a.file);
  const std::vector<double> a0 = amplitudes(t);
  const auto& fc = t.column("fc_Hz");
  const std::vector<double>* err = t.has("fc_err_Hz") ? &t.column("fc_err_Hz") : nullptr;
  std::vector<AmplitudePoint> pts;
  for (size_t i = 0; i < t.rows(); ++i) pts.push_back({a0[i], fc[i], err ? (*err)[i] : 0.0});
  const PocketGeometry geo{a.grain_diameter, a.bottom_diameter, 9.81};
  const AmplitudeScaling r = amplitude_scaling(pts, geo);
  json out = to_json(r);
  std::ostringstream text;
  text.precision(4);
  if (r.determinable)
    text << "d log f_c / d log A0 = " << pm(r.slope) << " (A0 f_c² = const: −0.5)\n";
  else
    text << "slope not determinable: " << r.reason << "\n";
  if (!pts.empty())
    text << "A0 f_c² = " << pm(r.a0_fc2.mean, " m Hz²") << "\n"
         << "Γ'_c = " << pm(r.gamma_c.mean) << " (Θ = " << r.theta_deg << "°)\n";
  if (!a.curves.empty()) {
    const CsvTable c = load(a.curves);
    const std::vector<double> ca0 = amplitudes(c);
    std::vector<AmplitudeCurve> curves;
    for (size_t i = 0; i < c.rows(); ++i) {
      if (curves.empty() || curves.back().a0 != ca0[i]) curves.push_back({ca0[i], {}, {}});
      curves.back().f.push_back(c.column("f_Hz")[i]);
      curves.back().e_kin.push_back(c.column("E_kin")[i]);
    }
    const Collapse col = collapse_quality(curves, geo);
    out["collapse"] = to_json(col);
    text << "collapse of E_kin/A0 against Γ': rms |ln ratio| " << col.rms_log_ratio
         << " (E_kin against f: " << col.unscaled_rms_log_ratio << ")\n";
  }
  return finish(out, a.json, r.determinable, text.str());
}

int hysteresis_command(const AnalyzeArgs& a) {
  const Hysteresis h =
      hysteresis(series_of(load(a.file), a.column), series_of(load(a.second_file), a.column));
  const json out = to_json(h);
  return finish(out, a.json, h.determinable,
                (h.determinable ? h.verdict : "not determinable: " + h.reason) + "\n");
}

int guarded(int (*command)(const AnalyzeArgs&), const AnalyzeArgs& a) {
  try {
    return command(a);
  } catch (const InvalidInput& e) {
    return report_refusal(e, a.json, {{"error", "input refused"}}, "input refused");
  } catch (const std::exception& e) {
    std::cerr << "granlab: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void add_analyze_commands(CLI::App& app, int& exit_code) {
  auto* an =
      app.add_subcommand("analyze",
                         "f_c, exponents, amplitude scaling and hysteresis from a CSV of measured "
                         "points (exit 4: the data do not determine the result)");
  an->require_subcommand(1);
  auto args = std::make_shared<AnalyzeArgs>();
  auto common = [&](CLI::App* c, int (*command)(const AnalyzeArgs&)) {
    c->add_option("file", args->file, "CSV with a header row, or - for standard input")->required();
    c->add_flag("--json", args->json, "machine-readable output");
    c->callback([args, command, &exit_code] { exit_code = guarded(command, *args); });
    return c;
  };
  auto* fc = common(an->add_subcommand("fc",
                                       "f_c from columns f_Hz, T_gran [T_gran_err]; "
                                       "E_kin [E_kin_err] as a cross-check"),
                    fc_command);
  fc->add_option("--next", args->next, "suggest this many frequencies to measure next");
  fc->add_option("--window", args->window,
                 "fit the line to the points in LOW:HIGH Hz only, all taken as above onset "
                 "(e.g. 1.45:2.5; an end may be left open), instead of the join rule: to "
                 "compare two series over the same window");
  auto* ex = common(an->add_subcommand("exponent",
                                       "λ of E_kin and T_gran (columns f_Hz, "
                                       "E_kin, T_gran, optional *_err)"),
                    exponent_command);
  ex->add_option("--fc", args->fc, "critical frequency (Hz)")->required();
  ex->add_option("--fc-sigma", args->fc_sigma, "its standard error (Hz), propagated");
  auto* sc = common(an->add_subcommand("scaling",
                                       "f_c against A0 (columns A0_m or A0_cm, "
                                       "fc_Hz, optional fc_err_Hz)"),
                    scaling_command);
  sc->add_option("--curves", args->curves, "CSV of A0_m|A0_cm, f_Hz, E_kin: the collapse");
  sc->add_option("--grain-diameter", args->grain_diameter, "m (the pocket angle Θ)");
  sc->add_option("--bottom-diameter", args->bottom_diameter, "m (the pocket angle Θ)");
  auto* hy = common(an->add_subcommand("hysteresis",
                                       "compare an increasing-f CSV with a "
                                       "decreasing-f CSV (needs *_err columns)"),
                    hysteresis_command);
  hy->add_option("second", args->second_file, "the decreasing-f CSV")->required();
  hy->add_option("--column", args->column, "T_gran or E_kin");
}

}  // namespace granlab
