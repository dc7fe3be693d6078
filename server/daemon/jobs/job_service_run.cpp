// What a worker does with one run (JobService's other half, job_service.cpp: jobs, plans and
// decisions): serve it from the store or simulate it, from its checkpoint, its chain
// predecessor's end state or a settled layer; store samples and checkpoints as it goes; and
// when the store fails for want of storage, let it wait (storage_watch.hpp) instead of failing.
#include <spdlog/spdlog.h>

#include "engine/resolved_scene.hpp"
#include "engine/run_driver.hpp"
#include "jobs/job_service.hpp"
#include "jobs/run_outcome.hpp"
#include "scene/scene_json.hpp"

namespace granlab::daemon {

void JobService::resume_parked(const RunTask& task) {
  if (jobs_.requeue_run(task.run_id, "the database can be written again"))
    executor_->push(task);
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
    jobs_.note(run.job_id, "run " + std::to_string(run.id) + ": its checkpoint of " +
                               stored->created + " is refused (" + e.what() +
                               "); it starts again from its first step");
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
      for (const auto& t : waiting) s.executor_->push(t);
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
  std::optional<std::string> refused;  // why the engine would not continue the checkpoint
  try {
    const ResolvedScene resolved = resolved_from_texts(run->scene, run->resolution);
    const Scene& scene = resolved.scene;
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
        return executor_->stopping() ||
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
    control.on_snapshot = [&](const SnapshotFrame& f) { frames_.put(run->id, f); };
    // A resumed run from its checkpoint (which has whatever it started from); a chained run
    // after the first from its predecessor's end state; else from the settled layer, which
    // settles once per settle key: from the store, or settled here and stored.
    std::optional<std::vector<GrainInit>> chain_start;
    if (run->chained && !resume) chain_start = chain_start_of(*run);
    SettleOnce::Turn turn = scene.gravity.g > 0.0 && !resume && !chain_start
                                ? settle_once_.take_turn(resolved.settle_key, cancel)
                                : SettleOnce::Turn{};
    const bool stored_layer = turn.layer.has_value();
    RunStart start = resume ? RunStart(ResumeFromCheckpoint{std::move(*resume)})
                     : chain_start
                         ? RunStart(ContinueFromState{std::move(*chain_start)})
                         : RunStart(SettleFirst{std::move(turn.layer), [&](const SettledLayer& l) {
                                                  settle_once_.publish(l, turn.claim);
                                                }});
    RunEnd end = drive_run(resolved, std::move(start), sink, std::move(control));
    if (end.settle_reused)
      spdlog::info("job={} run={} started from the stored settled layer {}", run->job_id, run->id,
                   end.settle_key);
    else if (stored_layer)
      spdlog::info(
          "job={} run={} settled itself: the stored layer {} was faster than its settle watchdog "
          "allows",
          run->job_id, run->id, end.settle_key);
    sink.flush();
    steps_total_ += std::max<std::int64_t>(0, end.steps - counted);
    if (end.wall_seconds > 0) measured_rate_ = double(end.steps) / end.wall_seconds;
    out = outcome_of(std::move(end), run->chained);
  } catch (const SQLite::Exception&) {
    throw;  // the store's, not the engine's: execute() decides (a full disk parks the run)
  } catch (const CheckpointRefused& e) {
    if (point) refused = e.what();
    out.state = RunState::failed;
    out.error = std::string("engine error: ") + e.what();
  } catch (const RunWallLimit& e) {
    out.state = RunState::failed;
    out.error = e.what();
  } catch (const std::exception& e) {
    out.state = RunState::failed;
    out.error = std::string("engine error: ") + e.what();
  }
  if (refused) {
    // Not this scene's, as the engine checks it: like a checkpoint refused as it is read, it
    // goes and the run starts again from its first step (not failed: no work of it is lost).
    spdlog::warn(
        "job={} run={}: its checkpoint of {} is refused by the engine ({}); the run "
        "starts again from its first step",
        run->job_id, run->id, point->created, *refused);
    checkpoints_.drop(run->id);
    if (jobs_.requeue_run(run->id, "its checkpoint was refused (" + *refused +
                                       "); it starts again from its first step"))
      executor_->push(task);
    return;
  }
  if (out.state == RunState::cancelled && executor_->stopping()) {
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

}  // namespace granlab::daemon
