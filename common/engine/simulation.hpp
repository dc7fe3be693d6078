// One system of grains advancing in time with the kernel compiled for its effect set. The
// engine's run driver (engine_run.hpp) uses it for the scene's phases; tests use it directly
// to set up collisions, gases and single grains.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/effect_set.hpp"
#include "engine/force_kernel.hpp"
#include "engine/initial_packing.hpp"
#include "engine/integrator.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

// Uniform acceleration on every grain: constant part + drive part * sin(w t), t = step * dt.
struct BodyForceModel {
  double gx = 0, gy = 0;
  double drive_x = 0, drive_y = 0;  // A0 w^2 along the drive's axis (the inertial -X'')
  double omega = 0;
};

// Knobs that change the speed, never the results (tests/determinism_test.cpp checks this).
struct EngineTuning {
  double skin_fraction = 0.1;  // neighbour-list skin, in units of the largest radius
  // Grains per force-and-integrate range: its state (~100 B a grain) stays in L1. Like the
  // skin, a pure speed knob: any value gives the same bits.
  std::size_t grain_range = 256;
  // From this many grains the integrators use their long-layer passes (integrator.hpp): also
  // only speed, the same bits.
  std::size_t long_layer_grains = kCleanStoreGrains;
  // Long Verlet layers advance two steps per pass over the grains where the neighbour list
  // allows it (simulation_sweep.cpp): the state is read from L3 once per two steps. Also only
  // speed, the same bits.
  bool two_step_sweeps = true;
  // The force loop tests only the candidates that can touch soon (near_candidates.hpp), and
  // Verlet moves runs of grains without contacts without reading their forces. Only speed.
  bool near_candidates = true;
  bool free_flights = true;
  // The linear law's contacts eight at a time on AVX-512 (wide_linear_contacts.hpp). Only
  // speed, the same bits.
  bool wide_contacts = true;
  // Which compiled copy of the kernels runs (simd_path.hpp); unset: default_simd_path(). Only
  // speed, the same bits.
  std::optional<SimdPath> simd = std::nullopt;
};

// Everything a run needs to continue bit for bit: the grains (with the forces of the last
// step), the integrator's history, the step counter, the contact count and the tangential
// springs (empty without them). Taken between advance() calls; positions stay as they are
// (unwrapped), since wrapping changes their bits.
struct SimulationCheckpoint {
  std::int64_t step = 0;
  GrainState state;
  std::vector<double> history;
  std::int64_t contacts = 0;
  ContactHistory springs;
};

class Simulation {
 public:
  // Positions are wrapped into [0, L) every this many steps (bounded |x| keeps precision).
  static constexpr std::int64_t kWrapInterval = 8192;

  // `effects` is normally effects_for(scene); tests may ask for more (e.g. friction with mu = 0).
  Simulation(const Scene& scene, const EffectSet& effects, const std::vector<GrainInit>& grains,
             const EngineTuning& tuning = {});
  // With the scene's parameters derived already (resolved_scene.hpp): no dt calibration here.
  Simulation(const Scene& scene, const RunParameters& params, const EffectSet& effects,
             const std::vector<GrainInit>& grains, const EngineTuning& tuning = {});

  const Scene& scene() const { return scene_; }
  const RunParameters& parameters() const { return params_; }
  const EffectSet& effects() const { return effects_; }
  const ForceParams& force_parameters() const { return force_params_; }
  GrainState& state() { return state_; }
  const GrainState& state() const { return state_; }
  const NeighborList& neighbors() const { return neighbors_; }

  void set_body_force(const BodyForceModel& body) { body_ = body; }
  const BodyForceModel& body_force() const { return body_; }

  // After changing positions or velocities from outside: rebuild the list, recompute the
  // forces, restart the integrator's history.
  void restart();
  void advance(std::int64_t steps);

  SimulationCheckpoint checkpoint() const;
  // Continues from a checkpoint of a simulation of the same scene, effects and grains. The body
  // force is not part of it: set it as for the original run.
  void resume(const SimulationCheckpoint& c);

  std::int64_t step() const { return step_; }
  double time() const { return double(step_) * params_.dt; }  // never an accumulated sum
  void reset_clock();  // step 0 from here on; the springs' clock moves with it

  // The tangential springs of the contacts now touching (none without a spring law), and
  // replacing them all, e.g. by those of a settled layer's last step, as evaluated at this
  // step. The forces are evaluated with them at the next restart() (start_drive does one):
  // until then fx, fy and torque are the last evaluation's. A restart() in between would
  // stamp the contacts missing from h with this step, so that one would not start them anew.
  bool has_contact_history() const { return forces_->has_contact_history(); }
  ContactHistory contact_history() const { return forces_->contact_history(step_); }
  void set_contact_history(const ContactHistory& h);

  std::int64_t contacts() const { return tally_.contacts; }
  // How many pairs of steps were advanced by one two-step sweep (for tests and benchmarks).
  std::int64_t two_step_sweeps() const { return sweeps_; }
  // How the force kernel's near candidates were used, and how often the list was rebuilt.
  NearCounts near_counts() const { return forces_->near_counts(); }
  std::int64_t wide_calls() const { return forces_->wide_calls(); }
  SimdPath simd_path() const { return simd_; }
  std::int64_t list_builds() const { return neighbors_.builds(); }
  // Largest overlap beyond the watchdog's limit since the last call (negative: none).
  double take_overlap_excess();

 private:
  BodyAcceleration body_at(std::int64_t step) const;
  void wrap_positions();
  void add_travel(double move) {
    last_move_ = move;
    neighbors_.add_travel(move);
  }
  void one_step(bool last);
  // simulation_sweep.cpp
  bool sweep_holds();
  void check_list_for_sweeps();
  void sweep_two_steps();

  Scene scene_;
  RunParameters params_;
  EffectSet effects_;
  std::size_t grain_range_;
  ForceParams force_params_;
  GrainState state_;
  NeighborList neighbors_;
  SimdPath simd_ = SimdPath::scalar;
  std::unique_ptr<ForceKernel> forces_;
  std::unique_ptr<Integrator> integrator_;
  BodyForceModel body_;
  ContactTally tally_;
  std::int64_t step_ = 0;
  // The two-step sweep: on at all (Verlet, long layer, tuning, four ranges or more); whether
  // the current list allows it, and its most candidates of one grain; constants of the bound
  // on one step's travel; the last step's travel bound, and sweep_holds()'s bound on the next.
  bool sweeps_on_ = false, near_on_ = true;
  std::int64_t checked_build_ = -1;
  bool list_sweepable_ = false;
  std::uint32_t max_candidates_ = 0;
  std::vector<std::uint32_t> candidate_count_;
  double mass_min_ = 0, radius_max_ = 0;
  double last_move_ = 0, sweep_move_ = 0;
  std::int64_t sweeps_ = 0;
};

}  // namespace granlab
