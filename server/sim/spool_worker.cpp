// granlab-sim --spool DIR: one run of granlabd's Slurm executor, on a cluster node. It drives
// the run as the daemon's own workers do (drive_run: from a checkpoint, a chain's start state,
// a stored settled layer, or settling itself) and leaves everything in the spool (run_spool.hpp). A
// job that Slurm stops (time limit, preemption, requeue: SIGTERM) takes a last checkpoint and
// exits without a result, so that the next job of the same spool continues from it.
#include "sim/spool_worker.hpp"

#include <chrono>
#include <cstdio>

#include "engine/drive_checkpoint.hpp"
#include "engine/resolved_scene.hpp"
#include "engine/run_driver.hpp"
#include "snapshot/snapshot_codec.hpp"
#include "spool/run_spool.hpp"

namespace granlab {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// What the daemon left in the spool says how the run starts.
RunStart start_of(const spool::RunSpool& sp) {
  if (const auto bytes = spool::read_file_if_present(sp.checkpoint())) {
    DriveCheckpoint c = decode_checkpoint(*bytes);  // a refused one fails the job: its reason
    std::fprintf(stderr, "granlab-sim: resuming from the checkpoint at drive step %lld\n",
                 static_cast<long long>(c.sim.step));
    return ResumeFromCheckpoint{std::move(c)};
  }
  std::filesystem::remove_all(sp.frames());  // from step 0: an earlier attempt's frames go
  if (const auto start = spool::read_file_if_present(sp.initial_state()))
    return ContinueFromState{spool::grains_from_json(nlohmann::json::parse(*start))};
  SettleFirst settle;
  if (const auto layer = spool::read_file_if_present(sp.settled_layer()))
    settle.stored = spool::settled_layer_from_json(nlohmann::json::parse(*layer));
  settle.on_settled = [out = sp.layer_out()](const SettledLayer& l) {
    spool::write_file_atomic(out, spool::settled_layer_json(l).dump());
  };
  return settle;
}

}  // namespace

int run_spool_worker(const std::filesystem::path& dir, double checkpoint_seconds,
                     const std::atomic<bool>& cancel) {
  const spool::RunSpool sp{dir};
  try {
    // As the daemon resolved it when it planned the run (an older daemon's spool has none).
    const auto resolution = spool::read_file_if_present(sp.resolution());
    const ResolvedScene scene =
        resolved_from_texts(spool::read_file(sp.scene()), resolution ? *resolution : "{}");
    RunStart start = start_of(sp);
    const auto* resume = std::get_if<ResumeFromCheckpoint>(&start);
    const std::int64_t keep = resume ? resume->checkpoint.samples : 0;
    RunControl control;
    control.cancel = &cancel;
    spool::SpoolSampleWriter samples(sp.samples(), keep);
    auto last_checkpoint = Clock::now(), last_progress = Clock::now();
    control.checkpoint_due = [&](std::int64_t) {
      return cancel.load() || seconds_since(last_checkpoint) >= checkpoint_seconds;
    };
    control.on_checkpoint = [&](const DriveCheckpoint& c) {
      samples.flush();  // the samples it counts are on disk before it is
      spool::write_file_atomic(sp.checkpoint(), encode_checkpoint(c));
      last_checkpoint = Clock::now();
    };
    control.on_progress = [&](const Progress& p) {
      if (seconds_since(last_progress) < 2.0) return;
      last_progress = Clock::now();
      spool::write_file_atomic(
          sp.progress(),
          nlohmann::json{{"steps_done", p.steps_done}, {"steps_planned", p.steps_planned}}.dump());
    };
    // Frames by drive step: a job resumed from its checkpoint writes the later ones again.
    control.on_snapshot = [&](const SnapshotFrame& f) {
      std::filesystem::create_directories(sp.frames());
      spool::write_file_atomic(sp.frames() / ("frame-" + std::to_string(f.step) + ".bin"),
                               snapshot::encode_frame(f));
    };
    RunEnd end = drive_run(scene, std::move(start), samples, std::move(control));
    samples.flush();
    if (end.status == RunStatus::cancelled) {
      std::fprintf(stderr,
                   "granlab-sim: stopped by a signal; the checkpoint stays for the next job\n");
      return 4;
    }
    spool::write_file_atomic(sp.result(),
                             spool::spool_result_json({std::move(end), samples.count()}).dump());
    return 0;
  } catch (const std::exception& e) {
    // No engine result: the daemon records the run as failed with this reason.
    std::fprintf(stderr, "granlab-sim: %s\n", e.what());
    const spool::SpoolResult r{failed_run(std::string("engine error: ") + e.what()), 0};
    try {
      spool::write_file_atomic(sp.result(), spool::spool_result_json(r).dump());
    } catch (const std::exception& again) {
      std::fprintf(stderr, "granlab-sim: no result written: %s\n", again.what());
    }
    return 1;
  }
}

}  // namespace granlab
