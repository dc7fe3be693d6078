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
#include "study_plan.hpp"

namespace granlab::client {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double sigma_of(const json& e) {
  return e.is_object() && e["sigma"].is_number() ? e["sigma"].get<double>() : 0.0;
}

const json* amplitude_result(const json& results, double a0) {
  for (const json& a : results["amplitudes"])
    if (std::fabs(a["A0_m"].get<double>() - a0) < 1e-9) return &a;
  return nullptr;
}

// One data file per amplitude: f, E_kin, σ, T_gran, σ of its succeeded runs.
std::string points_file(const StudyStatus& status, double a0, const fs::path& dir) {
  const auto it = status.jobs.find(amplitude_key(a0));
  if (it == status.jobs.end() || !it->second.runs.is_array()) return "";
  const fs::path file = dir / ("points_" + std::to_string(int(std::lround(a0 * 1e4))) + ".dat");
  std::ofstream out(file);
  for (const json& r : it->second.runs)
    if (r.value("state", "") == "succeeded" && r["e_kin"].is_object() && r["t_gran"].is_object() &&
        r["e_kin"]["value"].is_number() && r["t_gran"]["value"].is_number())
      out << num(r["frequency"]) << " " << num(r["e_kin"]["value"]) << " "
          << num(sigma_of(r["e_kin"])) << " " << num(r["t_gran"]["value"]) << " "
          << num(sigma_of(r["t_gran"])) << "\n";
  return file.string();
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

const char* kHead =
    "set terminal pngcairo size 900,650 font 'sans,11'\nset termoption noenhanced\n"
    "set grid\nset key top left\n";

}  // namespace

std::vector<std::string> write_study_figures(const StudyStatus& status, const json& results,
                                             const fs::path& dir) {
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

  // T_gran and E_kin against f at 7 and 3 cm (the paper's fig. 4), f_c marked.
  std::string p, marks;
  for (double a0 : {0.07, 0.03}) {
    const std::string file = points_file(status, a0, work);
    const json* a = amplitude_result(results, a0);
    if (file.empty() || !a) continue;
    p += std::string(p.empty() ? "plot " : ", ") + "'" + file +
         "' using 1:4:5 with yerrorbars pt 7 title 'T_gran, " + label(a0) + "', '" + file +
         "' using 1:2:3 axes x1y2 with yerrorbars pt 6 title 'E_kin (right), " + label(a0) + "'";
    if ((*a)["fc"].is_object() && (*a)["fc"]["value"].is_number())
      marks += "set arrow from " + num((*a)["fc"]["value"]) + ", graph 0 to " +
               num((*a)["fc"]["value"]) + ", graph 1 nohead dt 2\n";
  }
  if (!p.empty())
    plot("tgran_ekin_vs_f.png", marks +
                                    "set xrange [0.5:3.2]\nset xlabel 'f (Hz)'\n"
                                    "set ylabel 'T_gran (J per grain)'\n"
                                    "set y2label 'E_kin (J per grain)'\nset y2tics\nset ytics "
                                    "nomirror\n" +
                                    p + "\n");

  // f_c against A0, log-log (fig. 5): the fit, A0 f_c² = const. and the force balance.
  {
    const fs::path file = work / "fc.dat";
    std::ofstream out(file);
    for (const json& a : results["amplitudes"])
      if (a["fc"].is_object() && a["fc"]["value"].is_number())
        out << num(a["A0_m"]) << " " << num(a["fc"]["value"]) << " " << num(sigma_of(a["fc"]))
            << "\n";
    out.close();
    std::string body =
        "set logscale xy\nset xrange [0.004:0.1]\nset yrange [0.5:5]\nset xlabel 'A0 (m)'\n"
        "set ylabel 'f_c (Hz)'\n";
    body += "plot '" + file.string() + "' using 1:2:3 with yerrorbars pt 7 title 'granlab f_c'";
    const json& sc = results["scaling"];
    if (sc.is_object() && sc.contains("a0_fc2") && sc["a0_fc2"]["value"].is_number())
      body += ", sqrt(" + num(sc["a0_fc2"]["value"]) + "/x) dt 2 title 'A0 f_c^2 = const. (ours)'";
    const PocketGeometry geo;
    const double g_tan = geo.g * std::tan(geo.theta());
    body +=
        ", sqrt(" + num(g_tan) + "/x)/(2*pi) dt 3 title 'force balance A0 w^2 = g tan(11.5 deg)'";
    plot("fc_vs_amplitude.png", body + "\n");
  }

  // E_kin/A0 against Γ' = A0 f²/(g tan Θ) at 1, 3 and 7 cm (fig. 6).
  {
    const PocketGeometry geo;
    const double g_tan = geo.g * std::tan(geo.theta());
    std::string body =
        "set xlabel \"Gamma' = A0 f^2/(g tan Theta)\"\nset ylabel 'E_kin/A0 (J/m)'\n";
    std::string q;
    for (double a0 : {0.01, 0.03, 0.07}) {
      const std::string file = points_file(status, a0, work);
      if (file.empty()) continue;
      q += std::string(q.empty() ? "plot " : ", ") + "'" + file + "' using (" + num(a0) +
           "*$1**2/" + num(g_tan) + "):($2/" + num(a0) + ") with points pt 7 title '" + label(a0) +
           "'";
    }
    if (!q.empty()) plot("collapse.png", body + q + "\n");
  }

  // E_kin and T_gran against ε at 1, 3 and 7 cm, log-log, with the fitted exponents (fig. 7).
  for (const auto& [quantity, column] : {std::pair{"e_kin", 2}, std::pair{"t_gran", 4}}) {
    std::string body = "set logscale xy\nset xlabel 'epsilon = (f - f_c)/f_c'\nset ylabel '" +
                       std::string(quantity) + " (J per grain)'\n";
    std::string q;
    for (double a0 : {0.01, 0.03, 0.07}) {
      const std::string file = points_file(status, a0, work);
      const json* a = amplitude_result(results, a0);
      if (file.empty() || !a || !(*a)["fc"].is_object() || !(*a)["fc"]["value"].is_number())
        continue;
      const double fc = (*a)["fc"]["value"];
      q += std::string(q.empty() ? "plot " : ", ") + "'" + file + "' using (($1-" + num(fc) + ")/" +
           num(fc) + "):($1 > " + num(fc) + " ? $" + std::to_string(column) +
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
