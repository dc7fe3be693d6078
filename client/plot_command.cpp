// granlab plot ID -o FILE.png|svg: the job's points with what the analysis made of them —
// E_kin and T_gran against f with the fitted T_gran line and f_c marked, the log–log fits of
// the exponents, and f_c against A0 when there are several amplitudes. Drawn by gnuplot
// (Debian's gnuplot-nox, installed by deploy/install-deps.sh) from data files it is given.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "api/job_result.hpp"
#include "api/run_reply.hpp"
#include "connection_options.hpp"
#include "daemon_client.hpp"
#include "engine/engine_json.hpp"
#include "exit_codes.hpp"
#include "external_tool.hpp"
#include "job_commands.hpp"
#include "plot_run.hpp"
#include "server_reply_output.hpp"

namespace granlab::client {

namespace {

namespace fs = std::filesystem;

// Every number in the script at full precision: std::to_string's six decimals turn 1e-10 J
// into 0.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Returns the gnuplot script; writes the data files it reads into `dir`.
std::string plot_script(const api::JobResult& result, const std::vector<api::RunReply>& runs,
                        const fs::path& dir, const std::string& out) {
  const bool svg = out.size() > 4 && out.substr(out.size() - 4) == ".svg";
  const std::vector<api::AmplitudeResult>& amps = result.amplitudes;
  const bool scaling = amps.size() >= 2;
  std::string s;
  s += svg ? "set terminal svg size 1400,500 dynamic font 'sans,11'\n"
           : "set terminal pngcairo size 1400,500 font 'sans,10'\n";
  s += "set output " + gnuplot_quoted(out) + "\n";
  s += "set multiplot layout 1," + std::to_string(scaling ? 3 : 2) + " title 'granlab job " +
       std::to_string(result.job_id) + "'\n";
  s += "set termoption noenhanced\nset key top left\nset grid\n";
  std::string p1, p2;
  int k = 0;
  for (const api::AmplitudeResult& a : amps) {
    const double a0 = a.amplitude;
    const std::string tag = std::to_string(k++);
    const std::string label = std::to_string(int(std::lround(a0 * 1000))) + " mm";
    std::ofstream pts(dir / ("points" + tag + ".dat"));
    for (const api::RunReply& r : runs)
      if (r.succeeded() && r.amplitude == a0 && r.e_kin && r.t_gran)
        pts << r.frequency << " " << r.e_kin->value << " " << sigma_or_zero(*r.e_kin) << " "
            << r.t_gran->value << " " << sigma_or_zero(*r.t_gran) << "\n";
    p1 += std::string(p1.empty() ? "plot " : ", ") +
          gnuplot_quoted((dir / ("points" + tag + ".dat")).string()) +
          " using 1:4:5 with yerrorbars pt 7 title 'T_gran, A0 = " + label + "'";
    p1 += ", '' using 1:2:3 axes x1y2 with yerrorbars pt 6 title 'E_kin (right axis)'";
    const nlohmann::json& analysis = a.analysis;  // the fits, shown as they are
    const auto& fc = analysis["fc"];
    if (fc.value("determinable", false)) {
      const double b = fc["line"]["slope"]["value"], c = fc["line"]["intercept"]["value"];
      const double f0 = fc["fc"]["value"];
      char fc_text[32];
      std::snprintf(fc_text, sizeof fc_text, "%.3f", f0);
      s += "set arrow from " + num(f0) + ", graph 0 to " + num(f0) +
           ", graph 1 nohead dt 2 lc rgb 'red'\n";
      s += "set label 'f_c = " + std::string(fc_text) + " Hz' at " + num(f0) +
           ", graph 0.5 offset 0.5,0 tc rgb 'red'\n";
      p1 += ", (x >= " + num(f0) + " ? " + num(c) + " + " + num(b) +
            " * x : 1/0) with lines lw 2 title 'T_gran line'";
    }
    for (const auto& [key, name] :
         {std::pair{"exponent_e_kin", "E_kin"}, std::pair{"exponent_t_gran", "T_gran"}}) {
      if (!analysis.contains(key) || !analysis[key].value("determinable", false)) continue;
      const auto& e = analysis[key];
      const std::string file = (dir / (std::string(key) + tag + ".dat")).string();
      std::ofstream ex(file);
      for (const auto& u : e["used"])
        ex << u["epsilon"].get<double>() << " " << u["value"].get<double>() << "\n";
      const double lam = e["exponent"]["value"], amp = e["amplitude"]["value"];
      char title[96];
      std::snprintf(title, sizeof title, "%s, A0 = %s: λ = %.3f", name, label.c_str(), lam);
      p2 += std::string(p2.empty() ? "plot " : ", ") + gnuplot_quoted(file) +
            " using 1:2 with points pt 7 title '" + title + "', " + num(amp) + " * x**" + num(lam) +
            " with lines notitle";
    }
  }
  s += "set xlabel 'f (Hz)'\nset ylabel 'T_gran (J)'\nset y2label 'E_kin (J)'\nset y2tics\nset "
       "ytics nomirror\n";
  s += (p1.empty() ? "plot 0 notitle" : p1) + "\n";
  s += "unset arrow\nunset label\nunset y2tics\nunset y2label\nset ytics mirror\n";
  s += "set logscale xy\nset xlabel 'ε = (f − f_c)/f_c'\nset ylabel 'E_kin, T_gran (J)'\n";
  s += (p2.empty() ? "set label 'no exponent determinable' at graph 0.3,0.5\nplot 1 notitle" : p2) +
       "\n";
  if (scaling) {
    std::ofstream sc(dir / "scaling.dat");
    for (const api::AmplitudeResult& a : amps)
      if (a.fc) sc << a.amplitude << " " << a.fc->value << " " << sigma_or_zero(*a.fc) << "\n";
    s += "set xlabel 'A0 (m)'\nset ylabel 'f_c (Hz)'\n";
    s += "plot " + gnuplot_quoted((dir / "scaling.dat").string()) +
         " using 1:2:3 with yerrorbars pt 7 title 'f_c', 0.24 * x**-0.5 dt 2 title 'slope −1/2 "
         "(guide)'\n";
  }
  s += "unset multiplot\n";
  return s;
}

// The script for one run (granlab plot --run R, or a job of kind run); "" after a refusal.
std::string one_run_script(DaemonClient& client, long long run_id, const fs::path& dir,
                           const std::string& out, int& exit_code) {
  const std::string base = "/v1/runs/" + std::to_string(run_id);
  const auto run = client.get(base);
  if (!run.ok()) {
    exit_code = report_server_refusal(run, "no run to plot");
    return "";
  }
  const auto reply = client.get(base + "/series?quantity=time,cycle,e_kin");
  if (!reply.ok()) {
    exit_code = report_server_refusal(reply, "no series to plot");
    return "";
  }
  const auto series = reply.json();
  if (series.at("count").get<long long>() == 0) {
    std::cerr << "granlab: run " << run_id << " has no samples (yet) to plot\n";
    exit_code = kExitError;
    return "";
  }
  return run_plot_script(run.json(), series, dir, out);
}

}  // namespace

void add_plot_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "plot",
      "plot a job (points, f_c, exponent fits, scaling) or a run (E_kin over one drive cycle); "
      "needs gnuplot");
  auto server = std::make_shared<ConnectionOptions>();
  auto id = std::make_shared<long long>(0);
  auto run_id = std::make_shared<long long>(0);
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json,
                "print {\"job_id\" or \"run_id\", \"file\"} on stdout when written");
  auto* job_opt = cmd->add_option("id", *id, "job id: a sweep or f_c search, or a single run");
  cmd->add_option("--run", *run_id,
                  "a run instead of a job: E_kin over the run and over one drive cycle")
      ->excludes(job_opt);
  cmd->add_option("-o,--output", *out, "FILE.png or FILE.svg")->required();
  server->add_to(cmd);
  cmd->callback([&exit_code, server, id, run_id, out, json] {
    try {
      if (!(out->size() > 4 &&
            (out->substr(out->size() - 4) == ".png" || out->substr(out->size() - 4) == ".svg"))) {
        std::cerr << "granlab: --output: got \"" << *out
                  << "\"; allowed: a file name ending in .png or .svg\n";
        exit_code = kExitError;
        return;
      }
      if (*id <= 0 && *run_id <= 0) {
        std::cerr << "granlab: plot: give a job id, or --run RUN\n";
        exit_code = kExitError;
        return;
      }
      DaemonClient client(server->resolve());
      const ScratchDir scratch("plot");
      const fs::path& dir = scratch.path();
      const std::string absolute_out = fs::absolute(*out).string();
      std::string text;
      long long plotted_run = *run_id;
      if (plotted_run <= 0) {
        const auto r = client.get("/v1/jobs/" + std::to_string(*id) + "/result");
        if (!r.ok()) {
          exit_code = report_server_refusal(r, "no result to plot");
          return;
        }
        const api::JobResult result = api::job_result_from_json(r.json());
        if (result.kind != "run") {
          const auto runs = api::run_list_from_json(
              client.get("/v1/jobs/" + std::to_string(*id) + "/runs").json());
          text = plot_script(result, runs, dir, absolute_out);
        } else {
          plotted_run = result.body.at("run").at("id").get<long long>();  // a job of one run
        }
      }
      if (plotted_run > 0) text = one_run_script(client, plotted_run, dir, absolute_out, exit_code);
      if (text.empty()) return;
      const fs::path script = dir / "plot.gp";
      std::ofstream(script) << text;
      const ToolOutcome drawn =
          run_tool("gnuplot", "gnuplot " + shell_quoted(script.string()), dir, "gnuplot-nox");
      if (!drawn.ok) {
        std::cerr << "granlab: " << drawn.message;
        exit_code = kExitError;
        return;
      }
      std::cerr << "wrote " << *out << "\n";
      if (*json)
        std::cout << nlohmann::json{{plotted_run > 0 ? "run_id" : "job_id",
                                     plotted_run > 0 ? plotted_run : *id},
                                    {"file", absolute_out}}
                         .dump()
                  << "\n";
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = kExitError;
    }
  });
}

}  // namespace granlab::client
