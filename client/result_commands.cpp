// granlab result, series, server status, server backup, prune, help exit-codes.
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

// granlab server backup FILE: the daemon's consistent copy of its database, into FILE
// (written as FILE.partial and renamed when whole: a FILE that exists is always a backup).
void add_backup_command(CLI::App& server_cmd, int& exit_code) {
  auto* cmd = server_cmd.add_subcommand(
      "backup",
      "a consistent copy of the server's database, taken while it runs (restore: "
      "granlabd --restore FILE)");
  auto server = std::make_shared<ConnectionOptions>();
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("file", *file, "where to write it (must not exist)")->required();
  cmd->add_flag("--json", *json, "print {\"file\", \"bytes\"} on stdout");
  server->add_to(cmd);
  cmd->callback([&exit_code, server, file, json] {
    try {
      namespace fs = std::filesystem;
      if (fs::exists(*file)) {
        std::cerr << "granlab: " << *file << " exists; a backup never replaces a file\n";
        exit_code = kExitError;
        return;
      }
      const std::string partial = *file + ".partial";
      fs::remove(partial);
      DaemonClient client(server->resolve());
      const ApiReply r = client.post_to_file("/v1/admin/backup", partial);
      if (!r.ok()) {
        exit_code = report_server_refusal(r, "no backup");
        return;
      }
      fs::rename(partial, *file);
      const auto bytes = fs::file_size(*file);
      if (*json)
        std::cout << nlohmann::json{{"file", fs::absolute(*file).string()}, {"bytes", bytes}}.dump()
                  << "\n";
      else
        std::cerr << "wrote " << *file << " (" << bytes << " bytes)\n";
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = kExitError;
    }
  });
}

// "90d", "12h", "30m", "45s" or plain seconds, to seconds; nullopt for anything else.
std::optional<double> age_seconds(const std::string& text) {
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = text.substr(used);
  const double scale = unit.empty() || unit == "s" ? 1
                       : unit == "m"               ? 60
                       : unit == "h"               ? 3600
                       : unit == "d"               ? 86400
                                                   : -1;
  if (scale < 0 || !(v >= 0) || !std::isfinite(v)) return std::nullopt;
  return v * scale;
}

// granlab prune --samples-older-than 90d: the server drops the samples of runs that ended
// before then and keeps everything else of them.
void add_prune_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "prune",
      "drop the samples of runs that ended long ago; their results, cycle means, cost "
      "and frames stay (needs the token)");
  auto server = std::make_shared<ConnectionOptions>();
  auto age = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--samples-older-than", *age, "age of a run's end: 90d, 12h, 30m or seconds")
      ->required();
  cmd->add_flag("--json", *json, "print the API's JSON");
  server->add_to(cmd);
  cmd->callback([&exit_code, server, age, json] {
    try {
      const auto seconds = age_seconds(*age);
      if (!seconds) {
        std::cerr << "granlab: --samples-older-than: got \"" << *age
                  << "\"; allowed: a number >= 0 with d, h, m or s (90d), or seconds\n";
        exit_code = kExitError;
        return;
      }
      DaemonClient client(server->resolve(), 3600);
      const ApiReply r = client.post("/v1/admin/prune", {{"samples_older_than_seconds", *seconds}});
      if (!r.ok()) {
        exit_code = report_server_refusal(r, "nothing pruned");
        return;
      }
      const nlohmann::json j = r.json();
      if (*json)
        std::cout << j.dump(2) << "\n";
      else
        std::printf(
            "pruned the samples of %lld runs (%lld samples): %.1f MB -> %.1f MB in %.1f s "
            "(the writer held at most %.3f s at a time)\n",
            j["runs"].get<long long>(), j["samples"].get<long long>(),
            j["bytes_before"].get<double>() / 1e6, j["bytes_after"].get<double>() / 1e6,
            j["seconds"].get<double>(), j["longest_step_seconds"].get<double>());
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = kExitError;
    }
  });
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
  {
    auto* server_cmd = app.add_subcommand("server", "the daemon itself");
    server_cmd->require_subcommand(1);
    auto* cmd = server_cmd->add_subcommand("status", "health, version, workers, queue");
    auto server = std::make_shared<ConnectionOptions>();
    auto json = std::make_shared<bool>(false);
    server->add_to(cmd);
    cmd->add_flag("--json", *json, "print the API's JSON");
    cmd->callback([&exit_code, server, json] {
      try {
        DaemonClient client(server->resolve());
        const auto r = client.get("/v1/health");
        const auto h = r.json();
        const auto m = client.get("/metrics");
        if (m.status == 401 || m.status == 403) {
          exit_code = report_server_refusal(m, "server status");
          return;
        }
        if (*json) {
          std::cout << h.dump(2) << "\n";
        } else {
          const std::string metrics = m.body;
          const auto value = [&](const std::string& name) {
            const auto at = metrics.find("\n" + name + " ");
            return at == std::string::npos
                       ? std::string("?")
                       : metrics.substr(at + name.size() + 2,
                                        metrics.find('\n', at + 1) - at - name.size() - 2);
          };
          std::cout << "granlabd " << h["version"].get<std::string>() << " at "
                    << client.address().url() << ": "
                    << (h["ready"].get<bool>() ? "ready" : "NOT ready") << "\n  engine version "
                    << h["engine_version"] << ", database " << h["database"].get<std::string>()
                    << "\n  workers " << h["workers"] << " (" << value("granlab_workers_busy")
                    << " busy), queue " << value("granlab_queue_runs") << " runs"
                    << (h.value("executor", "local") == "slurm" ? ", runs go to Slurm" : "")
                    << "\n";
        }
        exit_code = r.ok() ? kExitOk : kExitError;
      } catch (const std::exception& e) {
        std::cerr << "granlab: " << e.what() << "\n";
        exit_code = kExitError;
      }
    });
    add_backup_command(*server_cmd, exit_code);
  }
  add_prune_command(app, exit_code);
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
