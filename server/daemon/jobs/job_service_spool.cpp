// JobService as the spool protocol's host (executor/spool_run_host.hpp, which the Slurm
// executor uses): what goes into a run's spool before it is submitted, what is taken from it
// while it runs (its checkpoints) and when it has ended. The run's scene, its
// settled layer or chain start and the result are the local pool's, so the stored run is the
// same bit for bit whichever executor ran it (tests/integration/slurm_executor_test.py).
#include <charconv>

#include <spdlog/spdlog.h>

#include "engine/drive_checkpoint.hpp"
#include "engine/engine_version.hpp"
#include "engine/resolved_scene.hpp"
#include "jobs/job_service.hpp"
#include "jobs/run_outcome.hpp"
#include "snapshot/snapshot_codec.hpp"

namespace granlab::daemon {

bool JobService::prepare_run(const RunTask& task, const spool::RunSpool& sp) {
  const auto run = jobs_.run(task.run_id);
  if (!run || run->state != RunState::queued) return false;  // cancelled while it waited
  if (reuse_stored(*run)) return false;
  std::int64_t kept_samples = 0;  // the stored ones a handed-over checkpoint follows
  try {
    spool::write_file_atomic(sp.scene(), run->scene);
    spool::write_file_atomic(sp.resolution(), run->resolution);
    // A run the local pool checkpointed (this database ran it before granlabd was switched
    // to Slurm) continues from there, not from its first step.
    if (const auto point = usable_checkpoint(*run)) {
      hand_over_checkpoint(*run, point->checkpoint, sp);
      kept_samples = point->checkpoint.samples;
    }
    if (run->chained) {
      if (const auto start = chain_start_of(*run))
        spool::write_file_atomic(sp.initial_state(), spool::grains_json(*start).dump());
    } else {
      const ResolvedScene scene = resolved_from_texts(run->scene, run->resolution);
      if (scene.scene.gravity.g > 0.0) {
        const SettledLayerLookup found = settled_layers_.find(scene.settle_key, kEngineVersion);
        if (found.layer)
          spool::write_file_atomic(sp.settled_layer(),
                                   spool::settled_layer_json(*found.layer).dump());
      }
    }
  } catch (const std::exception& e) {
    RunOutcome failed;
    failed.state = RunState::failed;
    failed.error = e.what();
    if (jobs_.start_run(run->id)) jobs_.finish_run(run->id, failed);
    after_run(run->job_id);
    return false;
  }
  // Its stored samples and checkpoint stay: the database keeps the run's progress until the
  // spool's next checkpoint replaces it.
  if (!jobs_.start_run(run->id, kept_samples)) return false;  // cancelled meanwhile
  std::lock_guard lock(live_mutex_);
  LiveRun& l = live_[run->id];
  l = LiveRun{};
  l.job_id = run->job_id;
  l.steps_planned = run->planned_steps;
  l.started = std::chrono::steady_clock::now();
  l.frequency = run->frequency;
  return true;
}

void JobService::hand_over_checkpoint(const RunRecord& run, const DriveCheckpoint& c,
                                      const spool::RunSpool& sp) {
  // The worker resumes from checkpoint.bin and keeps the samples file's first c.samples
  // records; at the end, ingesting replaces the run's series and frames with the spool's, so
  // the stored ones up to the checkpoint go there too.
  {
    spool::SpoolSampleWriter out(sp.samples(), 0);
    for (std::int64_t first = 0; first < c.samples; first += 4096)
      for (const Sample& s :
           series_.samples(run.id, first, std::min<std::int64_t>(4096, c.samples - first)))
        out.on_sample(s);
    out.flush();
    if (out.count() != c.samples)
      throw std::runtime_error("its checkpoint follows " + std::to_string(c.samples) +
                               " samples, " + std::to_string(out.count()) + " are stored");
  }
  spool::fs::create_directories(sp.frames());
  for (const FrameInfo& i : frames_.list(run.id)) {
    if (i.step > c.sim.step) continue;  // the resumed run takes it again
    if (const auto f = frames_.get(run.id, i.k))
      spool::write_file_atomic(sp.frames() / ("frame-" + std::to_string(f->step) + ".bin"),
                               snapshot::encode_frame(*f));
  }
  spool::write_file_atomic(sp.checkpoint(), encode_checkpoint(c));
  spdlog::info(
      "job={} run={}: continues through its spool from the local checkpoint at drive step {} "
      "({} samples)",
      run.job_id, run.id, c.sim.step, c.samples);
}

void JobService::store_spooled_checkpoint(std::int64_t run_id, const spool::RunSpool& sp) {
  std::error_code ec;
  const std::int64_t stamp =
      spool::fs::last_write_time(sp.checkpoint(), ec).time_since_epoch().count();
  if (ec) return;  // none yet
  std::int64_t frames_stored = -1;
  {
    std::lock_guard lock(live_mutex_);
    const auto it = live_.find(run_id);
    if (it == live_.end() || it->second.spool_checkpoint_stamp == stamp) return;
    frames_stored = it->second.spool_frames_stored;
  }
  const auto bytes = spool::read_file_if_present(sp.checkpoint());
  if (!bytes) return;
  const DriveCheckpoint c = decode_checkpoint(*bytes);
  // The stored samples are a prefix of the spool's (both are the run's, from its step 0),
  // unless the spool began again (a refused checkpoint): then they go.
  std::int64_t have = series_.count(run_id);
  if (have > c.samples) {
    series_.erase(run_id);
    frames_.erase(run_id);
    frames_stored = -1;
    have = 0;
  }
  std::int64_t first = have;
  bool last = false;
  do {
    const std::int64_t n = std::min<std::int64_t>(4096, c.samples - first);
    const auto batch = n > 0 ? spool::read_samples(sp.samples(), first, n) : std::vector<Sample>{};
    last = first + n >= c.samples;
    // The checkpoint in the transaction of the samples up to it, as StoreSampleSink stores it.
    // Not for a run cancelled meanwhile: its checkpoint went with the cancel.
    series_.append(run_id, first, batch, [&](Connection& conn) {
      if (last && jobs_.run_is_running(conn, run_id)) CheckpointStore::write(conn, run_id, c);
    });
    first += n;
  } while (!last);
  // New frames up to the checkpoint, told by their names (frame-STEP.bin): each read once.
  std::int64_t last_frame = frames_stored;
  for (const auto& e : spool::fs::directory_iterator(sp.frames(), ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".bin" || name.rfind("frame-", 0) != 0) continue;
    std::int64_t step = -1;
    const char* digits = name.data() + 6;
    std::from_chars(digits, name.data() + name.size() - 4, step);
    if (step <= frames_stored || step > c.sim.step) continue;
    frames_.put(run_id, snapshot::decode_frame(spool::read_file(e.path())));
    last_frame = std::max(last_frame, step);
  }
  std::lock_guard lock(live_mutex_);
  const auto it = live_.find(run_id);
  if (it == live_.end()) return;
  it->second.spool_checkpoint_stamp = stamp;
  it->second.spool_frames_stored = last_frame;
  it->second.checkpoint_step = c.sim.step;
  it->second.checkpoint_time = utc_now();
  it->second.checkpoint_resumed = false;
}

void JobService::run_progress(std::int64_t run_id, const spool::RunSpool& sp) {
  try {
    store_spooled_layer(sp);
    const auto text = spool::read_file_if_present(sp.progress());
    if (!text) return;
    const double done = nlohmann::json::parse(*text).at("steps_done").get<double>();
    std::optional<RunRecord> run;
    {
      std::lock_guard lock(live_mutex_);
      const auto it = live_.find(run_id);
      if (it != live_.end())
        it->second.steps_done = done;
      else
        run = jobs_.run(run_id);
    }
    if (run) {  // re-attached after a restart: live again, for the job's progress and ETA
      std::lock_guard lock(live_mutex_);
      LiveRun& l = live_[run_id];
      l.job_id = run->job_id;
      l.steps_planned = run->planned_steps;
      l.started = std::chrono::steady_clock::now();
      l.steps_at_start = l.steps_done = done;
      l.frequency = run->frequency;
    }
  } catch (const std::exception& e) {
    // Progress is advisory; the layer is stored again from the result if it was not now.
    spdlog::debug("run={}: spool not read yet: {}", run_id, e.what());
  }
  try {
    store_spooled_checkpoint(run_id, sp);
  } catch (const std::exception& e) {
    // Looked at again at the next poll; the spool keeps it meanwhile.
    spdlog::warn("run={}: its spool checkpoint not stored yet: {}", run_id, e.what());
  }
}

void JobService::store_spooled_layer(const spool::RunSpool& sp) {
  const auto layer = spool::read_file_if_present(sp.layer_out());
  if (!layer) return;
  const SettledLayer l = spool::settled_layer_from_json(nlohmann::json::parse(*layer));
  if (!settled_layers_.find(l.key, kEngineVersion).layer) settled_layers_.put(l, kEngineVersion);
}

bool JobService::run_still_running(std::int64_t run_id) {
  const auto run = jobs_.run(run_id);
  return run && run->state == RunState::running;
}

void JobService::run_forgotten(std::int64_t run_id, const spool::RunSpool& sp) {
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(run_id);
  }
  std::error_code ec;
  if (!sp.dir.empty()) spool::fs::remove_all(sp.dir, ec);
}

void JobService::run_ended(const RunTask& task, const spool::RunSpool& sp,
                           const std::string& failure) {
  RunOutcome out;
  try {
    const auto text = sp.dir.empty() ? std::nullopt : spool::read_file_if_present(sp.result());
    if (!text) throw std::runtime_error(failure);
    spool::SpoolResult r = spool::spool_result_from_json(nlohmann::json::parse(*text));
    const auto run = jobs_.run(task.run_id);
    if (r.end.status != RunStatus::failed) {
      // Whatever an interrupted ingest of this run stored goes first: ingesting is repeatable.
      series_.erase(task.run_id);
      // The samples in batches, one transaction each, as a local run stores them.
      for (std::int64_t first = 0; first < r.samples; first += 4096) {
        const auto batch = spool::read_samples(sp.samples(), first,
                                               std::min<std::int64_t>(4096, r.samples - first));
        series_.append(task.run_id, first, batch);
      }
      store_spooled_layer(sp);
      frames_.erase(task.run_id);
      std::error_code ec;
      for (const auto& e : spool::fs::directory_iterator(sp.frames(), ec))
        if (e.path().extension() == ".bin") {
          try {
            frames_.put(task.run_id, snapshot::decode_frame(spool::read_file(e.path())));
          } catch (const std::runtime_error& bad) {
            throw std::runtime_error(e.path().string() + ": " + bad.what());
          }
        }
    }
    steps_total_ += r.end.steps;
    if (r.end.wall_seconds > 0) measured_rate_ = double(r.end.steps) / r.end.wall_seconds;
    out = outcome_of(std::move(r.end), run && run->chained);
  } catch (const std::exception& e) {
    out = RunOutcome{};
    out.state = RunState::failed;
    out.error = e.what();
  }
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(task.run_id);
  }
  if (!jobs_.finish_run(task.run_id, out, /*only_if_running=*/true)) {
    spdlog::info("job={} run={}: its Slurm job ended after it was cancelled", task.job_id,
                 task.run_id);
    return;
  }
  spdlog::info("job={} run={} {} on Slurm{}{} ({} steps, {:.1f} s)", task.job_id, task.run_id,
               to_string(out.state), out.error.empty() ? "" : ": ", out.error, out.steps,
               out.wall_seconds);
  std::error_code ec;
  if (out.state == RunState::succeeded) spool::fs::remove_all(sp.dir, ec);  // failed: kept
  after_run(task.job_id);
}

}  // namespace granlab::daemon
