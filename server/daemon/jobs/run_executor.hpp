// Where runs execute: granlabd's own worker threads (RunPool, the default) or a Slurm cluster
// (SlurmExecutor). The job service plans and records; an executor only takes runs, cancels a
// job's runs and says how busy it is.
#pragma once

#include <cstddef>
#include <cstdint>

namespace granlab::daemon {

struct RunTask {
  std::int64_t run_id = 0, job_id = 0;
};

class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual void push(const RunTask& task) = 0;
  // Drops the job's waiting runs and stops its running ones.
  virtual void cancel_job(std::int64_t job_id) = 0;
  // Stops taking runs. The pool stops its engines; Slurm's jobs go on, and the next start
  // follows them again.
  virtual void stop() = 0;
  virtual bool stopping() const = 0;
  virtual int workers() const = 0;  // runs it executes at once: the planner's lanes
  virtual std::size_t queued() const = 0;
  virtual int busy() const = 0;
  virtual double busy_seconds() const = 0;  // summed over workers since start (0: not known)
};

}  // namespace granlab::daemon
