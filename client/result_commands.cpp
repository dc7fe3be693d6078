// granlab result, series, help exit-codes.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "api/job_result.hpp"
#include "connection_options.hpp"
#include "daemon_client.hpp"
#include "engine/engine_json.hpp"
#include "exit_codes.hpp"
#include "job_commands.hpp"
#include "paper_values.hpp"
#include "server_reply_output.hpp"

namespace granlab::client {

namespace {

std::string pm(const std::optional<Estimate>& e, int digits = 3) {
  if (!e) return "not determinable";
  char buf[64];
  if (!std::isfinite(e->sigma))
    std::snprintf(buf, sizeof buf, "%.*f", digits, e->value);
  else
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, e->value, digits, e->sigma);
  return buf;
}

std::string paper(const std::optional<PaperValue>& p) {
  if (!p) return "";
  char buf[64];
  if (p->sigma)
    std::snprintf(buf, sizeof buf, "%.2f ± %.2f", p->value, *p->sigma);
  else
    std::snprintf(buf, sizeof buf, "%.2f", p->value);
  return buf;
}

void print_result(const api::JobResult& result, const nlohmann::json& job) {
  const nlohmann::json& r = result.body;  // what is shown as the reply has it
  const bool ristow = job["request"].value("preset", "").rfind("ristow1997", 0) == 0;
  std::cout << "job " << result.job_id << " (" << result.kind << "): " << result.state << "\n";
  if (result.kind == "run")
    std::cout << "  E_kin  " << pm(result.run_e_kin, 6) << " J\n  T_gran "
              << pm(result.run_t_gran, 6) << " J\n";
  if (result.kind != "run") {
    // λ is two bytes in UTF-8: one more column of printf width keeps the header aligned.
    std::printf("\n  %-8s %6s  %-22s %-23s %-23s\n", "A0", "points", "f_c (Hz)", "λ(E_kin)",
                "λ(T_gran)");
    for (const api::AmplitudeResult& a : result.amplitudes) {
      const double a0 = a.amplitude;
      char amp[32];
      std::snprintf(amp, sizeof amp, "%.3g cm", a0 * 100);
      std::printf("  %-8s %6d  %-22s %-22s %-22s\n", amp, a.points, pm(a.fc).c_str(),
                  pm(a.lambda_e_kin).c_str(), pm(a.lambda_t_gran).c_str());
      if (ristow)
        std::printf("  %-8s %6s  %-22s %-22s %-22s\n", "paper", "", paper(paper_fc(a0)).c_str(),
                    paper(kPaperLambdaEkin).c_str(), paper(kPaperLambdaTgran).c_str());
      if (!a.fc)
        std::cout << "           f_c: " << a.analysis["fc"].value("reason", "") << "\n";
      else if (const auto& fc = a.analysis["fc"]; fc.contains("window"))
        // Which points the line went through moves f_c (docs/analysis.md): always shown.
        std::printf("           f_c's line: %d T_gran points, %.4g to %.4g Hz (%s rule)\n",
                    fc["window"]["points"].get<int>(), fc["window"]["from"].get<double>(),
                    fc["window"]["to"].get<double>(),
                    fc["window"]["rule"].get<std::string>().c_str());
    }
  }
  if (r.contains("scaling") && !r["scaling"].is_null()) {
    const auto& s = r["scaling"];
    std::cout << "\n  scaling: d ln f_c / d ln A0 = "
              << (s.contains("slope") ? pm(estimate_from_json(s["slope"])) : "?");
    if (ristow)
      std::cout << "   (paper: " << kPaperScalingSlope << ", Γ'_c ≈ " << kPaperGammaC << ")";
    std::cout << "\n";
  }
  if (r.contains("search")) {
    const auto& s = r["search"];
    std::cout << "\n  search: " << s["message"].get<std::string>() << " (tolerance "
              << 100 * s["tolerance"].get<double>() << " %, force-balance estimate "
              << pm(estimate_from_json(
                     {{"value", s["force_balance_estimate"]}, {"sigma", nullptr}}))
              << " Hz)\n";
  }
  const api::JobCost& cost = result.cost;
  std::printf(
      "\n  cost: %d runs (%d from the cache), %.3g steps (%.3g grain-steps), %.1f s CPU, "
      "%.1f s wall\n",
      int(cost.runs), int(cost.cached_runs), cost.steps, cost.grain_steps, cost.cpu_seconds,
      cost.wall_seconds);
  if (cost.solid_stops > 0)
    std::printf("        %d solid runs ended early (run.stop_when_solid)\n", int(cost.solid_stops));
  if (cost.converged_stops > 0)
    std::printf("        %d runs ended their measurement once converged (run.target_sigma)\n",
                int(cost.converged_stops));
  const auto& c = r["cost"];
  if (c.contains("shortcuts") && !c["shortcuts"].empty()) {
    std::string list;
    for (const auto& sc : c["shortcuts"])
      list += (list.empty() ? "" : ", ") + sc["knob"].get<std::string>() + " " +
              sc["value"].dump() +
              (sc["paper"].is_null() ? " (the paper: off)" : " (paper " + sc["paper"].dump() + ")");
    std::cout << "  shortcuts against the paper's settings: " << list << "\n";
  }
  if (r.contains("accuracy"))
    std::cout << "  accuracy preset " << r["accuracy"]["summary"].get<std::string>() << "\n";
}

}  // namespace

void add_result_commands(CLI::App& app, int& exit_code) {
  {
    auto* cmd = app.add_subcommand("result", "a job's result: f_c, exponents, scaling, cost");
    auto server = std::make_shared<ConnectionOptions>();
    auto json = std::make_shared<bool>(false);
    auto id = std::make_shared<long long>(0);
    cmd->add_option("id", *id, "job id")->required();
    server->add_to(cmd);
    cmd->add_flag("--json", *json, "print the API's JSON");
    cmd->callback([&exit_code, server, json, id] {
      try {
        DaemonClient client(server->resolve());
        const auto r = client.get("/v1/jobs/" + std::to_string(*id) + "/result");
        if (!r.ok()) {
          exit_code = report_server_refusal(r, "no result");
          return;
        }
        const auto result = r.json();
        if (*json) {
          std::cout << result.dump(2) << "\n";
        } else {
          const auto job = client.get("/v1/jobs/" + std::to_string(*id)).json();
          print_result(api::job_result_from_json(result), job);
        }
        exit_code = result["state"] == "succeeded" ? kExitOk : kExitJobFailed;
      } catch (const std::exception& e) {
        std::cerr << "granlab: " << e.what() << "\n";
        exit_code = kExitError;
      }
    });
  }
  {
    auto* cmd = app.add_subcommand("series", "a run's time series, for scripts and spreadsheets");
    auto server = std::make_shared<ConnectionOptions>();
    auto id = std::make_shared<long long>(0);
    auto quantity = std::make_shared<std::string>("time,e_kin,t_gran");
    auto format = std::make_shared<std::string>("csv");
    auto every = std::make_shared<long long>(1);
    auto json = std::make_shared<bool>(false);
    cmd->add_option("run", *id, "run id (see GET /v1/jobs/{id}/runs)")->required();
    cmd->add_flag("--json", *json, "the API's JSON (the same as --format json)");
    cmd->add_option("--quantity", *quantity, "comma-separated columns (default time,e_kin,t_gran)");
    cmd->add_option("--format", *format, "csv (default) or json");
    cmd->add_option("--every", *every, "every N-th sample");
    server->add_to(cmd);
    cmd->callback([&exit_code, server, id, quantity, format, every, json] {
      try {
        if (*json) *format = "json";
        DaemonClient client(server->resolve());
        const auto r = client.get(
            "/v1/runs/" + std::to_string(*id) + "/series?quantity=" + url_encode(*quantity) +
            "&format=" + url_encode(*format) + "&every=" + std::to_string(*every));
        if (!r.ok()) {
          exit_code = report_server_refusal(r, "no series");
          return;
        }
        std::cout << r.body << (r.body.empty() || r.body.back() == '\n' ? "" : "\n");
        exit_code = kExitOk;
      } catch (const std::exception& e) {
        std::cerr << "granlab: " << e.what() << "\n";
        exit_code = kExitError;
      }
    });
  }
  add_server_commands(app, exit_code);  // server_commands.cpp
  {
    auto* help = app.add_subcommand("help", "help on a topic: exit-codes");
    auto topic = std::make_shared<std::string>();
    help->add_option("topic", *topic, "exit-codes")->required();
    help->callback([&exit_code, topic] {
      if (*topic != "exit-codes") {
        std::cerr << "granlab help: unknown topic '" << *topic << "' (allowed: exit-codes)\n";
        exit_code = kExitError;
        return;
      }
      std::cout << "Commands that talk to granlabd (submit, fc, jobs, show, watch, wait, cancel,\n"
                   "result, series, server):\n"
                   "  0  ok (for watch, wait, submit --wait: the job succeeded)\n"
                   "  1  error: usage, input refused (each field named), no daemon, I/O\n"
                   "  2  the job was cancelled\n"
                   "  3  wait --timeout ran out\n"
                   "  4  the server refused the credentials\n"
                   "  5  the job failed (its error is printed)\n"
                   "granlab analyze and granlab scene:\n"
                   "  0  done   1  usage or I/O error   2  input refused   4  not determinable\n";
      exit_code = kExitOk;
    });
  }
}

}  // namespace granlab::client
