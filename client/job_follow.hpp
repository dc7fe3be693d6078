// Following a job until it ends, by long poll on its events: a progress bar on a terminal,
// a plain line every few seconds otherwise (logs, CI), nothing when quiet.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon_client.hpp"

namespace granlab::client {

enum class FollowDisplay { quiet, lines, bar };
FollowDisplay display_for_stderr();  // bar on a terminal (unless NO_COLOR... bars stay plain)

// The job's final body, or nullopt when `timeout_seconds` (0: none) passed first.
std::optional<nlohmann::json> follow_job(DaemonClient& client, long long job_id,
                                         FollowDisplay display, double timeout_seconds = 0);

// "42s", "3m05s", "9h38m"; "?" when not known.
std::string duration_text(double seconds);

// The exit code for a job in this state (ok, cancelled, failed).
int exit_code_for(const nlohmann::json& job);

}  // namespace granlab::client
