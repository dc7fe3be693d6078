// The Slurm executor's settings: the config file's "slurm" object and granlabd's --slurm-*
// flags (docs/deploy.md). Every field has a default that works on a cluster whose nodes see
// this machine's ./var.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/field_error.hpp"

namespace granlab::daemon {

struct SlurmOptions {
  std::string partition, account;  // sbatch --partition, --account ("": the cluster's default)
  std::string time_limit;          // sbatch --time ("": the partition's default)
  std::string spool_dir = "./var/spool";  // must be the same path on every node
  std::string worker_program;             // granlab-sim; "": the one beside granlabd
  std::vector<std::string> sbatch_args;   // more, e.g. "--qos=long"
  double poll_seconds = 5;
  double grace_seconds = 60;
  double checkpoint_seconds = 60;  // the worker's
  int max_attempts = 5;            // submissions of one run
  int parallel_runs = 16;          // Slurm jobs at once (also the planner's lanes)
};

// Applies the config's "slurm" object; unknown or bad fields go to `errors` as "slurm.<field>".
void apply_slurm_json(SlurmOptions& o, const nlohmann::json& j, std::vector<FieldError>& errors);
void check_slurm_options(const SlurmOptions& o, std::vector<FieldError>& errors);

}  // namespace granlab::daemon
