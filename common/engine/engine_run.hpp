// A scene from start to finish: build the grains, settle them under gravity, kick the layer
// (the container starts at full speed A0 w), drive it for the scene's cycles while sampling,
// and average the order parameters over the measured cycles.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/convergence_watch.hpp"
#include "engine/cycle_averages.hpp"
#include "engine/drive_checkpoint.hpp"
#include "engine/effect_set.hpp"
#include "engine/initial_packing.hpp"
#include "engine/resolved_scene.hpp"
#include "engine/run_parameters.hpp"
#include "engine/sample.hpp"
#include "engine/settled_layer.hpp"
#include "engine/simd_path.hpp"
#include "engine/simulation.hpp"
#include "engine/snapshot.hpp"
#include "engine/solid_watch.hpp"
#include "engine/watchdog.hpp"
#include "scene/scene.hpp"

namespace granlab {

struct Progress {
  const char* phase = "";     // "settle" or "drive"
  std::int64_t steps_done = 0;  // in all phases
  double steps_planned = 0;     // settling counted at its maximum until it ends
};

// Watchdogs, cancellation and progress every this many steps (~10 ms at full speed): a cancel
// stops the engine at most this many steps after the last progress report before it.
inline constexpr std::int64_t kRunCheckInterval = 16384;

struct RunControl {
  const std::atomic<bool>* cancel = nullptr;  // checked every kRunCheckInterval steps
  std::function<void(const Progress&)> on_progress;
  // Called once with the grains at rest, after settling and before the drive's kick.
  std::function<void(const GrainState&)> on_settled;
  // Called once when the drive ends (completed or stopped early as solid) with the grains in
  // the lab frame: the container's displacement and velocity added back. A drive that ends
  // on a whole cycle (X = 0, V = A0 w) is continued exactly by a run started from it.
  std::function<void(const GrainState&)> on_finished;
  std::optional<std::int64_t> drive_steps;  // run exactly this many driven steps
  std::optional<std::vector<GrainInit>> initial_state;  // instead of the generated packing
  bool settle_initial_state = true;  // settle even a given state (skipped when it is at rest)
  // Start the drive from a layer settled before for this scene's settle_key (settle_key.hpp),
  // without settling: the drive is bit for bit the one after settling. Refused
  // (std::invalid_argument) for another key or grain count, or with initial_state. A layer
  // whose settling saw a speed above this scene's settle watchdog limit is not used: the run
  // settles itself (RunResult::settle_reused false), as the ordinary run would have stopped.
  std::optional<SettledLayer> settled_layer;
  // Called once, before the drive, with the layer this run settled from the scene's own
  // packing (not for an initial_state), for a store of layers to serve later runs of its key.
  std::function<void(const SettledLayer&)> on_layer_settled;
  // Checkpoints (drive_checkpoint.hpp): asked at every watchdog check of the drive with the
  // drive's step; when it answers true, on_checkpoint gets the run's state at that step, the
  // samples up to it already given to the sink.
  std::function<bool(std::int64_t drive_step)> checkpoint_due;
  std::function<void(const DriveCheckpoint&)> on_checkpoint;
  // Continue a run from its checkpoint instead of starting it (no packing, no settling): the
  // sink gets the samples after the checkpoint's `samples`. Refused (CheckpointRefused) for
  // another settle key, grain count or drive length, or with initial_state or settled_layer.
  std::optional<DriveCheckpoint> resume_from;
  // Particle frames, when the scene's output.snapshots asks for them (snapshot.hpp).
  std::function<void(const SnapshotFrame&)> on_snapshot;
  std::optional<EffectSet> effects;  // instead of effects_for(scene)
  EngineTuning tuning;               // speed only
};

// How a run ended, from the engine to the store: run_scene returns the first three; `failed`
// (no engine result: the scene or its start refused, the engine threw) is a RunEnd's
// (run_driver.hpp), through the spool and into the daemon.
enum class RunStatus { completed, cancelled, watchdog, failed };
template <>
struct EnumNames<RunStatus> {
  static constexpr std::array table{std::pair{RunStatus::completed, "completed"},
                                    std::pair{RunStatus::cancelled, "cancelled"},
                                    std::pair{RunStatus::watchdog, "stopped_by_watchdog"},
                                    std::pair{RunStatus::failed, "failed"}};
};

struct RunResult {
  RunStatus status = RunStatus::completed;
  RunParameters params;
  EffectSet effects;
  std::int64_t settle_steps = 0, drive_steps = 0;
  std::int64_t neighbor_builds = 0;
  std::int64_t two_step_sweeps = 0;  // pairs of steps advanced in one pass (simulation_sweep.cpp)
  SimdPath simd = SimdPath::scalar;  // the kernels' compiled copy that ran (simd_path.hpp)
  Estimate e_kin, t_gran;  // over the measured cycles (count 0 when none completed)
  std::vector<CycleMean> cycles;
  double wall_seconds = 0, cpu_seconds = 0;
  double drive_wall_seconds = 0;  // the driven phase alone (steps_per_second)
  std::optional<WatchdogDiagnostic> watchdog;
  std::optional<SolidStop> solid_stop;
  // The settled layer: its key (empty for a run from an initial_state), and whether the run
  // started from a stored one (settle_steps is then 0: the layer's own settling, done by
  // another run, is in reused_settle_steps and reused_settle_cpu_seconds).
  std::string settle_key;
  bool settle_reused = false;
  std::int64_t reused_settle_steps = 0;
  double reused_settle_cpu_seconds = 0;
  // The phases: settling, the transient cycles (the drive's start up to its first sample of
  // the first measured cycle) and the measured cycles. cpu_seconds has the setup too (the
  // packing, dt calibration, the kernel).
  PhaseCost settle_phase, transient_phase, measured_phase;
  std::optional<ConvergedStop> converged_stop;  // run.target_sigma ended the measurement
  // Resumed from a checkpoint taken at this drive step (-1: ran from its start). The costs
  // count the steps before it too, as the run that took the checkpoint measured them.
  std::int64_t resumed_at_step = -1;
};

// Runs a scene resolved when its run was planned (resolved_scene.hpp): its parameters as they
// were derived then, nothing derived or calibrated again.
RunResult run_scene(const ResolvedScene& scene, SampleSink& sink, const RunControl& control = {});
// Resolves the scene first (resolve_unchecked), for tools and tests.
RunResult run_scene(const Scene& scene, SampleSink& sink, const RunControl& control = {});

class Simulation;
// The drive's start as run_scene makes it after settling: gravity and the drive's inertial
// force, the container's kick on the grains (X(t) = A0 sin wt starts at full speed), the clock
// at step 0. For tools that step a Simulation themselves (bench/cycle_phases.cpp).
void start_drive(Simulation& sim);
// The drive's body force alone: gravity and the inertial -m X''(t).
BodyForceModel drive_body_force(const Scene& scene);
// The scene's layer at rest after the engine's own settling phase, as grains to start a
// Simulation from. Throws std::runtime_error if settling does not complete (a watchdog).
std::vector<GrainInit> settled_layer(const Scene& scene);

}  // namespace granlab
