#include "run_frames_fetch.hpp"

#include <iostream>

#include "exit_codes.hpp"
#include "server_reply_output.hpp"

namespace granlab::client {

nlohmann::json fetch_frame_list(DaemonClient& client, long long run, int& exit_code) {
  const auto list = client.get("/v1/runs/" + std::to_string(run) + "/frames");
  if (!list.ok()) {
    exit_code = report_server_refusal(list, "no frames");
    return nullptr;
  }
  auto frames = list.json().at("frames");
  if (frames.empty()) {
    std::cerr << "granlab: run " << run
              << " has no frames: its scene has no output.snapshots (docs/scene.md)\n";
    exit_code = kExitError;
    return nullptr;
  }
  return frames;
}

std::string fetch_frame(DaemonClient& client, long long run, long long k,
                        const std::string& format) {
  const std::string target =
      "/v1/runs/" + std::to_string(run) + "/frames/" + std::to_string(k) + "?format=" + format;
  auto reply = client.get(target);
  if (!reply.ok())
    throw ServerRefused(reply.status, "GET " + target + ": HTTP " + std::to_string(reply.status) +
                                          " " + reply.body);
  return std::move(reply.body);
}

}  // namespace granlab::client
