#include "jobs/job_limits.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "config/config_comment.hpp"
#include "scene/json_object_reader.hpp"

namespace granlab::daemon {

namespace {

// 50 -> "50", 2e10 -> "2e+10": a limit as an admin would write it.
std::string number_text(double x) {
  if (x == std::floor(x) && std::fabs(x) < 1e6) return std::to_string(std::int64_t(x));
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

// "limits.<name>" must be a whole number from 1 to `ceiling`.
template <class T>
void read_limit(const nlohmann::json& j, const char* name, double ceiling, T& out,
                std::vector<FieldError>& errors) {
  const auto it = j.find(name);
  if (it == j.end()) return;
  const std::string field = std::string("limits.") + name;
  if (!it->is_number() || !(it->get<double>() >= 1) || it->get<double>() > ceiling ||
      std::floor(it->get<double>()) != it->get<double>()) {
    errors.push_back({field, JsonObjectReader::describe(*it),
                      "a whole number from 1 to " + number_text(ceiling)});
    return;
  }
  out = T(it->get<double>());
}

}  // namespace

JobLimits JobLimits::none() {
  JobLimits l;
  l.max_runs_per_job = std::numeric_limits<int>::max();
  l.max_grains = std::numeric_limits<int>::max();
  l.max_steps_per_run = l.max_samples_per_run = std::numeric_limits<double>::infinity();
  l.max_queued_runs = std::numeric_limits<std::int64_t>::max();
  l.max_run_wall_seconds = std::numeric_limits<double>::infinity();
  return l;
}

nlohmann::json to_json(const JobLimits& l) {
  return {{"runs_per_job", l.max_runs_per_job},   {"grains", l.max_grains},
          {"steps_per_run", l.max_steps_per_run}, {"samples_per_run", l.max_samples_per_run},
          {"queued_runs", l.max_queued_runs},     {"run_wall_seconds", l.max_run_wall_seconds}};
}

void apply_limits_json(JobLimits& l, const nlohmann::json& j, std::vector<FieldError>& errors) {
  if (!j.is_object()) {
    errors.push_back({"limits", JsonObjectReader::describe(j),
                      "an object: runs_per_job, grains, steps_per_run, samples_per_run, "
                      "queued_runs, run_wall_seconds"});
    return;
  }
  read_limit(j, "runs_per_job", 1e6, l.max_runs_per_job, errors);
  read_limit(j, "grains", 1e7, l.max_grains, errors);
  read_limit(j, "steps_per_run", 1e15, l.max_steps_per_run, errors);
  read_limit(j, "samples_per_run", 1e10, l.max_samples_per_run, errors);
  read_limit(j, "queued_runs", 1e9, l.max_queued_runs, errors);
  read_limit(j, "run_wall_seconds", 1e9, l.max_run_wall_seconds, errors);
  for (const auto& [key, value] : j.items())
    if (!to_json(JobLimits{}).contains(key) && !is_config_comment(key))
      errors.push_back({"limits." + key, value.dump(),
                        "no such limit (known: runs_per_job, grains, steps_per_run, "
                        "samples_per_run, queued_runs, run_wall_seconds)"});
}

std::vector<FieldError> check_run_limits(int grains, double planned_steps, double samples,
                                         const JobLimits& l, const std::string& prefix) {
  std::vector<FieldError> errors;
  const auto over = [&](const std::string& field, const std::string& found, double limit,
                        const char* what, const char* name) {
    errors.push_back(
        {prefix + field, found,
         "at most " + number_text(limit) + " " + what + " (the server's limits." + name + ")"});
  };
  if (grains > l.max_grains)
    over("grains.count", std::to_string(grains), l.max_grains, "grains", "grains");
  if (planned_steps > l.max_steps_per_run)
    over("run", number_text(planned_steps) + " planned steps", l.max_steps_per_run,
         "planned steps per run", "steps_per_run");
  if (samples > l.max_samples_per_run)
    over("run.samples_per_cycle", number_text(samples) + " samples", l.max_samples_per_run,
         "stored samples per run", "samples_per_run");
  return errors;
}

RunWallLimit::RunWallLimit(double limit)
    : std::runtime_error("stopped at the server's limit of " + number_text(limit) +
                         " s of wall time per run (limits.run_wall_seconds)") {}

QueueFull::QueueFull(std::int64_t q, std::int64_t a, std::int64_t lim)
    : std::runtime_error("the queue holds " + std::to_string(q) + " runs; this job's " +
                         std::to_string(a) + " would pass the server's limit of " +
                         std::to_string(lim) + " queued runs (limits.queued_runs)"),
      queued(q),
      adding(a),
      limit(lim) {}

}  // namespace granlab::daemon
