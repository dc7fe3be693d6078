// granlab-sim's Slurm worker mode (spool_worker.cpp).
#pragma once

#include <atomic>
#include <filesystem>

namespace granlab {

// Runs the run spooled in `dir` (spool/run_spool.hpp), checkpointing into it every
// `checkpoint_seconds` and when `cancel` turns true. Returns 0 with a result written, 4 when
// stopped by `cancel` (a checkpoint, no result), 1 when it could not run (a failed result).
int run_spool_worker(const std::filesystem::path& dir, double checkpoint_seconds,
                     const std::atomic<bool>& cancel);

}  // namespace granlab
