#include "slurm/slurm_options.hpp"

#include <algorithm>

#include "config/config_comment.hpp"
#include "scene/json_object_reader.hpp"

namespace granlab::daemon {

void apply_slurm_json(SlurmOptions& o, const nlohmann::json& j, std::vector<FieldError>& errors) {
  if (!j.is_object()) {
    errors.push_back({"slurm", j.dump(), "an object (partition, account, time_limit, ...)"});
    return;
  }
  JsonObjectReader r(j, "slurm", errors);
  if (r.has("partition")) r.string("partition", o.partition);
  if (r.has("account")) r.string("account", o.account);
  if (r.has("time_limit")) r.string("time_limit", o.time_limit);
  if (r.has("spool_dir")) r.string("spool_dir", o.spool_dir);
  if (r.has("worker_program")) r.string("worker_program", o.worker_program);
  if (r.has("poll_seconds")) r.number("poll_seconds", o.poll_seconds, "s");
  if (r.has("grace_seconds")) r.number("grace_seconds", o.grace_seconds, "s");
  if (r.has("checkpoint_seconds")) r.number("checkpoint_seconds", o.checkpoint_seconds, "s");
  if (r.has("max_attempts")) r.integer("max_attempts", o.max_attempts);
  if (r.has("parallel_runs")) r.integer("parallel_runs", o.parallel_runs);
  if (j.contains("sbatch_args")) {
    const auto& a = j["sbatch_args"];
    if (!a.is_array() ||
        !std::all_of(a.begin(), a.end(), [](const auto& v) { return v.is_string(); }))
      errors.push_back(
          {"slurm.sbatch_args", a.dump(), "an array of strings, e.g. [\"--qos=long\"]"});
    else
      o.sbatch_args = a.get<std::vector<std::string>>();
  }
  static const char* known[] = {
      "partition",      "account",       "time_limit",    "spool_dir",
      "worker_program", "poll_seconds",  "grace_seconds", "checkpoint_seconds",
      "max_attempts",   "parallel_runs", "sbatch_args"};
  for (const auto& [key, value] : j.items())
    if (std::find(std::begin(known), std::end(known), key) == std::end(known) &&
        !is_config_comment(key))
      errors.push_back({"slurm." + key, value.dump(),
                        "no such setting (known: partition, account, time_limit, spool_dir, "
                        "worker_program, poll_seconds, grace_seconds, checkpoint_seconds, "
                        "max_attempts, parallel_runs, sbatch_args)"});
}

void check_slurm_options(const SlurmOptions& o, std::vector<FieldError>& errors) {
  const auto range = [&](const char* field, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi))
      errors.push_back(
          {std::string("slurm.") + field, nlohmann::json(v).dump(),
           nlohmann::json(lo).dump() + " to " + nlohmann::json(hi).dump() + " " + unit});
  };
  range("poll_seconds", o.poll_seconds, 0.1, 3600, "seconds");
  range("grace_seconds", o.grace_seconds, 0, 86400, "seconds");
  range("checkpoint_seconds", o.checkpoint_seconds, 0.1, 86400, "seconds");
  range("max_attempts", o.max_attempts, 1, 100, "submissions");
  range("parallel_runs", o.parallel_runs, 1, 100000, "runs");
  if (o.spool_dir.empty())
    errors.push_back({"slurm.spool_dir", "\"\"", "a directory the nodes share"});
}

}  // namespace granlab::daemon
