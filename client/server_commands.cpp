// granlab server status, server backup, server audit and prune: what the admin of a shared
// granlabd runs (docs/deploy.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "connection_options.hpp"
#include "daemon_client.hpp"
#include "exit_codes.hpp"
#include "job_commands.hpp"
#include "server_reply_output.hpp"

namespace granlab::client {

namespace {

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

// granlab server audit: who submitted, cancelled, pruned and backed up what (admin only),
// oldest first, the newest --limit entries.
void add_audit_command(CLI::App& server_cmd, int& exit_code) {
  auto* cmd = server_cmd.add_subcommand(
      "audit", "the audit log: who submitted, cancelled, pruned and backed up what (admin)");
  auto server = std::make_shared<ConnectionOptions>();
  auto user = std::make_shared<std::string>();
  auto action = std::make_shared<std::string>();
  auto limit = std::make_shared<int>(50);
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--user", *user, "only this user's entries");
  cmd->add_option("--action", *action, "only submit, cancel, prune or backup")
      ->check(CLI::IsMember({"submit", "cancel", "prune", "backup"}));
  cmd->add_option("--limit", *limit, "the newest N entries (default 50, at most 1000)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--json", *json, "print the API's JSON");
  server->add_to(cmd);
  cmd->callback([&exit_code, server, user, action, limit, json] {
    try {
      std::string path = "/v1/admin/audit?limit=" + std::to_string(*limit);
      if (!user->empty()) path += "&user=" + *user;
      if (!action->empty()) path += "&action=" + *action;
      DaemonClient client(server->resolve());
      const ApiReply r = client.get(path);
      if (!r.ok()) {
        exit_code = report_server_refusal(r, "no audit log");
        return;
      }
      const nlohmann::json j = r.json();
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        const auto& entries = j["entries"];
        std::printf("%-24s %-12s %-6s %-7s %-16s %-6s %s\n", "time", "user", "role", "action",
                    "target", "status", "detail");
        for (auto e = entries.rbegin(); e != entries.rend(); ++e)
          std::printf(
              "%-24s %-12s %-6s %-7s %-16s %-6d %s\n", (*e)["time"].get<std::string>().c_str(),
              (*e)["user"].get<std::string>().c_str(), (*e)["role"].get<std::string>().c_str(),
              (*e)["action"].get<std::string>().c_str(), (*e)["target"].get<std::string>().c_str(),
              (*e)["status"].get<int>(), (*e)["detail"].dump().c_str());
        if (entries.empty()) std::cerr << "the audit log has no such entries\n";
      }
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = kExitError;
    }
  });
}

}  // namespace

void add_server_commands(CLI::App& app, int& exit_code) {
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
    add_audit_command(*server_cmd, exit_code);
  }
  add_prune_command(app, exit_code);
}

}  // namespace granlab::client
