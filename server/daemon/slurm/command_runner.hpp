// Runs an external program (Slurm's sbatch, squeue, sacct, scancel) without a shell, with its
// output captured and a time limit: a hung slurmctld must not hang the daemon's poll.
#pragma once

#include <string>
#include <vector>

namespace granlab::daemon {

struct CommandResult {
  int exit_code = -1;  // -1: could not start, or killed at the time limit
  std::string out, err;
  bool timed_out = false;
};

// argv[0] is looked up in PATH. Never throws for the program's failure: read the result.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_seconds = 30);

}  // namespace granlab::daemon
