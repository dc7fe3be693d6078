// What Slurm says of a job, read from `squeue` and `sacct` output, and what it means for the
// run it carries: still going, done (ingest its spool), stopped with a checkpoint to go on
// from (time limit, preemption, a failed node), failed, or cancelled. Pure functions: the
// executor's decisions are tested on Slurm's own words without a cluster.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granlab::daemon {

enum class SlurmPhase { active, completed, stopped, failed, cancelled };

// PENDING, RUNNING, REQUEUED, ... → active; COMPLETED → completed; TIMEOUT, PREEMPTED,
// NODE_FAIL, BOOT_FAIL → stopped; CANCELLED (also "CANCELLED by 0") → cancelled; FAILED,
// OUT_OF_MEMORY, DEADLINE and anything unknown → failed.
SlurmPhase slurm_phase(std::string_view state);
const char* to_string(SlurmPhase p);

struct SlurmJobLine {
  std::int64_t job_id = 0;
  std::string name, state, reason, exit_code;  // exit_code: sacct's "N:S" ("" from squeue)
};

// `squeue --noheader -o '%i|%j|%T|%r'`
std::vector<SlurmJobLine> parse_squeue(std::string_view text);
// `sacct -X -n -P -o JobID,JobName,State,ExitCode,Reason`
std::vector<SlurmJobLine> parse_sacct(std::string_view text);
// The line of job `job_id` named `name`, else (the id not yet known) the newest one named `name`.
std::optional<SlurmJobLine> find_job(const std::vector<SlurmJobLine>& lines,
                                     const std::string& name, std::int64_t job_id);
// `sbatch --parsable` prints "ID" or "ID;CLUSTER".
std::optional<std::int64_t> parse_sbatch_job_id(std::string_view out);

}  // namespace granlab::daemon
