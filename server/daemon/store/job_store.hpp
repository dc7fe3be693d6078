// Jobs, runs, events and results in the database. Every state change writes its job_events
// row in the same transaction; a job's result and its final state are one transaction, so a
// reader never sees `succeeded` without the result.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "store/database.hpp"
#include "store/job_changes.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon {

struct JobFilter {
  std::optional<JobState> state;
  std::optional<std::string> owner;
  std::int64_t before_id = 0;  // only jobs with id < this (0: no bound): newest first
  int limit = 50;
};

// What a job's progress is computed from, in one cheap query.
struct RunTotals {
  int runs = 0, ended = 0, cached = 0;
  std::int64_t steps_ended = 0;  // steps of the runs that ended
  double steps_open = 0;         // planned steps of the runs not yet ended
};

class JobStore {
 public:
  explicit JobStore(Database& db) : db_(db) {}

  // A new queued job with its first runs.
  JobRecord create_job(JobKind kind, const nlohmann::json& request, const std::vector<NewRun>& runs,
                       const std::string& owner = "");
  // More runs for a job that is under way; `why` goes into the job's events.
  std::vector<RunRecord> add_runs(std::int64_t job_id, const std::vector<NewRun>& runs,
                                  const std::string& why);

  // Run queued -> running (and its job queued -> running on its first run). Drops the samples
  // a previous, interrupted attempt left from index `keep_samples` on; with 0 (a run from its
  // first step) its checkpoint too. false when the run is no longer queued (cancelled).
  bool start_run(std::int64_t run_id, std::int64_t keep_samples = 0);
  // Inside the caller's transaction: whether the run is running now (not cancelled meanwhile).
  static bool run_is_running(Connection& c, std::int64_t run_id);
  // only_if_running: not over a run that was cancelled meanwhile (returns false then).
  bool finish_run(std::int64_t run_id, const RunOutcome& outcome, bool only_if_running = false);
  // The queued run takes the stored result of `source` (same scene hash and engine
  // version); false when it was no longer queued (cancelled meanwhile).
  bool reuse_run(std::int64_t run_id, const RunRecord& source);
  // Running -> queued: the daemon stopped while the engine ran (its checkpoint stays).
  bool requeue_run(std::int64_t run_id, const std::string& why);  // false: it was not running

  void set_job_state(std::int64_t job_id, JobState state, const std::string& message);
  // An event in the job's present state: something its owner should read (a checkpoint
  // refused, the run started again).
  void note(std::int64_t job_id, const std::string& message);
  // Final state, error, result and event in one transaction. The event says `message`, or
  // the error, or the state.
  void finish_job(std::int64_t job_id, JobState state, const std::string& error,
                  const std::optional<nlohmann::json>& result, const std::string& message = "");
  // Cancels the job and every run not yet finished; returns false if it had already ended.
  bool cancel_job(std::int64_t job_id, const std::string& message);

  // At start: runs and jobs a previous process left running go back to queued.
  // Runs on Slurm (slurm_runs) stay running when keep_slurm_runs, for the executor to follow.
  int requeue_interrupted(bool keep_slurm_runs = false);

  std::optional<JobRecord> job(std::int64_t id);
  std::vector<JobRecord> jobs(const JobFilter& filter);
  std::vector<JobRecord> unfinished_jobs();  // queued or running, oldest first
  std::optional<RunRecord> run(std::int64_t id);
  std::vector<RunRecord> runs(std::int64_t job_id);
  std::optional<RunRecord> cached_run(const std::string& scene_hash, int engine_version);
  // A chained run's predecessor: the job's previous chained run at the same amplitude (none
  // for the first of its chain).
  std::optional<RunRecord> chain_predecessor(const RunRecord& run);
  // The end state a chained run stored (following cached_from to the run that computed it).
  std::optional<std::vector<GrainInit>> final_state(const RunRecord& run);
  RunTotals run_totals(std::int64_t job_id);
  std::vector<JobEvent> events(std::int64_t job_id, std::int64_t after_id = 0);
  std::optional<nlohmann::json> result(std::int64_t job_id);
  std::map<std::string, std::int64_t> count_runs_by_state();
  std::map<std::string, std::int64_t> count_jobs_by_state();

  Database& database() { return db_; }  // for the service's other stores

  // Notified after every commit that wrote a job's events (long polls wait on it).
  JobChanges& changes() { return changes_; }

 private:
  Database& db_;
  JobChanges changes_;
};

}  // namespace granlab::daemon
