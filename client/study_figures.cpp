#include "study_figures.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <numbers>

#include "analysis/amplitude_scaling.hpp"
#include "engine/engine_json.hpp"
#include "paper_figure_4a.hpp"
#include "paper_values.hpp"
#include "study_plan.hpp"

namespace granlab::client {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string gp_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double sigma_of(const json& e) {  // 0 when there is none: a point without an error bar
  const auto est = estimate_from_json(e);
  return est ? sigma_or_zero(*est) : 0.0;
}

const json* amplitude_result(const json& results, double a0) {
  for (const json& a : results["amplitudes"])
    if (std::fabs(a["A0_m"].get<double>() - a0) < 1e-9) return &a;
  return nullptr;
}

// One data file per amplitude: f, E_kin, σ, T_gran, σ of its succeeded runs.
std::string points_file(const StudyStatus& status, double a0, const fs::path& dir) {
  const auto it = status.jobs.find(amplitude_key(a0));
  if (it == status.jobs.end() || !it->second.ended_read) return "";
  const fs::path file = dir / ("points_" + std::to_string(int(std::lround(a0 * 1e4))) + ".dat");
  std::ofstream out(file);
  for (const api::RunReply& r : it->second.runs)
    if (r.succeeded() && r.e_kin && r.t_gran)
      out << gp_num(r.frequency) << " " << gp_num(r.e_kin->value) << " "
          << gp_num(sigma_or_zero(*r.e_kin)) << " " << gp_num(r.t_gran->value) << " "
          << gp_num(sigma_or_zero(*r.t_gran)) << "\n";
  return file.string();
}

// One colour per amplitude, ours filled and the paper's open.
std::string colour(double a0) {
  if (std::fabs(a0 - 0.01) < 1e-9) return " lc rgb '#2ca02c'";
  if (std::fabs(a0 - 0.03) < 1e-9) return " lc rgb '#1f77b4'";
  if (std::fabs(a0 - 0.07) < 1e-9) return " lc rgb '#d62728'";
  return "";
}

std::string label(double a0) {
  char b[32];
  std::snprintf(b, sizeof b, "A0 = %g cm", a0 * 100);
  return b;
}

void run_gnuplot(const fs::path& script) {
  const fs::path err = script.string() + ".err";
  const int rc =
      std::system(("gnuplot '" + script.string() + "' 2>'" + err.string() + "'").c_str());
  if (rc == 0) return;
  std::ifstream e(err);
  throw std::runtime_error("gnuplot failed on " + script.string() + " (exit " +
                           std::to_string(WEXITSTATUS(rc)) +
                           "): " + std::string(std::istreambuf_iterator<char>(e), {}));
}

// The paper's digitized points of one amplitude as a data file: f, value.
std::string paper_points_file(std::span<const DigitizedPoint> points, const fs::path& dir,
                              const std::string& figure, double a0) {
  const fs::path file =
      dir / ("paper_" + figure + "_" + std::to_string(int(std::lround(a0 * 1e4))) + ".dat");
  std::ofstream out(file);
  for (const DigitizedPoint& p : points) out << gp_num(p.f_hz) << " " << gp_num(p.value) << "\n";
  return file.string();
}

// A vertical line across the plot at x.
std::string vertical(double x, const std::string& style) {
  return "set arrow from " + gp_num(x) + ", graph 0 to " + gp_num(x) + ", graph 1 nohead " + style +
         "\n";
}

const char* kHead =
    "set terminal pngcairo size 900,650 font 'sans,11'\nset termoption noenhanced\n"
    "set grid\nset key top left\n";

}  // namespace

std::vector<std::string> write_study_figures(const StudyStatus& status, const json& results,
                                             const fs::path& dir, const json& beside) {
  fs::create_directories(dir);
  const fs::path work = dir / ".figures";
  fs::create_directories(work);
  std::vector<std::string> written;
  auto plot = [&](const std::string& name, const std::string& body) {
    const fs::path script = work / (name + ".gp");
    std::ofstream(script) << kHead << "set output '" << (dir / name).string() << "'\n" << body;
    run_gnuplot(script);
    written.push_back(name);
  };

  const PocketGeometry geo;
  const double g_tan = geo.g * std::tan(geo.theta());
  const double four_pi2 = 4 * std::numbers::pi * std::numbers::pi;

  // E_kin (fig. 4a) and T_gran (fig. 4b) against f at 7 and 3 cm, ours on the left axis (J per
  // grain), the paper's digitized points on the right (its figure's units, which it does not
  // name); f_c marked, ours dashed, the text's dotted: the onsets are compared on one f axis.
  struct Fig4 {
    const char* name;
    const char* quantity;
    int column;
    std::span<const DigitizedPoint> (*paper)(double);
  };
  for (const Fig4& fig : {Fig4{"fig4a_ekin_vs_f.png", "E_kin", 2, paper_fig4a_ekin},
                          Fig4{"fig4b_tgran_vs_f.png", "T_gran", 4, paper_fig4b_tgran}}) {
    std::string p, marks;
    for (double a0 : {text_amplitudes()[1], text_amplitudes()[0]}) {  // 7 cm first, as before
      const std::string file = points_file(status, a0, work);
      const json* a = amplitude_result(results, a0);
      if (file.empty() || !a) continue;
      const std::string c = std::to_string(fig.column);
      p += std::string(p.empty() ? "plot " : ", ") + "'" + file + "' using 1:" + c + ":" +
           std::to_string(fig.column + 1) + " with yerrorbars pt 7" + colour(a0) +
           " title 'granlab, " + label(a0) + "'";
      const std::string paper = paper_points_file(fig.paper(a0), work, fig.name, a0);
      p += ", '" + paper + "' using 1:2 axes x1y2 with linespoints pt 6 dt 3" + colour(a0) +
           " title 'paper (right), " + label(a0) + "'";
      if ((*a)["fc"].is_object() && (*a)["fc"]["value"].is_number())
        marks += vertical((*a)["fc"]["value"], "dt 2");
      if (const auto fc = paper_fc(a0)) marks += vertical(fc->value, "dt 3");
    }
    if (!p.empty())
      plot(fig.name, marks + "set xrange [0.5:5]\nset xlabel 'f (Hz)'\nset ylabel '" +
                         fig.quantity + " (J per grain)'\nset y2label '" + fig.quantity +
                         " (the paper, its units)'\nset y2tics\nset ytics nomirror\n"
                         "set yrange [0:*]\nset y2range [0:*]\n" +
                         p + "\n");
  }

  // f_c against A0, log-log (fig. 5): ours with the fit, the paper's text values and its fig. 4b
  // read by our estimator, and the curve its Γ'_c = 1.07 (fig. 6, ω² axis) implies. Its fig. 5
  // points are not in the source we have (an empty picture environment): not drawn.
  {
    const fs::path file = work / "fc.dat";
    std::ofstream out(file);
    for (const json& a : results["amplitudes"])
      if (a["fc"].is_object() && a["fc"]["value"].is_number())
        out << gp_num(a["A0_m"]) << " " << gp_num(a["fc"]["value"]) << " "
            << gp_num(sigma_of(a["fc"])) << "\n";
    out.close();
    const fs::path paper = work / "fc_paper.dat";
    std::ofstream pout(paper);
    for (double a0 : text_amplitudes()) {
      const json w = results.value("paper_window", json::object());
      const std::string key = amplitude_name(a0);
      const double text = paper_fc(a0)->value;
      const bool read = w.contains(key) && w[key]["paper"]["value"].is_number();
      pout << gp_num(a0) << " " << gp_num(text) << " "
           << (read ? gp_num(w[key]["paper"]["value"]) : "NaN") << " "
           << (read ? gp_num(w[key]["paper"]["sigma"]) : "NaN") << "\n";
    }
    pout.close();
    std::string body =
        "set logscale xy\nset xrange [0.004:0.1]\nset yrange [0.5:5]\nset xlabel 'A0 (m)'\n"
        "set ylabel 'f_c (Hz)'\n";
    body += "plot '" + file.string() + "' using 1:2:3 with yerrorbars pt 7 title 'granlab f_c, " +
            results["preset"].get<std::string>() + "'";
    if (beside.is_object()) {
      const fs::path other = work / "fc_beside.dat";
      std::ofstream bout(other);
      for (const json& a : beside["amplitudes"])
        if (a["fc"].is_object() && a["fc"]["value"].is_number())
          bout << gp_num(a["A0_m"].get<double>() * 0.97) << " " << gp_num(a["fc"]["value"]) << " "
               << gp_num(sigma_of(a["fc"])) << "\n";
      bout.close();
      body += ", '" + other.string() + "' using 1:2:3 with yerrorbars pt 5 title 'granlab f_c, " +
              beside["preset"].get<std::string>() + " (shifted left 3 %)'";
    }
    const json& sc = results["scaling"];
    if (sc.is_object() && sc.contains("a0_fc2") && sc["a0_fc2"]["value"].is_number())
      body +=
          ", sqrt(" + gp_num(sc["a0_fc2"]["value"]) + "/x) dt 2 title 'A0 f_c^2 = const. (ours)'";
    body += ", '" + paper.string() + "' using 1:2 with points pt 4 ps 1.5 title 'paper, text'";
    body += ", '" + paper.string() +
            "' using ($1*1.04):3:4 with yerrorbars pt 6 title 'paper fig. 4b, our estimator'";
    body += ", sqrt(" + gp_num(kPaperGammaC * g_tan) +
            "/x)/(2*pi) dt 3 title \"paper: Gamma'_c = 1.07 (A0 w^2 = 1.07 g tan 11.5 deg)\"";
    plot("fc_vs_amplitude.png", body + "\n");
  }

  // Fig. 6 on its own axis: E_kin/A0 against Γ' = A0 ω²/(g tan Θ) (the paper's text writes f²;
  // its numbers are on ω²). Ours at 1, 3 and 7 cm on the left (J/m), the paper's fig. 4a points
  // at 3 and 7 cm rescaled the same way on the right; each line's zero marked, and the 1.07 the
  // paper states.
  {
    std::string body =
        "set xlabel \"Gamma' = A0 w^2/(g tan Theta)\"\nset ylabel 'E_kin/A0 (J/m)'\n"
        "set y2label 'E_kin/A0 (the paper: its units per cm)'\nset y2tics\nset ytics nomirror\n"
        "set xrange [0:15]\nset yrange [0:*]\nset y2range [0:*]\nset key top left\n";
    std::string q;
    for (double a0 : collapse_amplitudes()) {
      const std::string file = points_file(status, a0, work);
      if (file.empty()) continue;
      q += std::string(q.empty() ? "plot " : ", ") + "'" + file + "' using (" +
           gp_num(four_pi2 * a0) + "*$1**2/" + gp_num(g_tan) + "):($2/" + gp_num(a0) +
           ") with points pt 7" + colour(a0) + " title 'granlab, " + label(a0) + "'";
    }
    for (double a0 : text_amplitudes()) {
      const std::string paper = paper_points_file(paper_fig4a_ekin(a0), work, "collapse", a0);
      q += std::string(q.empty() ? "plot " : ", ") + "'" + paper + "' using (" +
           gp_num(four_pi2 * a0) + "*$1**2/" + gp_num(g_tan) + "):($2/" + gp_num(100 * a0) +
           ") axes x1y2 with points pt 6" + colour(a0) + " title 'paper fig. 4a (right), " +
           label(a0) + "'";
    }
    const json col = results.value("collapse", json());
    std::string marks = vertical(kPaperGammaC, "dt 3 lc rgb 'black'");
    auto line = [&](const json& fit, const char* axes, const std::string& title) {
      if (!fit.is_object() || !fit.contains("line_omega2") || !fit.contains("gamma_c_omega2"))
        return;
      const json& l = fit["line_omega2"];
      const double zero = fit["gamma_c_omega2"]["value"];
      marks += vertical(zero, "dt 2");
      q += ", (x > " + gp_num(zero) + " ? " + gp_num(l["intercept"]) + " + " + gp_num(l["slope"]) +
           "*x : 1/0) axes " + axes + " dt 2 title '" + title + "'";
    };
    if (!q.empty()) {
      line(col, "x1y1", "granlab line, 0 < eps <= 1");
      line(col.value("paper_points", json()), "x1y2", "paper points, same rule (right)");
      plot("collapse.png", marks + body + q + "\n");
    }
  }

  // The slow chains: T_gran up and down against f right after each step and after the longest
  // wait, per packing: a loop that closes as the wait grows is relaxation, not hysteresis.
  const json& slow = results.value("hysteresis_slow", json());
  if (slow.is_object() && slow.value("computed", false) && slow["curves"].is_array()) {
    const int longest = slow["waits"].back();
    std::string q;
    for (const json& seed : slow["seeds"])
      for (const int wait : {0, longest}) {
        const fs::path file = work / ("slow_" + std::to_string(seed.get<int>()) + "_" +
                                      std::to_string(wait) + ".dat");
        std::ofstream out(file);
        for (const json& c : slow["curves"])
          if (c["seed"] == seed && c["wait"] == wait)
            out << gp_num(c["f"]) << " " << gp_num(c["up"]) << " " << gp_num(c["down"]) << "\n";
        out.close();
        const std::string tag = "seed " + std::to_string(seed.get<int>()) + ", after " +
                                std::to_string(wait) + " cycles";
        // Up: triangles up, down: triangles down; open and dotted right after the step.
        const std::string line = wait == 0 ? " dt 3" : " dt 1";
        const std::string up = wait == 0 ? " pt 8" : " pt 9",
                          down = wait == 0 ? " pt 10" : " pt 11";
        const std::string lc = " lc " + std::to_string(seed.get<int>());
        q += std::string(q.empty() ? "plot " : ", ") + "'" + file.string() +
             "' using 1:2 with linespoints" + line + up + lc + " title 'up, " + tag + "', '" +
             file.string() + "' using 1:3 with linespoints" + line + down + lc + " title 'down, " +
             tag + "'";
      }
    plot("hysteresis_slow.png",
         vertical(slow["fc"], "dt 2") +
             "set logscale y\nset xlabel 'f (Hz)'\nset ylabel 'T_gran (J per grain), 4-cycle "
             "mean'\nset key outside right\nset terminal pngcairo size 1200,650 font 'sans,11'\n"
             "set termoption noenhanced\n"
             "set output '" +
             (dir / "hysteresis_slow.png").string() + "'\n" + q + "\n");
  }

  // E_kin and T_gran against ε at 1, 3 and 7 cm, log-log, with the fitted exponents (fig. 7).
  for (const auto& [quantity, column] : {std::pair{"e_kin", 2}, std::pair{"t_gran", 4}}) {
    std::string body = "set logscale xy\nset xlabel 'epsilon = (f - f_c)/f_c'\nset ylabel '" +
                       std::string(quantity) + " (J per grain)'\n";
    std::string q;
    for (double a0 : collapse_amplitudes()) {
      const std::string file = points_file(status, a0, work);
      const json* a = amplitude_result(results, a0);
      if (file.empty() || !a || !(*a)["fc"].is_object() || !(*a)["fc"]["value"].is_number())
        continue;
      const double fc = (*a)["fc"]["value"];
      q += std::string(q.empty() ? "plot " : ", ") + "'" + file + "' using (($1-" + gp_num(fc) +
           ")/" + gp_num(fc) + "):($1 > " + gp_num(fc) + " ? $" + std::to_string(column) +
           " : 1/0) with points pt 7 title '" + label(a0);
      const json& e = (*a)["exponents"][quantity];
      if (e.is_object() && e["value"].is_number()) {
        char lam[32];
        std::snprintf(lam, sizeof lam, ", lambda = %.2f", e["value"].get<double>());
        q += lam;
      }
      q += "'";
    }
    if (!q.empty()) plot(std::string("epsilon_") + quantity + ".png", body + q + "\n");
  }
  fs::remove_all(work);
  return written;
}

}  // namespace granlab::client
