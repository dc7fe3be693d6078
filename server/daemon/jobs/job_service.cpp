#include "jobs/job_service.hpp"

#include <spdlog/spdlog.h>

#include "jobs/fc_search_plan.hpp"
#include "jobs/job_analysis.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_json.hpp"
#include "scene/sha256.hpp"

namespace granlab::daemon {

namespace {

std::string describe_run(const RunRecord& r) {
  return "run " + std::to_string(r.id) + " (A0 = " + nlohmann::json(r.amplitude).dump() +
         " m, f = " + nlohmann::json(r.frequency).dump() + " Hz)";
}

}  // namespace

JobService::JobService(JobStore& jobs, SeriesStore& series, const ExecutorFactory& executor,
                       JobLimits limits)
    : jobs_(jobs),
      series_(series),
      settled_layers_(jobs.database()),
      checkpoints_(jobs.database()),
      frames_(jobs.database()),
      limits_(limits),
      storage_watch_(jobs.database(), [this](const RunTask& t) { resume_parked(t); }),
      slurm_runs_(jobs.database()) {
  SpoolRunHost& spool = *this;  // a private base: this class alone hands itself out
  executor_ = executor(
      ExecutorHosts{[this](const RunTask& t, const std::atomic<bool>& c) { execute(t, c); }, spool,
                    jobs.database()});
}

JobService::~JobService() {
  shutdown();
}

void JobService::start() {
  const bool outlive = executor_->runs_outlive_the_daemon();
  if (!outlive)
    for (const SlurmRunRow& r : slurm_runs_.all())
      spdlog::warn(
          "job={} run={} was on Slurm as {} (job {}); this granlabd runs it itself: scancel "
          "--name={} if it is still there",
          r.job_id, r.run_id, slurm_runs_.job_name(r), r.slurm_job_id, slurm_runs_.job_name(r));
  const int requeued = jobs_.requeue_interrupted(outlive);
  if (requeued) spdlog::info("requeued {} runs a previous granlabd left running", requeued);
  executor_->start();  // follows the runs a previous granlabd left with it (Slurm's jobs)
  for (const JobRecord& job : jobs_.unfinished_jobs()) {
    const auto runs = jobs_.runs(job.id);
    std::vector<RunRecord> queued;
    for (const auto& r : runs)
      if (r.state == RunState::queued) queued.push_back(r);
    spdlog::info("job={} resumed: {} of {} runs queued", job.id, queued.size(), runs.size());
    queued = startable(runs);
    if (queued.empty())
      after_run(job.id);  // stopped between its last run and the decision on it
    else
      queue_runs(queued);
  }
}

JobRecord JobService::submit(const nlohmann::json& body, const std::string& owner) {
  const JobRequest req = parse_job_request(body, limits_);
  // Fields only: the force balance and the decisions need no dt, and each planned point's
  // feasibility (which may calibrate dt by simulated collisions) is checked by plan_run.
  Scene scene = parse_scene_fields(req.scene);
  std::vector<NewRun> runs;
  switch (req.kind) {
    case JobKind::run:
      runs = req.runs;  // planned as the request was read
      break;
    case JobKind::sweep:
      for (std::size_t a = 0, k = 0; a < req.amplitudes.size(); ++a) {
        std::string chain = "chain";
        for (std::size_t f = 0; f < req.frequencies.size(); ++f, ++k) {
          NewRun n = req.runs.at(k);
          if (req.chain) {
            // Its identity is its scene after every scene of the chain before it: the same
            // chain again is served from the store run by run, and never an unchained run.
            n.chained = true;
            chain = sha256_hex(chain + "|" + n.scene_hash);
            n.scene_hash = chain;
          }
          runs.push_back(std::move(n));
        }
      }
      break;
    case JobKind::fc_search: {
      const double f0 = force_balance_frequency(scene, req.amplitude);
      // At 0.6 f0 a solid run stops after 1.25 periods: only a run of 3 cycles or more
      // stops early enough there to pay for its longer period.
      const RunSpec& run = scene.run;
      const bool stops_early =
          run.stop_when_solid && run.transient_cycles + run.measured_cycles >= 3;
      for (double f : initial_frequencies(f0, stops_early))
        runs.push_back(plan_run(req, req.amplitude, f, RunPurpose::search, limits_));
      break;
    }
  }
  const auto by_state = jobs_.count_runs_by_state();
  const auto q = by_state.find("queued");
  const std::int64_t queued = q == by_state.end() ? 0 : q->second;
  if (queued + std::int64_t(runs.size()) > limits_.max_queued_runs)
    throw QueueFull(queued, std::int64_t(runs.size()), limits_.max_queued_runs);
  JobRecord job;
  {
    // Kept before anyone can cancel or decide on the job, so its entry never outlives it.
    std::lock_guard plan(plan_mutex_);
    job = jobs_.create_job(req.kind, to_json(req), runs, owner);
    parsed_.emplace(job.id, ParsedJob{req, std::move(scene)});
  }
  spdlog::info("job={} accepted: {} with {} runs", job.id, to_string(job.kind), runs.size());
  // Runs already stored are served here, not queued behind busy workers: a job of stored
  // runs ends before its submission is answered, and holds no memory while engines compute.
  // If the store fails meanwhile (disk full), the rest go to the workers, which wait for it.
  const std::vector<RunRecord> first = startable(jobs_.runs(job.id));
  std::vector<RunRecord> to_simulate;
  for (std::size_t k = 0; k < first.size(); ++k) {
    try {
      if (!reuse_stored(first[k])) to_simulate.push_back(first[k]);
    } catch (const std::exception& e) {
      spdlog::warn("job={}: stored results not served at submission ({}); queued", job.id,
                   e.what());
      to_simulate.insert(to_simulate.end(), first.begin() + std::ptrdiff_t(k), first.end());
      break;
    }
  }
  queue_runs(to_simulate);
  try {
    if (const auto now = jobs_.job(job.id)) job = *now;
  } catch (const std::exception&) {
    // The job as created: its runs are queued either way.
  }
  return job;
}

std::vector<RunRecord> JobService::startable(const std::vector<RunRecord>& runs) {
  std::vector<RunRecord> out;
  const bool chained =
      std::any_of(runs.begin(), runs.end(), [](const RunRecord& r) { return r.chained; });
  for (const auto& r : runs) {
    // A chain runs one at a time, in order: nothing while one of it runs.
    if (chained && r.state == RunState::running) return {};
    if (r.state != RunState::queued) continue;
    out.push_back(r);
    if (chained) break;
  }
  return out;
}

void JobService::queue_runs(const std::vector<RunRecord>& runs) {
  for (const auto& r : runs) executor_->push({r.id, r.job_id});
}

JobService::CancelOutcome JobService::cancel(std::int64_t job_id) {
  std::lock_guard plan(plan_mutex_);
  CancelOutcome out;
  if (!jobs_.job(job_id)) return out;
  out.cancelled_now = jobs_.cancel_job(job_id, "cancelled by request");
  if (out.cancelled_now) {
    parsed_.erase(job_id);
    executor_->cancel_job(job_id);
    spdlog::info("job={} cancelled", job_id);
  }
  out.job = jobs_.job(job_id);
  return out;
}

void JobService::shutdown() {
  if (executor_->stopping()) return;
  spdlog::info("stopping workers: running engines stop at their next check");
  storage_watch_.stop();  // parked runs stay running in the store: the next start requeues them
  executor_->stop();
}

void JobService::after_run(std::int64_t job_id) {
  std::lock_guard plan(plan_mutex_);
  try {
    decide(job_id);
  } catch (const std::exception& e) {
    spdlog::error("job={}: cannot record its next step: {}", job_id, e.what());
  }
}

const JobService::ParsedJob& JobService::parsed(const JobRecord& job) {
  if (const auto it = parsed_.find(job.id); it != parsed_.end()) return it->second;
  // The stored request was accepted once; reading it again cannot fail unless the scene
  // rules changed, and then the job fails with that reason.
  ++request_parses_;
  JobRequest req =
      parse_job_request(nlohmann::json::parse(job.request), JobLimits::none(), RequestRuns::stored);
  Scene scene = parse_scene_fields(req.scene);  // as submit() does
  return parsed_.emplace(job.id, ParsedJob{std::move(req), std::move(scene)}).first->second;
}

void JobService::decide(std::int64_t job_id) {
  const auto job = jobs_.job(job_id);
  if (!job || is_terminal(job->state)) {
    parsed_.erase(job_id);
    return;
  }
  const auto runs = jobs_.runs(job_id);
  for (const auto& r : runs)
    if (r.state == RunState::queued || r.state == RunState::running) {
      if (r.chained) queue_runs(startable(runs));  // the chain's next run, if none runs
      return;
    }
  ++decisions_;
  try {
    const ParsedJob& p = parsed(*job);
    const JobRequest& req = p.request;
    if (job->kind == JobKind::fc_search) {
      const FcSearchStep step = next_fc_search_step(req, runs, std::max(2, executor_->workers()));
      if (!step.finished) {
        std::vector<NewRun> more;
        for (double f : step.frequencies)
          more.push_back(plan_run(req, req.amplitude, f, step.purpose, limits_));
        spdlog::info("job={} {}", job_id, step.message);
        queue_runs(jobs_.add_runs(job_id, more, step.message));
        return;
      }
      nlohmann::json result = job_result(job->kind, p.scene, runs);
      result["search"] = {
          {"converged", step.converged},
          {"tolerance", req.tolerance},
          {"message", step.message},
          {"force_balance_estimate", force_balance_frequency(p.scene, req.amplitude)}};
      const auto state = step.converged ? JobState::succeeded : JobState::failed;
      jobs_.finish_job(job_id, state,
                       step.converged ? "" : "f_c search did not converge: " + step.message, result,
                       std::string(to_string(state)) + ": " + step.message);
      spdlog::info("job={} {}: {}", job_id, to_string(state), step.message);
      parsed_.erase(job_id);
      return;
    }
    finish(*job, p, runs);
  } catch (const std::exception& e) {
    jobs_.finish_job(job_id, JobState::failed,
                     std::string("could not plan or analyse: ") + e.what(), std::nullopt);
    spdlog::error("job={} failed: {}", job_id, e.what());
  }
  parsed_.erase(job_id);  // ended (or failed to plan): not needed again
}

void JobService::finish(const JobRecord& job, const ParsedJob& p,
                        const std::vector<RunRecord>& runs) {
  std::string error;
  int failed = 0;
  for (const auto& r : runs)
    if (r.state == RunState::failed) {
      if (!failed++) error = describe_run(r) + " failed: " + r.error;
    }
  if (failed > 1) error += " (and " + std::to_string(failed - 1) + " more)";
  const bool any_succeeded = std::any_of(
      runs.begin(), runs.end(), [](const RunRecord& r) { return r.state == RunState::succeeded; });
  std::optional<nlohmann::json> result;
  if (any_succeeded) result = job_result(job.kind, p.scene, runs);
  const auto state = failed ? JobState::failed : JobState::succeeded;
  jobs_.finish_job(job.id, state, error, result);
  spdlog::info("job={} {}{}{}", job.id, to_string(state), error.empty() ? "" : ": ", error);
}

JobProgress JobService::progress(const JobRecord& job) {
  const RunTotals t = jobs_.run_totals(job.id);
  JobProgress p;
  p.runs_done = t.ended;
  p.runs_planned = t.runs;
  p.runs_cached = t.cached;
  double running_steps = 0, live_rate = 0;
  int live_engines = 0;
  {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(live_mutex_);
    for (const auto& [id, live] : live_) {
      if (live.job_id == job.id) running_steps += live.steps_done;
      const double s = std::chrono::duration<double>(now - live.started).count();
      const double done_here = live.steps_done - live.steps_at_start;
      if (s > 1 && done_here > 0) live_rate += done_here / s, ++live_engines;
    }
  }
  p.steps_done = double(t.steps_ended) + running_steps;
  // A cancelled run still stopping has left the plan but not yet reported its steps.
  p.steps_planned = std::max(double(t.steps_ended) + t.steps_open, p.steps_done);
  // Steps per second of one engine: the last finished run's, or until one has finished, the
  // mean of the running ones.
  double rate = measured_rate_.load();
  if (rate <= 0 && live_engines > 0) rate = live_rate / live_engines;
  if (!is_terminal(job.state) && rate > 0) {
    const int open = t.runs - t.ended;
    const double lanes = std::max(1, std::min(open, executor_->workers()));
    p.eta_seconds = std::max(0.0, p.steps_planned - p.steps_done) / (rate * lanes);
  }
  p.more_runs_possible = job.kind == JobKind::fc_search && !is_terminal(job.state);
  return p;
}

nlohmann::json JobService::job_json(const JobRecord& job) {
  const JobProgress p = progress(job);
  nlohmann::json j = {{"id", job.id},
                      {"kind", to_string(job.kind)},
                      {"state", to_string(job.state)},
                      {"owner", job.owner},
                      {"created", job.created},
                      {"updated", job.updated},
                      {"progress",
                       {{"runs_done", p.runs_done},
                        {"runs_planned", p.runs_planned},
                        {"runs_cached", p.runs_cached},
                        {"steps_done", p.steps_done},
                        {"steps_planned", p.steps_planned},
                        {"eta_seconds", p.eta_seconds ? nlohmann::json(*p.eta_seconds) : nullptr},
                        {"more_runs_possible", p.more_runs_possible}}}};
  if (job.state == JobState::failed) j["error"] = job.error;
  // Its engines now: where each run is, and when its last checkpoint was taken.
  nlohmann::json running = nlohmann::json::array();
  {
    std::lock_guard lock(live_mutex_);
    std::vector<std::int64_t> ids;
    for (const auto& [id, live] : live_)
      if (live.job_id == job.id) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    for (const auto id : ids) {
      const LiveRun& live = live_.at(id);
      nlohmann::json checkpoint = nullptr;
      if (live.checkpoint_step >= 0)
        checkpoint = {{"drive_step", live.checkpoint_step},
                      {"time", live.checkpoint_time},
                      {"resumed_from", live.checkpoint_resumed}};
      running.push_back({{"run", id},
                         {"frequency", live.frequency},
                         {"steps_done", live.steps_done},
                         {"steps_planned", live.steps_planned},
                         {"last_checkpoint", checkpoint}});
    }
  }
  j["running"] = std::move(running);
  return j;
}

nlohmann::json JobService::job_json_full(const JobRecord& job) {
  nlohmann::json j = job_json(job);
  j["request"] = nlohmann::json::parse(job.request);
  return j;
}

std::string JobService::job_text(const JobRecord& job) {
  // The request (a whole scene) is spliced in as stored: parsing and re-serialising it was
  // most of the cost of GET /v1/jobs/{id}.
  std::string text = job_json(job).dump();
  text.pop_back();  // the closing brace
  text += ",\"request\":";
  text += job.request;
  text += '}';
  return text;
}

bool JobService::has_running_engine(std::int64_t job_id) const {
  std::lock_guard lock(live_mutex_);
  for (const auto& [id, live] : live_)
    if (live.job_id == job_id) return true;
  return false;
}

ServiceCounters JobService::counters() const {
  ServiceCounters c;
  c.workers = executor_->workers();
  c.busy_workers = executor_->busy();
  c.queued_runs = executor_->queued();
  c.busy_seconds = executor_->busy_seconds();
  c.steps_total = steps_total_.load();
  c.job_decisions = decisions_.load();
  c.request_parses = request_parses_.load();
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(live_mutex_);
  for (const auto& [id, live] : live_) {
    const double s = std::chrono::duration<double>(now - live.started).count();
    if (s > 0) c.steps_per_second += (live.steps_done - live.steps_at_start) / s;
  }
  return c;
}

}  // namespace granlab::daemon
