#include "jobs/run_outcome.hpp"

namespace granlab::daemon {

RunOutcome outcome_of(RunEnd end, bool chained) {
  RunOutcome out;
  switch (end.status) {
    case RunStatus::completed:
      out.state = RunState::succeeded;
      break;
    case RunStatus::cancelled:
      out.state = RunState::cancelled;
      break;
    case RunStatus::watchdog:
      out.state = RunState::failed;
      out.error = "stopped by the watchdog: " + end.error;
      break;
    case RunStatus::failed:
      out.state = RunState::failed;
      out.error = std::move(end.error);
      break;
  }
  out.steps = end.steps;
  out.cpu_seconds = end.cpu_seconds;
  out.wall_seconds = end.wall_seconds;
  out.summary = std::move(end.summary);
  out.cycles = std::move(end.cycles);
  out.e_kin = end.e_kin;
  out.t_gran = end.t_gran;
  if (chained) out.final_state = std::move(end.final_state);
  return out;
}

}  // namespace granlab::daemon
