// The runs granlabd has sent to Slurm, one row per run while it is there (the slurm_runs
// table). The row, with the run's identity (a UUID, which the Slurm job carries in its name),
// is written before sbatch is called: a daemon that dies between the two finds the job by
// its name instead of submitting it twice, and a Slurm job id reused later is never taken
// for one of ours. The row goes when the run ends.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "store/database.hpp"

namespace granlab::daemon {

struct SlurmRunRow {
  std::int64_t run_id = 0, job_id = 0;  // job_id: granlab's job (from runs), not Slurm's
  std::string uuid;
  std::int64_t slurm_job_id = 0;  // 0: sbatch has not answered yet
  int attempt = 1;                // resubmissions after a time limit, preemption, node failure
  std::string submitted;          // UTC of the sbatch call of this attempt
  std::string spool;              // the run's spool directory
};

class SlurmRunStore {
 public:
  explicit SlurmRunStore(Database& db) : db_(db) {}
  void put(const SlurmRunRow& row);  // inserts or replaces the run's row
  void set_job_id(std::int64_t run_id, std::int64_t slurm_job_id);
  void drop(std::int64_t run_id);
  std::vector<SlurmRunRow> all();  // oldest first
  std::string job_name(const SlurmRunRow& r) const { return "granlab-" + r.uuid; }

 private:
  Database& db_;
};

}  // namespace granlab::daemon
