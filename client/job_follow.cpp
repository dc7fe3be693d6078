#include "job_follow.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "exit_codes.hpp"

namespace granlab::client {

namespace {

using Clock = std::chrono::steady_clock;

std::string progress_text(const nlohmann::json& job, double steps_per_second) {
  const auto& p = job["progress"];
  char buf[200];
  const double frac = p["steps_planned"].get<double>() > 0
                          ? p["steps_done"].get<double>() / p["steps_planned"].get<double>()
                          : 0.0;
  std::snprintf(
      buf, sizeof buf, "job %lld %s: runs %d/%d%s, %.3g steps/s, ETA %s",
      job["id"].get<long long>(), job["state"].get<std::string>().c_str(),
      p["runs_done"].get<int>(), p["runs_planned"].get<int>(),
      p["more_runs_possible"].get<bool>() ? "+" : "", steps_per_second,
      p["eta_seconds"].is_null() ? "?" : duration_text(p["eta_seconds"].get<double>()).c_str());
  std::string bar = "[";
  const int width = 24, filled = int(std::lround(std::min(1.0, std::max(0.0, frac)) * width));
  bar += std::string(filled, '#') + std::string(width - filled, '.') + "] ";
  return bar + buf;
}

bool ended(const nlohmann::json& job) {
  const std::string s = job["state"];
  return s == "succeeded" || s == "failed" || s == "cancelled";
}

}  // namespace

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  return buf;
}

FollowDisplay display_for_stderr() {
  return isatty(STDERR_FILENO) ? FollowDisplay::bar : FollowDisplay::lines;
}

int exit_code_for(const nlohmann::json& job) {
  const std::string s = job["state"];
  if (s == "succeeded") return kExitOk;
  if (s == "cancelled") return kExitCancelled;
  return kExitJobFailed;
}

std::optional<nlohmann::json> follow_job(DaemonClient& client, long long id, FollowDisplay display,
                                         double timeout) {
  const auto start = Clock::now();
  auto last_line = Clock::time_point{};
  long long after = 0;
  double last_steps = -1, rate = 0;
  auto last_t = start;
  nlohmann::json job;
  for (;;) {
    const auto reply = client.get("/v1/jobs/" + std::to_string(id) +
                                  "/events?after=" + std::to_string(after) + "&wait=2");
    if (!reply.ok())
      throw ServerRefused(reply.status, "following job " + std::to_string(id) + ": HTTP " +
                                            std::to_string(reply.status) + " " + reply.body);
    const auto body = reply.json();
    job = body["job"];
    after = body["last_event_id"];
    const auto now = Clock::now();
    const double steps = job["progress"]["steps_done"];
    const double dt = std::chrono::duration<double>(now - last_t).count();
    if (last_steps >= 0 && dt > 0.5) {
      rate = std::max(0.0, steps - last_steps) / dt;
      last_steps = steps;
      last_t = now;
    } else if (last_steps < 0) {
      last_steps = steps;
      last_t = now;
    }
    for (const auto& e : body["events"])
      if (display != FollowDisplay::quiet) {
        if (display == FollowDisplay::bar) std::cerr << "\r\033[K";
        std::cerr << e["time"].get<std::string>() << "  " << e["message"].get<std::string>()
                  << "\n";
      }
    if (display == FollowDisplay::bar) {
      std::cerr << "\r\033[K" << progress_text(job, rate) << std::flush;
    } else if (display == FollowDisplay::lines && now - last_line > std::chrono::seconds(5)) {
      std::cerr << progress_text(job, rate) << "\n";
      last_line = now;
    }
    if (ended(job)) {
      if (display == FollowDisplay::bar) std::cerr << "\n";
      return job;
    }
    if (timeout > 0 && std::chrono::duration<double>(now - start).count() > timeout) {
      if (display == FollowDisplay::bar) std::cerr << "\n";
      return std::nullopt;
    }
  }
}

}  // namespace granlab::client
