#include "jobs/job_service.hpp"

#include <spdlog/spdlog.h>

#include "engine/engine_json.hpp"
#include "engine/engine_run.hpp"
#include "engine/engine_version.hpp"
#include "engine/feasible_scene.hpp"
#include "engine/settle_key.hpp"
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

JobService::JobService(JobStore& jobs, SeriesStore& series, int workers, JobLimits limits)
    : jobs_(jobs),
      series_(series),
      settled_layers_(jobs.database()),
      checkpoints_(jobs.database()),
      limits_(limits),
      storage_watch_(jobs.database(), [this](const RunTask& t) { resume_parked(t); }),
      pool_(workers, [this](const RunTask& t, const std::atomic<bool>& c) { execute(t, c); }) {}

JobService::~JobService() {
  shutdown();
}

void JobService::start() {
  const int requeued = jobs_.requeue_interrupted();
  if (requeued) spdlog::info("requeued {} runs a previous granlabd left running", requeued);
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

JobRecord JobService::submit(const nlohmann::json& body) {
  const JobRequest req = parse_job_request(body, limits_);
  // Fields only: the force balance and the decisions need no dt, and each planned point's
  // feasibility (which may calibrate dt by simulated collisions) is checked by plan_run.
  Scene scene = parse_scene_fields(req.scene);
  std::vector<NewRun> runs;
  switch (req.kind) {
    case JobKind::run:
      runs.push_back(plan_run(req, req.scene["drive"]["amplitude"], req.scene["drive"]["frequency"],
                              RunPurpose::point, limits_));
      break;
    case JobKind::sweep:
      for (double a : req.amplitudes) {
        std::string chain = "chain";
        for (double f : req.frequencies) {
          NewRun n = plan_run(req, a, f, RunPurpose::point, limits_);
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
      for (double f : initial_frequencies(f0))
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
    job = jobs_.create_job(req.kind, to_json(req), runs);
    parsed_.emplace(job.id, ParsedJob{req, std::move(scene)});
  }
  spdlog::info("job={} accepted: {} with {} runs", job.id, to_string(job.kind), runs.size());
  queue_runs(startable(jobs_.runs(job.id)));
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
  for (const auto& r : runs) pool_.push({r.id, r.job_id});
}

JobService::CancelOutcome JobService::cancel(std::int64_t job_id) {
  std::lock_guard plan(plan_mutex_);
  CancelOutcome out;
  if (!jobs_.job(job_id)) return out;
  out.cancelled_now = jobs_.cancel_job(job_id, "cancelled by request");
  if (out.cancelled_now) {
    parsed_.erase(job_id);
    pool_.cancel_job(job_id);
    spdlog::info("job={} cancelled", job_id);
  }
  out.job = jobs_.job(job_id);
  return out;
}

void JobService::shutdown() {
  if (pool_.stopping()) return;
  spdlog::info("stopping workers: running engines stop at their next check");
  storage_watch_.stop();  // parked runs stay running in the store: the next start requeues them
  pool_.stop();
}

void JobService::resume_parked(const RunTask& task) {
  if (jobs_.requeue_run(task.run_id, "the database can be written again"))
    pool_.push(task);
  else
    after_run(task.job_id);  // it had ended before the store failed: decide again
}

void JobService::execute(const RunTask& task, const std::atomic<bool>& cancel) {
  try {
    run_task(task, cancel);
  } catch (const std::exception& e) {
    if (const auto problem = jobs_.database().storage_problem()) {
      // Disk full, read-only file system: what it stored up to its last checkpoint stays,
      // and it goes on from there once writes succeed again.
      spdlog::error("job={} run={} waits for storage: {}", task.job_id, task.run_id, e.what());
      storage_watch_.park(task);
      return;
    }
    // Another store error. Record the run as failed if it still can, so the job ends with the
    // reason instead of waiting; else the next start requeues it.
    spdlog::error("job={} run={}: storage error: {}", task.job_id, task.run_id, e.what());
    try {
      RunOutcome failed;
      failed.state = RunState::failed;
      failed.error = std::string("storage error: ") + e.what();
      jobs_.finish_run(task.run_id, failed);
      after_run(task.job_id);
    } catch (const std::exception& again) {
      spdlog::error("job={} run={} left for the next start to requeue: {}", task.job_id,
                    task.run_id, again.what());
    }
  }
}

std::optional<JobService::ResumePoint> JobService::usable_checkpoint(const RunRecord& run) {
  const auto stored = checkpoints_.find(run.id);
  if (!stored) return std::nullopt;
  try {
    DriveCheckpoint c = decode_checkpoint(stored->bytes);
    if (c.samples != stored->samples)
      throw CheckpointRefused("its row says " + std::to_string(stored->samples) +
                              " samples, its state " + std::to_string(c.samples));
    // Stored in one transaction with its samples: fewer means the series was changed since.
    const std::int64_t have = series_.count(run.id);
    if (have < c.samples)
      throw CheckpointRefused("it follows " + std::to_string(c.samples) + " samples, " +
                              std::to_string(have) + " are stored");
    return ResumePoint{std::move(c), stored->created};
  } catch (const CheckpointRefused& e) {
    spdlog::warn(
        "job={} run={}: its checkpoint of {} is refused ({}); the run starts again from "
        "its first step",
        run.job_id, run.id, stored->created, e.what());
    checkpoints_.drop(run.id);
    return std::nullopt;
  }
}

std::optional<std::vector<GrainInit>> JobService::chain_start_of(const RunRecord& run) {
  const auto before = jobs_.chain_predecessor(run);
  if (!before) return std::nullopt;  // the first of its chain: from the settled layer
  if (before->state != RunState::succeeded)
    throw std::runtime_error("its predecessor in the chain, run " + std::to_string(before->id) +
                             ", ended " + std::string(to_string(before->state)) +
                             ": no state to start from");
  auto state = jobs_.final_state(*before);
  if (!state)
    throw std::runtime_error("its predecessor in the chain, run " + std::to_string(before->id) +
                             ", stored no end state");
  return state;
}

bool JobService::reuse_stored(const RunRecord& run) {
  const auto cached = jobs_.cached_run(run.scene_hash, run.engine_version);
  if (!cached) return false;
  if (jobs_.reuse_run(run.id, *cached)) {
    spdlog::info("job={} run={} served from the stored result of run {}", run.job_id, run.id,
                 cached->id);
    after_run(run.job_id);
  }
  return true;
}

void JobService::run_task(const RunTask& task, const std::atomic<bool>& cancel) {
  const auto run = jobs_.run(task.run_id);
  if (!run || run->state != RunState::queued) return;  // cancelled while it waited
  if (reuse_stored(*run)) return;
  {
    std::lock_guard lock(live_mutex_);
    const auto it = in_flight_.find(run->scene_hash);
    if (it != in_flight_.end()) {
      it->second.push_back(task);
      return;  // requeued when the identical run ends
    }
    in_flight_[run->scene_hash];
  }
  // Whatever happens to this run, the runs that waited for it go back to the queue: they
  // take its result, or simulate themselves when it produced none.
  struct ReleaseWaiters {
    JobService& s;
    const std::string& hash;
    ~ReleaseWaiters() {
      std::vector<RunTask> waiting;
      {
        std::lock_guard lock(s.live_mutex_);
        waiting = std::move(s.in_flight_[hash]);
        s.in_flight_.erase(hash);
      }
      for (const auto& t : waiting) s.pool_.push(t);
    }
  } release{*this, run->scene_hash};
  // An identical run may have ended between the first look and the claim above.
  if (reuse_stored(*run)) return;
  // Live before it starts and until its end is stored: an ended job's body is kept only when
  // no engine of it is live, so it never misses a stopping run's steps.
  struct LiveEntry {
    JobService& s;
    std::int64_t id;
    ~LiveEntry() {
      std::lock_guard lock(s.live_mutex_);
      s.live_.erase(id);
    }
  } live{*this, run->id};
  const std::optional<ResumePoint> point = usable_checkpoint(*run);
  std::optional<DriveCheckpoint> resume;
  if (point) resume = point->checkpoint;
  // Steps done before this process: not this process's work (steps_total_, the ETA's rate).
  const std::int64_t resumed_steps = resume ? resume->settle_steps + resume->sim.step : 0;
  {
    std::lock_guard lock(live_mutex_);
    LiveRun& l = live_[run->id];
    l = LiveRun{};
    l.job_id = run->job_id;
    l.steps_done = l.steps_at_start = double(resumed_steps);
    l.steps_planned = run->planned_steps;
    l.started = std::chrono::steady_clock::now();
    l.frequency = run->frequency;
    if (point) {
      l.checkpoint_step = point->checkpoint.sim.step;
      l.checkpoint_time = point->created;
      l.checkpoint_resumed = true;
    }
  }
  if (!jobs_.start_run(run->id, resume ? resume->samples : 0)) return;  // cancelled meanwhile
  if (resume)
    spdlog::info(
        "job={} run={} resumed from its checkpoint at drive step {} of {} ({} samples "
        "kept)",
        run->job_id, run->id, resume->sim.step, resume->total_drive_steps, resume->samples);
  else
    spdlog::info("job={} run={} started: A0 = {} m, f = {} Hz, {:.3g} steps planned", run->job_id,
                 run->id, run->amplitude, run->frequency, run->planned_steps);
  RunOutcome out;
  std::int64_t counted = resumed_steps;
  try {
    const Scene scene = parse_scene_text(run->scene);
    StoreSampleSink sink(series_, run->id, 4096, resume ? resume->samples : 0);
    RunControl control;
    control.cancel = &cancel;
    const auto started = std::chrono::steady_clock::now();
    control.on_progress = [&](const Progress& p) {
      steps_total_ += std::max<std::int64_t>(0, p.steps_done - counted);
      counted = std::max(counted, p.steps_done);
      {
        std::lock_guard lock(live_mutex_);
        live_[run->id].steps_done = double(p.steps_done);
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
          limits_.max_run_wall_seconds)
        throw RunWallLimit(limits_.max_run_wall_seconds);
    };
    const double every = checkpoint_seconds_.load();
    auto last_checkpoint = std::chrono::steady_clock::now();
    if (every > 0) {
      // A daemon that stops takes one last checkpoint of each running run.
      control.checkpoint_due = [&](std::int64_t) {
        return pool_.stopping() ||
               std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint)
                       .count() >= every;
      };
      control.on_checkpoint = [&](const DriveCheckpoint& c) {
        sink.flush([&](Connection& conn) {
          jobs_.database().fault_point("checkpoint:samples_stored");
          CheckpointStore::write(conn, run->id, c);
        });
        last_checkpoint = std::chrono::steady_clock::now();
        std::lock_guard lock(live_mutex_);
        LiveRun& l = live_[run->id];
        l.checkpoint_time = utc_now();
        l.checkpoint_step = c.sim.step;
        l.checkpoint_resumed = false;
      };
    }
    // A chained run after the first starts from its predecessor's end state (a resumed one
    // from its checkpoint, which has it).
    std::optional<std::vector<GrainInit>> chain_start;
    if (run->chained && !resume) chain_start = chain_start_of(*run);
    if (run->chained)
      control.on_finished = [&](const GrainState& g) { out.final_state = grains_of(g); };
    // The layer settles once per settle key: from the store, or settled here and stored. A
    // resumed run settled before its checkpoint.
    SettleOnce::Turn turn = scene.gravity.g > 0.0 && !resume && !chain_start
                                ? settle_once_.take_turn(settle_key(scene), cancel)
                                : SettleOnce::Turn{};
    if (resume) {
      control.resume_from = std::move(resume);
    } else if (chain_start) {
      control.initial_state = std::move(chain_start);
      control.settle_initial_state = false;  // the drive goes on from where the last one ended
    } else {
      if (turn.layer) control.settled_layer = std::move(turn.layer);
      control.on_layer_settled = [&](const SettledLayer& l) {
        settle_once_.publish(l, turn.claim);
      };
    }
    const RunResult res = run_scene(scene, sink, control);
    if (res.settle_reused)
      spdlog::info(
          "job={} run={} started from the stored settled layer {} ({} steps not settled again)",
          run->job_id, run->id, res.settle_key, res.reused_settle_steps);
    else if (control.settled_layer)
      spdlog::info(
          "job={} run={} settled itself: the stored layer {} was faster than its settle watchdog "
          "allows",
          run->job_id, run->id, res.settle_key);
    sink.flush();
    out.steps = res.settle_steps + res.drive_steps;
    steps_total_ += std::max<std::int64_t>(0, out.steps - counted);
    out.cpu_seconds = res.cpu_seconds;
    out.wall_seconds = res.wall_seconds;
    out.summary = to_json(res);
    out.cycles = res.cycles;
    out.e_kin = res.e_kin;
    out.t_gran = res.t_gran;
    if (res.wall_seconds > 0) measured_rate_ = double(out.steps) / res.wall_seconds;
    switch (res.status) {
      case RunStatus::completed:
        out.state = RunState::succeeded;
        break;
      case RunStatus::cancelled:
        out.state = RunState::cancelled;
        break;
      case RunStatus::watchdog:
        out.state = RunState::failed;
        out.error = "stopped by the watchdog: " + res.watchdog->message;
        break;
    }
  } catch (const SQLite::Exception&) {
    throw;  // the store's, not the engine's: execute() decides (a full disk parks the run)
  } catch (const RunWallLimit& e) {
    out.state = RunState::failed;
    out.error = e.what();
  } catch (const std::exception& e) {
    out.state = RunState::failed;
    out.error = std::string("engine error: ") + e.what();
  }
  if (out.state == RunState::cancelled && pool_.stopping()) {
    jobs_.requeue_run(run->id, "granlabd stopped while it ran");
    spdlog::info("job={} run={} interrupted by shutdown; requeued", run->job_id, run->id);
    return;
  }
  jobs_.finish_run(run->id, out);
  spdlog::info("job={} run={} {}{}{} ({} steps, {:.1f} s)", run->job_id, run->id,
               to_string(out.state), out.error.empty() ? "" : ": ", out.error, out.steps,
               out.wall_seconds);
  after_run(run->job_id);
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
  JobRequest req = parse_job_request(nlohmann::json::parse(job.request), JobLimits::none());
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
      const FcSearchStep step = next_fc_search_step(req, runs, std::max(2, pool_.workers()));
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
    const double lanes = std::max(1, std::min(open, pool_.workers()));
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
  c.workers = pool_.workers();
  c.busy_workers = pool_.busy();
  c.queued_runs = pool_.queued();
  c.busy_seconds = pool_.busy_seconds();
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
