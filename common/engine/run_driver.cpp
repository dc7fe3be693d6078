#include "engine/run_driver.hpp"

#include <stdexcept>
#include <type_traits>

#include "engine/engine_json.hpp"
#include "engine/initial_packing.hpp"

namespace granlab {

RunEnd drive_run(const ResolvedScene& scene, RunStart start, SampleSink& sink, RunControl hooks) {
  if (hooks.resume_from || hooks.initial_state || hooks.settled_layer || hooks.on_layer_settled)
    throw std::invalid_argument("drive_run: the run's start is its RunStart, not its hooks'");
  std::visit(
      [&](auto&& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, SettleFirst>) {
          hooks.settled_layer = std::move(s.stored);
          hooks.on_layer_settled = std::move(s.on_settled);
        } else if constexpr (std::is_same_v<S, ContinueFromState>) {
          hooks.initial_state = std::move(s.grains);
          hooks.settle_initial_state = false;  // the drive goes on from where the last one ended
        } else {
          hooks.resume_from = std::move(s.checkpoint);
        }
      },
      std::move(start));
  std::vector<GrainInit> final_state;
  hooks.on_finished = [&final_state, theirs = std::move(hooks.on_finished)](const GrainState& g) {
    final_state = grains_of(g);
    if (theirs) theirs(g);
  };
  const RunResult result = run_scene(scene, sink, hooks);  // before final_state is moved
  return run_end_of(result, std::move(final_state));
}

RunEnd run_end_of(const RunResult& r, std::vector<GrainInit> final_state) {
  RunEnd e;
  e.status = r.status;
  if (r.watchdog) e.error = r.watchdog->message;
  e.steps = r.settle_steps + r.drive_steps;
  e.cpu_seconds = r.cpu_seconds;
  e.wall_seconds = r.wall_seconds;
  e.summary = to_json(r);
  e.cycles = r.cycles;
  e.e_kin = r.e_kin;
  e.t_gran = r.t_gran;
  e.final_state = std::move(final_state);
  e.settle_key = r.settle_key;
  e.settle_reused = r.settle_reused;
  return e;
}

RunEnd failed_run(std::string error) {
  RunEnd e;
  e.status = RunStatus::failed;
  e.error = std::move(error);
  return e;
}

}  // namespace granlab
