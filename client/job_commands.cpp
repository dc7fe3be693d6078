#include "job_commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "connection_options.hpp"
#include "exit_codes.hpp"
#include "guarded_command.hpp"
#include "input_text.hpp"
#include "job_follow.hpp"
#include "quantity_text.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "scene/json_bounded_parse.hpp"
#include "server_reply_output.hpp"
#include "set_assignment.hpp"

namespace granlab::client {

namespace {

struct Common {
  ConnectionOptions connection;
  bool json = false;
};

void add_common(CLI::App* cmd, Common& c) {
  c.connection.add_to(cmd);
  cmd->add_flag("--json", c.json, "print the API's JSON");
}

// `--set a.b=value`: value as JSON when it parses (1e4, true, "x"), else as a string.
void apply_set(nlohmann::json& scene, const std::string& assignment) {
  const auto [key, value] = parse_assignment(assignment);
  set_field(scene, key, value);
}

struct SceneOptions {
  std::string file, preset, accuracy;
  std::vector<std::string> sets;
  nlohmann::json build() const {
    nlohmann::json scene = nlohmann::json::object();
    if (!file.empty()) {
      try {
        scene = parse_json_bounded(read_input_text(file));
      } catch (const JsonTooDeep& e) {
        throw InvalidInput({{file, e.found(), JsonTooDeep::allowed()}});
      } catch (const nlohmann::json::exception& e) {
        throw InvalidInput(
            {{file, "text that is not JSON", std::string("a scene in JSON (") + e.what() + ")"}});
      }
    } else {
      scene["preset"] = preset.empty() ? "ristow1997" : preset;
    }
    if (!accuracy.empty()) {
      scene["accuracy"] = accuracy;
      // Said whenever a preset is used: what it costs in accuracy and time, measured.
      const std::string line = accuracy_summary_line(accuracy_preset(accuracy));
      std::cerr << "accuracy preset " << line << "\n";
    }
    for (const auto& s : sets) apply_set(scene, s);
    return scene;
  }
};

void add_scene_options(CLI::App* cmd, SceneOptions& s) {
  cmd->add_option("scene", s.file, "scene file (JSON), or - for standard input");
  cmd->add_option("--preset", s.preset,
                  "start from a preset instead of a file (default ristow1997)");
  cmd->add_option("--accuracy", s.accuracy,
                  "accuracy preset: quick, standard, stiff or paper (granlab presets)");
  cmd->add_option("--set", s.sets, "override a scene field: KEY=VALUE, e.g. contact.kn=1e4");
}

// Submits a job body; prints the id (or the job JSON) and follows it with --wait.
int submit_body(const Common& c, const nlohmann::json& body, bool wait) {
  DaemonClient client(c.connection.resolve());
  const auto r = client.post("/v1/jobs", body);
  if (r.status != 202) return report_server_refusal(r, "job refused");
  const auto job = r.json();
  const long long id = job["id"];
  if (!wait) {
    if (c.json)
      std::cout << job.dump(2) << "\n";
    else
      std::cout << id << "\n";
    return kExitOk;
  }
  std::cerr << "job " << id << " accepted (" << client.address().url() << "/v1/jobs/" << id
            << ")\n";
  const auto done = follow_job(client, id, display_for_stderr());
  if (c.json)
    std::cout << done->dump(2) << "\n";
  else
    std::cout << id << "\n";
  if (done->value("state", "") == "failed")
    std::cerr << "granlab: job " << id << " failed: " << done->value("error", "") << "\n";
  return exit_code_for(*done);
}

}  // namespace

void add_job_commands(CLI::App& app, int& exit_code) {
  // submit
  {
    auto* cmd =
        app.add_subcommand("submit", "submit a run, or a sweep over amplitudes and frequencies");
    auto c = std::make_shared<Common>();
    auto s = std::make_shared<SceneOptions>();
    auto amplitudes = std::make_shared<std::string>(),
         frequencies = std::make_shared<std::string>();
    auto wait = std::make_shared<bool>(false);
    add_common(cmd, *c);
    add_scene_options(cmd, *s);
    cmd->add_option("--amplitude", *amplitudes,
                    "sweep amplitudes A0: 3cm, 30mm, 0.03, or a list 3cm,7cm");
    cmd->add_option("--frequency", *frequencies,
                    "sweep frequencies: FROM:TO:COUNT (1.0:3.0:15) or a list");
    cmd->add_flag("--wait", *wait, "follow the job until it ends");
    cmd->callback([&exit_code, c, s, amplitudes, frequencies, wait] {
      exit_code = guarded([&] {
        nlohmann::json body = {{"scene", s->build()}};
        if (amplitudes->empty() && frequencies->empty()) {
          body["kind"] = "run";
        } else {
          if (amplitudes->empty() || frequencies->empty())
            throw InvalidInput({{amplitudes->empty() ? "--amplitude" : "--frequency", "missing",
                                 "a sweep needs both --amplitude and --frequency"}});
          body["kind"] = "sweep";
          body["amplitudes"] = parse_lengths(*amplitudes, "--amplitude");
          body["frequencies"] = parse_frequencies(*frequencies, "--frequency");
        }
        return submit_body(*c, body, *wait);
      });
    });
  }
  // fc
  {
    auto* cmd =
        app.add_subcommand("fc", "search the critical frequency f_c at one amplitude (adaptive)");
    auto c = std::make_shared<Common>();
    auto s = std::make_shared<SceneOptions>();
    auto amplitude = std::make_shared<std::string>(),
         tolerance = std::make_shared<std::string>();
    auto max_runs = std::make_shared<int>(40);
    auto wait = std::make_shared<bool>(false);
    add_common(cmd, *c);
    add_scene_options(cmd, *s);
    cmd->add_option("--amplitude", *amplitude, "A0: 3cm, 30mm or 0.03 (m)")->required();
    cmd->add_option("--tolerance", *tolerance,
                    "relative σ(f_c) to reach: 2% or 0.02 (default 2%, or the accuracy preset's)");
    cmd->add_option("--max-runs", *max_runs, "at most this many search runs (default 40)");
    cmd->add_flag("--wait", *wait, "follow the job until it ends");
    cmd->callback([&exit_code, c, s, amplitude, tolerance, max_runs, wait] {
      exit_code = guarded([&] {
        nlohmann::json body = {{"kind", "fc_search"},
                               {"scene", s->build()},
                               {"amplitude", parse_length(*amplitude, "--amplitude")},
                               {"max_runs", *max_runs}};
        if (!tolerance->empty()) body["tolerance"] = parse_fraction(*tolerance, "--tolerance");
        return submit_body(*c, body, *wait);
      });
    });
  }
  // jobs
  {
    auto* cmd = app.add_subcommand("jobs", "list jobs, newest first");
    auto c = std::make_shared<Common>();
    auto state = std::make_shared<std::string>();
    auto limit = std::make_shared<int>(20);
    auto mine = std::make_shared<bool>(false);
    auto owner = std::make_shared<std::string>();
    add_common(cmd, *c);
    cmd->add_option("--state", *state,
                    "only jobs in this state (queued, running, succeeded, failed, cancelled)");
    cmd->add_option("--limit", *limit, "at most this many (default 20)");
    cmd->add_flag("--mine", *mine, "only the jobs submitted with this token");
    cmd->add_option("--owner", *owner, "only the jobs of this user (a name in the token file)")
        ->excludes(cmd->get_option("--mine"));
    cmd->callback([&exit_code, c, state, limit, mine, owner] {
      exit_code = guarded([&] {
        DaemonClient client(c->connection.resolve());
        std::string target = "/v1/jobs?limit=" + std::to_string(*limit);
        if (!state->empty()) target += "&state=" + url_encode(*state);
        if (*mine) target += "&mine=true";
        if (!owner->empty()) target += "&owner=" + url_encode(*owner);
        const auto r = client.get(target);
        if (!r.ok()) return report_server_refusal(r, "cannot list jobs");
        const auto body = r.json();
        if (c->json) {
          std::cout << body.dump(2) << "\n";
          return kExitOk;
        }
        std::printf("%6s  %-9s  %-9s  %9s  %-24s  %s\n", "ID", "KIND", "STATE", "RUNS", "CREATED",
                    "OWNER");
        for (const auto& j : body["jobs"]) {
          const auto& p = j["progress"];
          const std::string runs = std::to_string(p["runs_done"].get<int>()) + "/" +
                                   std::to_string(p["runs_planned"].get<int>());
          const std::string who = j.value("owner", "");
          std::printf("%6lld  %-9s  %-9s  %9s  %-24s  %s\n", j["id"].get<long long>(),
                      j["kind"].get<std::string>().c_str(), j["state"].get<std::string>().c_str(),
                      runs.c_str(), j["created"].get<std::string>().c_str(),
                      who.empty() ? "-" : who.c_str());
        }
        return kExitOk;
      });
    });
  }
  // show, watch, wait, cancel: one job id each
  for (const char* name : {"show", "watch", "wait", "cancel"}) {
    const std::string n = name;
    const char* help = n == "show"    ? "one job: state, progress, error"
                       : n == "watch" ? "follow a job: progress bar on a terminal, lines otherwise"
                       : n == "wait"  ? "wait silently until a job ends (exit code by its state)"
                                      : "cancel a queued or running job";
    auto* cmd = app.add_subcommand(name, help);
    auto c = std::make_shared<Common>();
    auto id = std::make_shared<long long>(0);
    auto timeout = std::make_shared<std::string>();
    add_common(cmd, *c);
    cmd->add_option("id", *id, "job id")->required();
    if (n == "wait" || n == "watch")
      cmd->add_option("--timeout", *timeout, "give up after 90s, 30m, 2h (exit 3)");
    cmd->callback([&exit_code, c, id, timeout, n] {
      exit_code = guarded([&] {
        DaemonClient client(c->connection.resolve());
        const std::string path = "/v1/jobs/" + std::to_string(*id);
        if (n == "show" || n == "cancel") {
          const auto r = n == "show" ? client.get(path)
                                     : client.post(path + "/cancel", nlohmann::json::object());
          if (!r.ok()) return report_server_refusal(r, n == "show" ? "no job" : "cannot cancel");
          const auto job = r.json();
          if (c->json) {
            std::cout << job.dump(2) << "\n";
          } else {
            const auto& p = job["progress"];
            const double done = p["steps_done"], planned = p["steps_planned"];
            char steps[160];
            std::snprintf(steps, sizeof steps, "steps %.3g of %.3g (%.1f %%), ETA %s", done,
                          planned, planned > 0 ? 100.0 * done / planned : 0.0,
                          p["eta_seconds"].is_null()
                              ? "?"
                              : duration_text(p["eta_seconds"].get<double>()).c_str());
            std::cout << "job " << job["id"] << " (" << job["kind"].get<std::string>()
                      << "): " << job["state"].get<std::string>() << "\n  runs " << p["runs_done"]
                      << "/" << p["runs_planned"]
                      << (p.value("more_runs_possible", false) ? "+" : "") << ", " << steps
                      << "\n  created " << job["created"].get<std::string>() << ", updated "
                      << job["updated"].get<std::string>() << "\n";
            if (job.contains("error"))
              std::cout << "  error: " << job["error"].get<std::string>() << "\n";
          }
          return kExitOk;
        }
        const double limit = timeout->empty() ? 0 : parse_duration(*timeout, "--timeout");
        const auto done = follow_job(
            client, *id, n == "wait" ? FollowDisplay::quiet : display_for_stderr(), limit);
        if (!done) {
          std::cerr << "granlab: job " << *id << " still running after " << *timeout << "\n";
          return kExitTimeout;
        }
        if (c->json)
          std::cout << done->dump(2) << "\n";
        else if (n == "watch")
          std::cout << done->value("state", "") << "\n";
        if (done->value("state", "") == "failed")
          std::cerr << "granlab: job " << *id << " failed: " << done->value("error", "") << "\n";
        return exit_code_for(*done);
      });
    });
  }
}

}  // namespace granlab::client
