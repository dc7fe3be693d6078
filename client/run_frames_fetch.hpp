// A run's frames from granlabd, for `granlab frames` and `granlab movie`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "daemon_client.hpp"

namespace granlab::client {

// The run's frame list (GET /v1/runs/{id}/frames: k, step, time, cycle, phase, grains), or
// null after saying on stderr why there is none (a refusal, or a scene without snapshots);
// `exit_code` is then set.
nlohmann::json fetch_frame_list(DaemonClient& client, long long run, int& exit_code);

// Frame k as `format` (vtp or dump); throws ServerRefused when the server refuses.
std::string fetch_frame(DaemonClient& client, long long run, long long k,
                        const std::string& format);

}  // namespace granlab::client
