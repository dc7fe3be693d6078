// Runs on a Slurm cluster: each run is one `sbatch --parsable` job running granlab-sim
// --spool on a node, its spool on storage the nodes share (spool/run_spool.hpp). One thread
// submits, follows and cancels: `squeue --states=all` by job name for the jobs it knows,
// `sacct -X` for those squeue no longer shows (after a grace period: accounting lags, and a
// job briefly missing is not lost), and the spool itself where there is no sacct. A job that
// a time limit, a preemption or a failed node stopped is submitted again and continues from
// its checkpoint. The daemon's restart re-attaches to every job in slurm_runs.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "executor/run_executor.hpp"
#include "executor/spool_run_host.hpp"
#include "slurm/slurm_options.hpp"
#include "slurm/slurm_states.hpp"
#include "spool/run_spool.hpp"
#include "store/slurm_run_store.hpp"

namespace granlab::daemon {

class SlurmExecutor final : public RunExecutor {
 public:
  SlurmExecutor(SlurmOptions options, Database& database, SpoolRunHost& host);
  ~SlurmExecutor() override;
  // Follows the jobs a previous granlabd submitted (slurm_runs), then starts the thread.
  void start() override;
  // A line for the log at start: which commands answer, the spool, the worker.
  std::string describe() const override;
  const char* kind() const override { return "slurm"; }
  bool runs_outlive_the_daemon() const override { return true; }

  void push(const RunTask& task) override;
  void cancel_job(std::int64_t job_id) override;
  void stop() override;
  bool stopping() const override { return stopping_.load(); }
  int workers() const override { return options_.parallel_runs; }
  std::size_t queued() const override;
  int busy() const override;
  double busy_seconds() const override { return 0; }
  bool has_sacct() const { return has_sacct_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Tracked {
    RunTask task;
    SlurmRunRow row;
    Clock::time_point submitted;  // of this attempt, or the re-attach for an old one
    std::optional<std::int64_t> checkpoint_stamp;  // of the checkpoint this attempt started from
    std::optional<Clock::time_point> end_seen;     // Slurm said it ended, without a result
  };
  void loop();
  void submit_waiting();
  void submit_new(const RunTask& task);  // a new run: its spool, its inputs, then submit()
  void submit(Tracked t);
  void cancel_requested();
  void poll();
  // Ends, resubmits or keeps a job whose last known Slurm line is `line` (none: unknown).
  void settle(Tracked& t, const std::optional<SlurmJobLine>& line, bool& forget);
  // squeue, or sacct back to `since_seconds` ago and an hour, about the jobs of these names.
  std::vector<SlurmJobLine> query(const std::vector<std::string>& names, bool accounting,
                                  double since_seconds);

  SlurmOptions options_;
  SlurmRunStore store_;
  SpoolRunHost& host_;
  bool has_sacct_ = false;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<RunTask> waiting_;
  std::set<std::int64_t> cancel_jobs_;
  std::map<std::int64_t, Tracked> tracked_;  // by run id; the executor thread's own
  std::atomic<int> submitted_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

// The factory granlabd's configuration hands the job service for `executor: slurm`.
ExecutorFactory slurm_executor(SlurmOptions options);

}  // namespace granlab::daemon
