// The daemon's job logic: accepts jobs, turns them into runs on the worker pool, records every
// step in the store, and when a job's runs have all ended decides what comes next — more runs
// (an f_c search), or the analysis and the final state, committed together.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "executor/run_executor.hpp"
#include "executor/spool_run_host.hpp"
#include "jobs/job_request.hpp"
#include "jobs/settle_once.hpp"
#include "jobs/storage_watch.hpp"
#include "store/checkpoint_store.hpp"
#include "store/frame_store.hpp"
#include "store/job_store.hpp"
#include "store/series_store.hpp"
#include "store/settled_layer_store.hpp"
#include "store/slurm_run_store.hpp"

namespace granlab::daemon {

struct JobProgress {
  int runs_done = 0, runs_planned = 0, runs_cached = 0;
  double steps_done = 0, steps_planned = 0;
  std::optional<double> eta_seconds;  // from the measured speed; none before any is measured
  bool more_runs_possible = false;    // an f_c search may still add runs
};

struct ServiceCounters {
  int workers = 0, busy_workers = 0;
  std::size_t queued_runs = 0;
  double busy_seconds = 0;
  double steps_per_second = 0;      // summed over the running engines, now
  std::int64_t steps_total = 0;     // engine steps since start
  std::int64_t job_decisions = 0;   // decide() calls that found every run of a job ended
  std::int64_t request_parses = 0;  // stored requests parsed (once per job and process)
};

class JobService : private SpoolRunHost {
 public:
  // Runs execute where the executor `executor` makes puts them (pool_executor(workers):
  // threads of this process; slurm_executor(options): a cluster).
  JobService(JobStore& jobs, SeriesStore& series, const ExecutorFactory& executor,
             JobLimits limits = {});
  ~JobService();

  // Requeues what a previous process left running and resumes every unfinished job.
  void start();
  // Validates and stores the job, queues its runs. Throws InvalidInput.
  // `owner`: who submits it (a token's name), kept with the job.
  JobRecord submit(const nlohmann::json& body, const std::string& owner = "");
  struct CancelOutcome {
    std::optional<JobRecord> job;  // none: no such job
    bool cancelled_now = false;    // false: it had already ended
  };
  CancelOutcome cancel(std::int64_t job_id);
  // Stops the workers; running engines stop at their next check, their runs go back to queued.
  void shutdown();

  JobProgress progress(const JobRecord& job);
  nlohmann::json job_json(const JobRecord& job);       // the API's job body without the request
  std::string job_text(const JobRecord& job);          // the whole job body, request included
  nlohmann::json job_json_full(const JobRecord& job);  // the same as JSON
  ServiceCounters counters() const;
  // Wall seconds between two checkpoints of a running run; 0: none. Before start().
  void set_checkpoint_interval(double seconds) { checkpoint_seconds_ = seconds; }
  bool has_running_engine(std::int64_t job_id) const;  // e.g. still stopping after a cancel
  int workers() const { return executor_->workers(); }
  // "N workers", or the Slurm executor's spool, worker and whether sacct answers.
  std::string executor_description() const { return executor_->describe(); }
  const char* executor_kind() const { return executor_->kind(); }
  std::size_t parked_runs() const { return storage_watch_.parked(); }  // waiting for storage

 private:
  // The spool protocol's questions (job_service_spool.cpp).
  bool prepare_run(const RunTask& task, const spool::RunSpool& spool) override;
  void run_ended(const RunTask& task, const spool::RunSpool& spool,
                 const std::string& failure) override;
  void run_progress(std::int64_t run_id, const spool::RunSpool& spool) override;
  void store_spooled_layer(const spool::RunSpool& spool);
  bool run_still_running(std::int64_t run_id) override;
  void run_forgotten(std::int64_t run_id, const spool::RunSpool& spool) override;

  void execute(const RunTask& task, const std::atomic<bool>& cancel);
  void run_task(const RunTask& task, const std::atomic<bool>& cancel);
  bool reuse_stored(const RunRecord& run);  // true: the run took (or lost) a stored result
  // A chained run's start: its predecessor's end state; none for the first of its chain.
  // Throws std::runtime_error when the predecessor failed or stored no state.
  std::optional<std::vector<GrainInit>> chain_start_of(const RunRecord& run);
  void after_run(std::int64_t job_id);      // the job's next step, under plan_mutex_
  void decide(std::int64_t job_id);
  // A job's request and scene, parsed once: kept from submit(), or read from the stored
  // request at the job's first decision after a restart. Under plan_mutex_.
  struct ParsedJob {
    JobRequest request;
    Scene scene;
  };
  const ParsedJob& parsed(const JobRecord& job);
  void finish(const JobRecord& job, const ParsedJob& p, const std::vector<RunRecord>& runs);
  void queue_runs(const std::vector<RunRecord>& runs);
  // The runs to queue now: every queued one, or for a chained sweep its next one (none while
  // one of it runs).
  static std::vector<RunRecord> startable(const std::vector<RunRecord>& runs);

  JobStore& jobs_;
  SeriesStore& series_;
  SettledLayerStore settled_layers_;
  CheckpointStore checkpoints_;
  FrameStore frames_;
  std::atomic<double> checkpoint_seconds_{60};
  SettleOnce settle_once_{settled_layers_};  // one settling per settle key at a time
  JobLimits limits_;
  std::mutex plan_mutex_;  // one job decision at a time: two runs ending together plan once
  std::unordered_map<std::int64_t, ParsedJob> parsed_;  // unfinished jobs, under plan_mutex_
  std::atomic<std::int64_t> decisions_{0}, request_parses_{0};

  struct LiveRun {
    std::int64_t job_id = 0;
    double steps_done = 0;
    double steps_planned = 0;
    std::chrono::steady_clock::time_point started;
    double steps_at_start = 0;          // a resumed run's steps before this process
    std::string checkpoint_time;        // UTC of its last checkpoint ("" while it has none)
    bool checkpoint_resumed = false;    // it is the one this process resumed the run from
    std::int64_t checkpoint_step = -1;  // drive step of it
    double frequency = 0;
    std::int64_t spool_checkpoint_stamp = 0;  // a Slurm run's checkpoint file last stored
    std::int64_t spool_frames_stored = -1;    // and the drive step of its last frame stored
  };
  // The run's stored checkpoint if it continues the run (with the UTC it was stored); else
  // none, and a refused one is dropped (logged).
  struct ResumePoint {
    DriveCheckpoint checkpoint;
    std::string created;
  };
  std::optional<ResumePoint> usable_checkpoint(const RunRecord& run);
  // Into a Slurm run's spool: the pool's checkpoint of it, its samples and frames up to it.
  void hand_over_checkpoint(const RunRecord& run, const DriveCheckpoint& c,
                            const spool::RunSpool& sp);
  // The other way: a Slurm run's newer spool checkpoint, with the samples and frames up to
  // it, into the database, as the pool stores its own.
  void store_spooled_checkpoint(std::int64_t run_id, const spool::RunSpool& sp);
  mutable std::mutex live_mutex_;
  std::unordered_map<std::int64_t, LiveRun> live_;  // running engines, by run id
  // Scenes being simulated now, by hash, with the runs of the same scene waiting for them:
  // a second identical run waits and then takes the stored result instead of simulating.
  std::unordered_map<std::string, std::vector<RunTask>> in_flight_;
  std::atomic<std::int64_t> steps_total_{0};
  std::atomic<double> measured_rate_{0};  // steps/s of one engine, last finished run

  // Runs whose store failed for want of storage, back to the pool once it works again.
  void resume_parked(const RunTask& task);
  StorageWatch storage_watch_;
  SlurmRunStore slurm_runs_;  // read at start: runs a Slurm-backed process left there
  // Last: its threads use everything above.
  std::unique_ptr<RunExecutor> executor_;
};

}  // namespace granlab::daemon
