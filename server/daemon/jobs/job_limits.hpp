// What one job may ask of a shared server, and what the queue may hold. The defaults let a
// lab run the paper's study unchanged; the admin raises or lowers them in the config's
// "limits" object (docs/security.md). A job over a limit is refused up front, the limit named.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/field_error.hpp"

namespace granlab::daemon {

struct JobLimits {
  int max_runs_per_job = 2000;
  int max_grains = 20000;                // grains.count of the scene
  double max_steps_per_run = 2e10;       // planned steps (settling + drive) of one run
  double max_samples_per_run = 2e6;      // stored samples of one run
  std::int64_t max_queued_runs = 20000;  // queued runs of all jobs together
  // Wall time of one run in this process; a run that reaches it is stopped and failed with
  // the limit named (no scene predicts its own speed well enough to refuse it up front).
  double max_run_wall_seconds = 7 * 86400.0;

  // For a job already accepted (read again after a restart): limits changed since then do
  // not fail it.
  static JobLimits none();
};

// The limits as the config file spells them: {"runs_per_job": .., "grains": .., ...}.
nlohmann::json to_json(const JobLimits& l);
// Reads the config's "limits" object into `l`; problems go to `errors` as "limits.<name>".
void apply_limits_json(JobLimits& l, const nlohmann::json& j, std::vector<FieldError>& errors);

// One planned run against the per-run limits: the errors name the field under `prefix` and
// the limit ("at most 2e+10 planned steps per run (the server's limits.steps_per_run)").
std::vector<FieldError> check_run_limits(int grains, double planned_steps, double samples,
                                         const JobLimits& l, const std::string& prefix);

// Thrown from a run's progress callback when it reaches limits.run_wall_seconds.
class RunWallLimit : public std::runtime_error {
 public:
  explicit RunWallLimit(double limit_seconds);
};

// Thrown when a submission would queue more runs than limits.queued_runs: the API answers
// 429 with Retry-After, as the queue drains by itself.
class QueueFull : public std::runtime_error {
 public:
  QueueFull(std::int64_t queued, std::int64_t adding, std::int64_t limit);
  std::int64_t queued, adding, limit;
};

}  // namespace granlab::daemon
