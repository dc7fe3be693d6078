// Where runs execute: granlabd's own worker threads (pool/run_pool.hpp, the default) or a
// cluster (slurm/slurm_executor.hpp). The job service plans and records; an executor only
// takes runs, cancels a job's runs and says how busy it is. The job service is handed a
// factory (granlabd's configuration chooses it), so it names no executor itself.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace granlab::daemon {

class Database;
class SpoolRunHost;

struct RunTask {
  std::int64_t run_id = 0, job_id = 0;
};

class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  // Follows what a previous process left with it (a cluster's jobs); then takes runs.
  virtual void start() {}
  virtual void push(const RunTask& task) = 0;
  // Drops the job's waiting runs and stops its running ones.
  virtual void cancel_job(std::int64_t job_id) = 0;
  // Stops taking runs. The pool stops its engines; Slurm's jobs go on, and the next start
  // follows them again.
  virtual void stop() = 0;
  virtual bool stopping() const = 0;
  // Its runs outlive this process (they are followed again at the next start), so a restart
  // must not requeue them.
  virtual bool runs_outlive_the_daemon() const { return false; }
  virtual const char* kind() const = 0;      // "local", "slurm": the API's executor
  virtual std::string describe() const = 0;  // a line for the log at start
  virtual int workers() const = 0;           // runs it executes at once: the planner's lanes
  virtual std::size_t queued() const = 0;
  virtual int busy() const = 0;
  virtual double busy_seconds() const = 0;  // summed over workers since start (0: not known)
};

// What the job service offers the executor it is given.
struct ExecutorHosts {
  // Simulates the run in this process; `cancel` turns true on cancel or stop.
  std::function<void(const RunTask&, const std::atomic<bool>& cancel)> execute;
  SpoolRunHost& spool;  // for an executor whose workers take runs through spool directories
  Database& database;   // for an executor's own tables (slurm_runs)
};
using ExecutorFactory = std::function<std::unique_ptr<RunExecutor>(const ExecutorHosts&)>;

}  // namespace granlab::daemon
