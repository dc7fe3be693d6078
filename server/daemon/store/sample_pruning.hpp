// Retention: the samples of runs that ended long enough ago go, everything else of them stays
// (results, cycle means, cost, events, frames). Samples are most of a database's bytes (85 per
// sample against 8 kB for the rest of a run; docs/deploy.md), and an ended run's numbers no longer
// need them. The work is cut into short write transactions, so the daemon keeps serving and storing
// meanwhile, and the freed pages are given back to the file system (incremental vacuum).
#pragma once

#include <cstdint>

#include "store/database.hpp"

namespace granlab::daemon {

struct PruneOptions {
  std::int64_t finished_before_ms = 0;  // runs that ended before this instant (epoch ms)
  std::int64_t rows_per_step = 20000;   // samples deleted per write transaction
  int pages_per_step = 512;             // pages vacuumed per write transaction
};

struct PruneReport {
  std::int64_t runs = 0, samples = 0;
  std::int64_t bytes_before = 0, bytes_after = 0;  // page_count x page_size
  double seconds = 0;
  double longest_step_seconds = 0;  // the longest the writer was held at once
  int steps = 0;
};

PruneReport prune_samples(Database& db, const PruneOptions& options);

}  // namespace granlab::daemon
