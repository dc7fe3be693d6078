// Everything a driven run needs to continue bit for bit after its process died: the grains and
// integrator (SimulationCheckpoint), the step of the last watchdog check, the watchers' memory
// (cycle sums, the solid watch's quarters, the convergence watch's last cycle, the watchdog's
// limits) and the run's bookkeeping so far (phases, costs, settling). Taken by run_scene at a
// check between two samples, when RunControl::checkpoint_due says so; a run resumed from it
// (RunControl::resume_from) emits exactly the samples after the `samples` the checkpointed run
// had emitted, and ends with the same result (tests/drive_checkpoint_test.cpp).
//
// encode_checkpoint() turns it into bytes for a store: a versioned binary image (doubles as
// their bits, native byte order) ending in a checksum, refused by decode_checkpoint() when it
// is from another engine version or format, truncated or corrupted.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/cycle_averages.hpp"
#include "engine/simulation.hpp"
#include "engine/solid_watch.hpp"
#include "engine/watchdog.hpp"

namespace granlab {

// Thread CPU and steps of one phase of a run.
struct PhaseCost {
  std::int64_t steps = 0;
  double cpu_seconds = 0;
};

struct DriveCheckpoint {
  int engine_version = 0;              // kEngineVersion of the engine that took it
  std::string settle_key;              // of the run's scene: a checkpoint serves that scene only
  std::int64_t total_drive_steps = 0;  // the drive's planned length when it was taken
  SimulationCheckpoint sim;
  std::int64_t samples = 0;     // samples emitted up to and including this step
  std::int64_t last_check = 0;  // drive step of the last watchdog check (this one)
  bool measured = false;        // in the measured cycles (else still in the transient)
  Watchdog::State watchdog;
  CycleAverager::State averages;
  SolidWatch::State solid;
  int convergence_cycle_seen = -1;
  // The run so far, as RunResult will report it.
  std::int64_t settle_steps = 0;
  bool settle_reused = false;
  std::int64_t reused_settle_steps = 0;
  double reused_settle_cpu_seconds = 0;
  PhaseCost settle_phase, transient_phase, measured_phase;
  double cpu_seconds = 0, wall_seconds = 0, drive_wall_seconds = 0;
  std::int64_t neighbor_builds = 0, two_step_sweeps = 0;
};

// Why a stored checkpoint cannot be used; the run then starts from its first step.
class CheckpointRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string encode_checkpoint(const DriveCheckpoint& c);
// Throws CheckpointRefused: another engine version (the message names both), another format,
// fewer or more bytes than it says, or a checksum that does not match.
DriveCheckpoint decode_checkpoint(std::string_view bytes);

}  // namespace granlab
