// The spool protocol's daemon side: what an executor whose workers take runs through spool
// directories (spool/run_spool.hpp; the Slurm executor is one) asks of the job service, which
// implements it. A third such executor (another batch system) reuses it as it is.
#pragma once

#include <cstdint>
#include <string>

#include "executor/run_executor.hpp"
#include "spool/run_spool.hpp"

namespace granlab::daemon {

class SpoolRunHost {
 public:
  virtual ~SpoolRunHost() = default;
  // Writes the run's inputs into the spool and marks it running; false: nothing to submit
  // (cancelled meanwhile, or served from the store).
  virtual bool prepare_run(const RunTask& task, const spool::RunSpool& spool) = 0;
  // The worker ended: ingest the spool's result, or without one record `failure`.
  virtual void run_ended(const RunTask& task, const spool::RunSpool& spool,
                         const std::string& failure) = 0;
  // A running worker's news: its progress, its checkpoint, and the layer it settled (stored
  // at once, so that runs submitted after it start from it instead of settling again).
  virtual void run_progress(std::int64_t run_id, const spool::RunSpool& spool) = 0;
  virtual bool run_still_running(std::int64_t run_id) = 0;  // not cancelled meanwhile
  // No longer followed (cancelled): its live entry and its spool go.
  virtual void run_forgotten(std::int64_t run_id, const spool::RunSpool& spool) = 0;
};

}  // namespace granlab::daemon
