// A run as the API gives it (GET /v1/jobs/{id}/runs, GET /v1/runs/{id}; docs/api.md), read once
// into a type: the client's commands use its fields, not the reply's keys. A reply without a
// field the API always sends is refused naming it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/estimate.hpp"

namespace granlab::api {

struct RunReply {
  std::int64_t id = 0, job_id = 0;
  double amplitude = 0, frequency = 0;
  std::string purpose, state, error;
  std::string created;  // when its job planned it: the runs of one decision share it
  bool cached = false;  // served from the stored run cached_from
  std::optional<std::int64_t> cached_from;
  std::optional<Estimate> e_kin, t_gran;  // measured (succeeded runs)
  double cpu_seconds = 0, wall_seconds = 0;
  std::int64_t steps = 0;
  std::optional<int> solid_stop_cycle;  // run.stop_when_solid ended it in this cycle
  // Per measured cycle, from GET /v1/runs/{id}'s summary (empty when read from a job's list).
  std::vector<double> cycle_e_kin, cycle_t_gran;

  bool succeeded() const { return state == "succeeded"; }
};

// One run object; std::runtime_error naming the missing or mistyped field.
RunReply run_reply_from_json(const nlohmann::json& run);
// The body of GET /v1/jobs/{id}/runs: {"runs": [...]}.
std::vector<RunReply> run_list_from_json(const nlohmann::json& body);
// GET /v1/runs/{id}'s per-cycle means (its summary's cycles) into `run`.
void read_run_cycles(RunReply& run, const nlohmann::json& body);

}  // namespace granlab::api
