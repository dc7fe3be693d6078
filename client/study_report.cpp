#include "study_report.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "engine/engine_json.hpp"
#include "paper_values.hpp"
#include "study_cost.hpp"
#include "study_slow_hysteresis.hpp"

namespace granlab::client {

namespace {

using nlohmann::json;

struct Ours {
  double value = NAN, sigma = NAN;
  bool known() const { return std::isfinite(value); }
};

Ours ours(const json& j) {
  Ours o;
  if (const auto e = estimate_from_json(j)) o.value = e->value, o.sigma = e->sigma;
  return o;
}

std::string num(double x, int digits = 3) {
  if (!std::isfinite(x)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

std::string with_sigma(const Ours& o, const char* unit = "") {
  if (!o.known()) return "not determined";
  return num(o.value, 4) + " ± " + num(o.sigma, 2) + unit;
}

// Agreement in units of the combined σ (the paper's own, when it gives one).
std::string verdict(const Ours& o, double paper, std::optional<double> paper_sigma = {}) {
  if (!o.known()) return "—";
  const double s = std::hypot(std::isfinite(o.sigma) ? o.sigma : 0.0, paper_sigma.value_or(0.0));
  if (!(s > 0)) return "no σ";
  const double z = std::fabs(o.value - paper) / s;
  char b[64];
  std::snprintf(b, sizeof b, z <= 2 ? "agrees (%.1fσ)" : "**differs by %.1fσ**", z);
  return b;
}

struct Row {
  std::string claim, paper, mine, verdict;
};

class Table {
 public:
  void row(const std::string& claim, const std::string& paper, const std::string& mine,
           const std::string& v) {
    rows.push_back({claim, paper, mine, v});
  }
  std::vector<Row> rows;
};

Ours fc_of(const json& amps, double a0) {
  for (const json& a : amps)
    if (std::fabs(a["A0_m"].get<double>() - a0) < 1e-9) return ours(a["fc"]);
  return Ours{};
}

// A mean over amplitudes with the preset's measured systematic error (docs/ACCURACY.md) beside
// its statistical σ, and both in the verdict's σ: a verdict a lab can cite whichever preset.
Ours with_systematic(const Ours& o, const json& figures, const char* key) {
  const double sys = figures.is_object() && figures.value(key, json()).is_number()
                         ? figures[key].get<double>()
                         : NAN;
  Ours total = o;
  if (std::isfinite(sys)) total.sigma = std::hypot(o.sigma, sys);
  return total;
}

std::string mean_text(const Ours& o, const json& figures, const char* key) {
  if (!o.known()) return "not determined";
  std::string s = num(o.value, 4) + " ± " + num(o.sigma, 2);
  if (figures.is_object() && figures.value(key, json()).is_number())
    s += " ± " + num(figures[key].get<double>(), 2) + " (preset)";
  return s;
}

// "agrees", "differs", "hysteretic", ...: the kind of a verdict, to see whether two presets'
// verdicts on one claim are the same.
std::string verdict_kind(const std::string& v) {
  for (const char* k : {"agrees", "differs", "hysteretic", "changes", "no change"})
    if (v.find(k) != std::string::npos) return k;
  return v;
}

// What each figure holds of the paper, beside ours.
const char* figure_caption(const std::string& name) {
  if (name == "fig4a_ekin_vs_f.png" || name == "fig4b_tgran_vs_f.png")
    return "The paper's fig. 4 (a: E_kin, b: T_gran) at 3 and 7 cm: ours on the left axis, its "
           "digitized points on the right (its units, which it does not name), f_c marked (ours "
           "dashed, the text's dotted). Compare where each curve leaves zero, not the heights.";
  if (name == "fc_vs_amplitude.png")
    return "Fig. 5, f_c against A0. The paper's own 13 points are not in the source we have: its "
           "fig. 5 is an empty picture environment in ../shared/paper/ristow1997-text.tex (the "
           "plot was an external file), so they are not drawn and not digitized. Standing in "
           "for them: the text's f_c at 3 and 7 cm, its fig. 4b read by our estimator (with its "
           "error bar), and the f_c its Γ'_c = 1.07 implies at every amplitude.";
  if (name == "collapse.png")
    return "Fig. 6 on its own axis, Γ' = A0 ω²/(g tan Θ) (the text writes f²; its 1.07 is on "
           "ω²): ours at 1, 3 and 7 cm on the left, the paper's fig. 4a points at 3 and 7 cm "
           "rescaled the same way on the right, each set's line over 0 < ε ≤ 1 and its zero "
           "(dashed), the paper's stated 1.07 (dotted).";
  if (name == "hysteresis_slow.png")
    return "The slow chains: T_gran up and down against f right after each step (dotted) and "
           "after the longest wait (solid), per packing; f_c dashed.";
  return nullptr;
}

// One row per claim of the paper: the verdict table of one study's results.
std::vector<Row> verdict_rows(const json& r) {
  Table t;
  const json& amps = r["amplitudes"];
  auto fc_at = [&](double a0) { return fc_of(amps, a0); };
  const json& figures = r["accuracy"]["figures"];
  for (double a0 : {text_amplitudes()[1], text_amplitudes()[0]}) {  // 7 cm first, as before
    const Ours o = fc_at(a0);
    t.row("f_c at A0 = " + num(a0 * 100) + " cm (T_gran extrapolation)",
          num(paper_fc(a0)->value) + " Hz (the text, no σ)", with_sigma(o, " Hz"),
          verdict(o, paper_fc(a0)->value));
    // Like with like: the paper's own points and ours through one estimator, one window.
    const json& w =
        r.value("paper_window", json::object()).value(amplitude_name(a0), json::object());
    const Ours theirs = ours(w.value("paper", json())), mine = ours(w.value("ours", json()));
    if (theirs.known() && w["paper"].contains("window_hz")) {
      const json& win = w["paper"]["window_hz"];
      t.row("f_c at A0 = " + num(a0 * 100) + " cm over the paper's window (" +
                num(win[0].get<double>(), 4) + "–" + num(win[1].get<double>(), 4) +
                " Hz), both read by granlab's estimator",
            with_sigma(theirs, " Hz") + " (its fig. 4b, " +
                std::to_string(w["paper"]["points"].get<int>()) + " points)",
            with_sigma(mine, " Hz") +
                (mine.known() ? " (" + std::to_string(w["ours"]["points"].get<int>()) + " points)"
                              : std::string()),
            verdict(mine, theirs.value, theirs.sigma));
    }
  }
  const json& sc = r["scaling"];
  if (sc.is_object()) {
    const Ours slope = ours(sc.value("slope", json()));
    t.row("log f_c against log A0: slope (A0 f_c² = const.)", "−0.5", with_sigma(slope),
          verdict(slope, kPaperScalingSlope));
    const json& k = sc["a0_fc2"];
    t.row("A0 f_c² the same at every amplitude", "const.",
          with_sigma(ours(k), " m Hz²") + ", χ²/dof = " + num(k.value("chi2", NAN)) + "/" +
              std::to_string(k.value("dof", 0)),
          k.value("dof", 0) > 0 && k["chi2"].is_number()
              ? (k["chi2"].get<double>() / k["dof"].get<int>() <= 2 ? "agrees" : "**differs**")
              : "—");
    t.row("Γ'_c implied by f_c (A0 ω_c²/(g tan Θ), Θ = 11.5°)", "≈ 1.15 (from its f_c)",
          with_sigma(ours(sc["gamma_c"])), verdict(ours(sc["gamma_c"]), 1.15));
  }
  const json& col = r["collapse"];
  if (col.contains("gamma_c_omega2"))
    t.row("Γ'_c where E_kin/A0 against Γ' crosses zero (the figure's ω² axis)", "≈ 1.07",
          with_sigma(ours(col["gamma_c_omega2"])),
          verdict(ours(col["gamma_c_omega2"]), kPaperGammaC));
  // Like with like: the paper's own fig. 4a points through the same rule as ours.
  if (col.contains("gamma_c_omega2") && col.contains("paper_points")) {
    const Ours theirs = ours(col["paper_points"]["gamma_c_omega2"]);
    t.row(
        "Γ'_c where E_kin/A0 crosses zero, the paper's fig. 4a points (3, 7 cm) and ours both "
        "read by granlab's rule (0 < ε ≤ 1)",
        with_sigma(theirs) + " (" + std::to_string(col["paper_points"]["points"].get<int>()) +
            " points)",
        with_sigma(ours(col["gamma_c_omega2"])),
        verdict(ours(col["gamma_c_omega2"]), theirs.value, theirs.sigma));
  }
  const Ours le = ours(r["exponent_means"]["e_kin"]), lt = ours(r["exponent_means"]["t_gran"]);
  t.row("λ(E_kin), mean over amplitudes", "1.25 ± 0.15", mean_text(le, figures, "lambda_e_error"),
        verdict(with_systematic(le, figures, "lambda_e_error"), kPaperLambdaEkin.value,
                kPaperLambdaEkin.sigma));
  t.row("λ(T_gran), mean over amplitudes", "1.0 ± 0.15", mean_text(lt, figures, "lambda_t_error"),
        verdict(with_systematic(lt, figures, "lambda_t_error"), kPaperLambdaTgran.value,
                kPaperLambdaTgran.sigma));
  for (const char* name : {"e_kin", "t_gran"}) {
    const json& m = r["exponent_means"][name];
    if (m.is_object() && m["dof"].get<int>() > 0)
      t.row(std::string("no trend of λ(") + (name[0] == 'e' ? "E_kin" : "T_gran") + ") with A0",
            "none seen",
            "χ²/dof = " + num(m["chi2"].get<double>()) + "/" + std::to_string(m["dof"].get<int>()),
            m["chi2"].get<double>() / m["dof"].get<int>() <= 2 ? "agrees" : "**differs**");
  }
  const json& he = r["high_epsilon"];
  if (he.is_object() && he.contains("above_3")) {
    const Ours above = ours(he["above_3"]["e_kin"]), below = ours(he["below_3"]["e_kin"]);
    t.row("λ(E_kin) changes for ε > 3 at 3 cm", "another exponent",
          with_sigma(above) + " above, " + with_sigma(below) + " below",
          above.known() && below.known()
              ? (verdict(above, below.value, below.sigma).rfind("agrees", 0) == 0 ? "no change seen"
                                                                                  : "changes")
              : "—");
  }
  const json& sens = r["sensitivity"];
  struct Claim {
    std::string key;
    const char* paper;
    double expected;
  };
  std::vector<Claim> claims = {{kMuZeroName, "lower by roughly 0.5 Hz", -0.5},
                               {kMuOneName, "higher by up to 1 Hz", 1.0},
                               {kRestitutionName, "unchanged", 0.0}};
  for (double l : size_check_lengths())
    claims.push_back({channel_length_name(l), "unchanged", 0.0});
  for (const auto& c : claims) {
    if (!sens.contains(c.key)) continue;
    const Ours shift = ours(sens[c.key]["shift"]);
    std::string v = verdict(shift, c.expected);
    // "up to 1 Hz": any rise no larger than that agrees. "Roughly 0.5 Hz": within a quarter
    // of it, the paper giving no error.
    if (c.expected > 0 && shift.known() && shift.value > 0 && shift.value <= c.expected)
      v = "agrees (a rise within it)";
    if (c.expected < 0 && shift.known() &&
        std::fabs(shift.value - c.expected) <= 0.25 * -c.expected)
      v = "agrees (" + num(100 * std::fabs(shift.value / c.expected - 1), 2) +
          " % from \"roughly\", within 25 %)";
    t.row(std::string("f_c shift at 3 cm, ") + c.key, c.paper, with_sigma(shift, " Hz"), v);
  }
  const json& hy = r["hysteresis"];
  for (const char* name : {"t_gran", "e_kin"}) {
    const json h = hy.value(name, json());
    const std::string q = name[0] == 't' ? "T_gran" : "E_kin";
    if (!hy.value("computed", false) || !h.is_object() || !h.value("determinable", false)) {
      t.row("no hysteresis of " + q + " at 3 cm (f up against f down)", "none found",
            "not determined" + (h.is_object() && h.contains("reason")
                                    ? ": " + h["reason"].get<std::string>()
                                    : std::string()),
            "—");
      continue;
    }
    t.row("no hysteresis of " + q + " at 3 cm (f up against f down)", "none found",
          "largest |up − down| = " + num(h["max_abs_z"].get<double>(), 2) + "σ at " +
              num(h["f_at_max"].get<double>(), 4) + " Hz, " + std::to_string(h["compared"].size()) +
              " frequencies (threshold " + num(h["threshold_z"].get<double>(), 3) + "σ)" +
              (h.contains("max_abs_z_above_fc")
                   ? "; above f_c at most " + num(h["max_abs_z_above_fc"].get<double>(), 2) +
                         "σ, at or below it " +
                         num(h["max_abs_z_at_or_below_fc"].get<double>(), 2) + "σ"
                   : std::string()),
          h["hysteretic"].get<bool>() ? "**hysteretic**" : "agrees (none)");
  }
  if (hy.contains("fc") && hy["fc"].contains("difference"))
    t.row("the same f_c with f increasing and decreasing at 3 cm", "no hysteresis",
          "up " + with_sigma(ours(hy["fc"]["up"]), " Hz") + ", down " +
              with_sigma(ours(hy["fc"]["down"]), " Hz"),
          verdict(ours(hy["fc"]["difference"]), 0.0));
  const json& slow = r.value("hysteresis_slow", json());
  if (slow.is_object() && slow.value("computed", false)) {
    const json& w = slow["width"];
    std::string mine = "ln(T_down/T_up) " + num(w.front()["value"].get<double>(), 3) + " ± " +
                       num(w.front()["sigma"].get<double>(), 2) + " after " +
                       std::to_string(w.front()["wait"].get<int>()) + " cycles, " +
                       num(w.back()["value"].get<double>(), 3) + " ± " +
                       num(w.back()["sigma"].get<double>(), 2) + " after " +
                       std::to_string(w.back()["wait"].get<int>()) + ", " +
                       std::to_string(slow["seeds"].size()) + " packings";
    if (slow.contains("relaxed_loop") && slow["relaxed_loop"]["value"].is_number())
      mine += "; once relaxed " + with_sigma(ours(slow["relaxed_loop"]));
    const json& h = slow["hysteretic"];
    t.row("no hysteresis of T_gran at 3 cm once the layer has relaxed (slow ramps)", "none found",
          mine,
          h.is_boolean() ? (h.get<bool>() ? "**hysteretic**"
                                          : "agrees (" + slow["verdict"].get<std::string>() + ")")
                         : "— (" + slow["verdict"].get<std::string>() + ")");
  }
  return t.rows;
}

}  // namespace

std::string study_report_markdown(const json& r, const std::string& command,
                                  const std::vector<std::string>& figures, const json& beside) {
  std::ostringstream out;
  const std::string preset = r["preset"].get<std::string>();
  out << "# Reproducing Ristow (1997) through granlab\n\n"
      << "Regenerated from the stored results by `" << command << "`; every number below is\n"
      << "also in `docs/reproduction/results.json`. Accuracy preset **" << preset
      << "**: " << r["accuracy"]["summary"].get<std::string>() << ".\n\n";
  const std::vector<Row> rows = verdict_rows(r);
  if (!beside.is_object()) {
    out << "| claim of the paper | paper | granlab | verdict |\n|---|---|---|---|\n";
    for (const Row& w : rows)
      out << "| " << w.claim << " | " << w.paper << " | " << w.mine << " | " << w.verdict << " |\n";
  } else {
    // Two presets side by side: a verdict that changes with the preset is marked as one.
    const std::string other = beside["preset"].get<std::string>();
    const std::vector<Row> theirs = verdict_rows(beside);
    out << "Beside it, the same study at the **" << other
        << "** preset: " << beside["accuracy"]["summary"].get<std::string>() << ".\n\n"
        << "| claim of the paper | paper | granlab, " << preset << " | verdict | granlab, " << other
        << " | verdict |\n|---|---|---|---|---|---|\n";
    int depends = 0;
    for (const Row& w : rows) {
      const Row* b = nullptr;
      for (const Row& x : theirs)
        if (x.claim == w.claim) b = &x;
      std::string v2 = b ? b->verdict : "not run";
      if (b && verdict_kind(b->verdict) != verdict_kind(w.verdict)) {
        v2 += " (**depends on the preset**)";
        ++depends;
      }
      out << "| " << w.claim << " | " << w.paper << " | " << w.mine << " | " << w.verdict << " | "
          << (b ? b->mine : "—") << " | " << v2 << " |\n";
    }
    out << "\n"
        << depends << " of " << rows.size()
        << " verdicts depend on the preset (their kinds differ: agrees, differs, hysteretic).\n";
  }
  out << "\nVerdicts: |granlab − paper| over the combined σ (the paper's where it gives one);\n"
      << "\"agrees\" within 2σ. The exponent means carry the preset's measured systematic error\n"
      << "(\"preset\", docs/ACCURACY.md) in that σ; the other rows' σ is statistical only: "
      << r["accuracy"]["summary"].get<std::string>() << ".\n";
  const json& amps = r["amplitudes"];
  auto fc_at = [&](double a0) { return fc_of(amps, a0); };
  const json& hy = r["hysteresis"];
  if (!hy.value("computed", false))
    out << "\nHysteresis: " << hy.value("reason", std::string("not computed")) << ".\n";
  else
    out << "\nHysteresis compares, at each frequency of two chained sweeps through f_c (f up, f\n"
        << "down; each run from the previous run's end state), the runs' means over the preset's\n"
        << "measured cycles after its transient cycles. A difference can also mean that after a\n"
        << "step in f the layer relaxes more slowly than the transient lasts (critical slowing\n"
        << "down near f_c); the paper does not say how long its runs at each f were. The slow\n"
        << "chains (below, when the study ran them) tell the two apart.\n";
  slow_hysteresis_markdown(out, r.value("hysteresis_slow", json()));
  const json& causes = r.value("causes", json::object());
  if (!causes.empty()) {
    out << "\n## f_c at 3 cm: candidate causes of a difference from the paper\n\n"
        << "Each is an f_c search at 3 cm with one thing changed; the shift is against the\n"
        << "study's own 3 cm search (" << with_sigma(fc_at(kBaseAmplitude), " Hz")
        << "), σ of the two\n"
        << "searches combined.\n\n| change | what it tests | f_c (Hz) | shift (Hz) | in σ |\n"
        << "|---|---|---|---|---:|\n";
    for (const auto& [name, c] : causes.items()) {
      if (name == "seeds") continue;
      const Ours shift = ours(c["shift"]);
      out << "| " << name << " | " << c.value("claim", "") << " | " << with_sigma(ours(c["fc"]))
          << " | " << with_sigma(shift) << " | "
          << (shift.known() && shift.sigma > 0 ? num(shift.value / shift.sigma, 2) : "—") << " |\n";
    }
    if (causes.contains("seeds")) {
      const json& s = causes["seeds"];
      out << "\nSeeds: f_c over " << s["fc"].size() << " packings has a standard deviation of "
          << num(s["standard_deviation"].get<double>()) << " Hz against a mean σ of "
          << num(s["mean_sigma"].get<double>()) << " Hz (ratio "
          << num(s["spread_over_sigma"].get<double>(), 2)
          << "): a ratio near 1 means each search's σ covers the packing's randomness.\n";
    }
  }
  const json& other = r.value("independent_engine", json());
  if (other.is_object() && other["windows"].is_array()) {
    out << "\n## f_c at 3 cm from an independent engine\n\n"
        << other.value("engine", std::string("another engine"))
        << " and granlab on one scene: " << other.value("settings", std::string())
        << ". Written by `" << other.value("command", std::string()) << "`.\n\n"
        << "| window | LAMMPS f_c (Hz) | granlab f_c (Hz) | granlab − LAMMPS |\n"
        << "|---|---|---|---|\n";
    for (const json& w : other["windows"]) {
      const Ours theirs = ours(w.value("lammps", json())), mine = ours(w.value("granlab", json()));
      const Ours diff = ours(w.value("difference", json()));
      out << "| " << w.value("name", std::string()) << " | " << with_sigma(theirs) << " | "
          << with_sigma(mine) << " | "
          << (diff.known() ? with_sigma(diff) + " (" + verdict(diff, 0.0) + ")" : "—") << " |\n";
    }
  }
  out << "\n## f_c and the exponents at each amplitude\n\n"
      << "| A0 (cm) | f_c (Hz) | λ(E_kin) | λ(T_gran) | job |\n|---:|---|---|---|---:|\n";
  for (const json& a : amps)
    out << "| " << num(a["A0_m"].get<double>() * 100) << " | " << with_sigma(ours(a["fc"])) << " | "
        << with_sigma(ours(a["exponents"]["e_kin"])) << " | "
        << with_sigma(ours(a["exponents"]["t_gran"])) << " | "
        << (a.contains("job") ? std::to_string(a["job"].get<long long>()) : "—") << " |\n";
  if (!figures.empty()) {
    out << "\n## Figures (our data, in the style of the paper's)\n\n";
    for (const auto& f : figures) {
      out << "![" << f << "](reproduction/" << f << ")\n\n";
      if (const char* c = figure_caption(f)) out << c << "\n\n";
    }
  }
  study_cost_markdown(out, r, beside);
  return out.str();
}

}  // namespace granlab::client
