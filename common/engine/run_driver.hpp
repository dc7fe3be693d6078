// The one way a run is driven, by the daemon's pool workers and by granlab-sim --spool on a
// Slurm node: a resolved scene (resolved_scene.hpp) and how the run starts go in, its end comes
// out in the form both store. Each executor only finds its start where it keeps them (the
// database, or the spool's files) and keeps what comes out.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/engine_run.hpp"

namespace granlab {

// From the scene's packing, settled first: by a layer stored for its settle key when there is
// one (the run then settles only if the layer was too fast for its watchdog), else here, and
// on_settled then gets the layer for the store.
struct SettleFirst {
  std::optional<SettledLayer> stored;
  std::function<void(const SettledLayer&)> on_settled;
};
// A chain's next run: from its predecessor's end state (lab frame), not settled again.
struct ContinueFromState {
  std::vector<GrainInit> grains;
};
// An interrupted run, from its last checkpoint (refused: CheckpointRefused).
struct ResumeFromCheckpoint {
  DriveCheckpoint checkpoint;
};
using RunStart = std::variant<SettleFirst, ContinueFromState, ResumeFromCheckpoint>;

// What a run leaves for its store, written once for every executor.
struct RunEnd {
  RunStatus status = RunStatus::completed;
  std::string error;       // the watchdog's message, or why it failed
  std::int64_t steps = 0;  // settling and drive
  double cpu_seconds = 0, wall_seconds = 0;
  nlohmann::json summary;  // to_json(RunResult); null when it failed
  std::vector<CycleMean> cycles;
  Estimate e_kin, t_gran;
  std::vector<GrainInit> final_state;  // the grains when the drive ended, in the lab frame
  // For the executor's log: the settled layer's key, and whether the run started from it.
  std::string settle_key;
  bool settle_reused = false;
};

// Runs `scene` from `start` with the caller's hooks (cancel, progress, checkpoints, snapshots,
// on_finished); the start fields of `hooks` must be empty (std::invalid_argument). Exceptions
// of the engine and of the hooks pass through: the caller names them (failed_run).
RunEnd drive_run(const ResolvedScene& scene, RunStart start, SampleSink& sink, RunControl hooks);

RunEnd run_end_of(const RunResult& result, std::vector<GrainInit> final_state);
RunEnd failed_run(std::string error);  // status failed, no engine result

}  // namespace granlab
