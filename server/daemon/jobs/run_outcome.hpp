// A run's end (engine/run_driver.hpp) as the store records it, for every executor: the pool's
// workers and the spool's ingest read the same RunStatus and write the same states and errors.
#pragma once

#include "engine/run_driver.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon {

// completed -> succeeded; cancelled -> cancelled; stopped by the watchdog or failed -> failed,
// with the reason. A chained run keeps its end state (the next run of its chain starts there).
RunOutcome outcome_of(RunEnd end, bool chained);

}  // namespace granlab::daemon
