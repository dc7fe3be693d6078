#include "engine/engine_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <numbers>

#include "engine/convergence_watch.hpp"
#include "engine/engine_version.hpp"
#include "engine/initial_state_check.hpp"
#include "engine/measurement.hpp"
#include "engine/settle_key.hpp"
#include "engine/simulation.hpp"
#include "engine/solid_watch.hpp"

namespace granlab {

namespace {

constexpr std::int64_t kCheckEvery = kRunCheckInterval;

struct Cancelled {};

// This thread's CPU time: the daemon runs several engines in one process, and std::clock()
// would charge each run with all of them.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// A run started from a given state (a chain's) has no settle key; its checkpoints still name
// the scene they serve, marked so that a resume reports the run as it started.
const std::string kFromStateKeyPrefix = "state:";

std::string checkpoint_key(const std::string& run_key, const Scene& scene, const RunParameters& p) {
  return run_key.empty() ? kFromStateKeyPrefix + settle_key(scene, p) : run_key;
}

// x as Simulation::restart() wraps it into [0, L).
double wrapped(double x, double length) {
  x = std::fmod(x, length);
  return x < 0.0 ? x + length : x;
}

// A reused layer is wrapped twice (Simulation's constructor, then start_drive), a settled one
// once. Wrapping is idempotent except where it rounds a tiny negative x up to L itself: such a
// layer would not drive bit for bit as its own run does, so it is not offered for reuse.
bool wraps_once(const GrainState& s, double length) {
  for (double x : s.x) {
    const double w = wrapped(x, length);
    if (wrapped(w, length) != w) return false;
  }
  return true;
}

// The run's bookkeeping a checkpoint carries, field by field: fn(result's, checkpoint's), so
// taking a checkpoint and resuming from one copy the same list in opposite directions.
template <class Result, class Checkpoint, class Fn>
void progress_fields(Result& r, Checkpoint& c, Fn fn) {
  fn(r.settle_steps, c.settle_steps);
  fn(r.settle_reused, c.settle_reused);
  fn(r.reused_settle_steps, c.reused_settle_steps);
  fn(r.reused_settle_cpu_seconds, c.reused_settle_cpu_seconds);
  fn(r.settle_phase, c.settle_phase);
  fn(r.transient_phase, c.transient_phase);
  fn(r.measured_phase, c.measured_phase);
}

enum class Phase { none, settle, transient, measured };

class PhaseRunner {
 public:
  PhaseRunner(Simulation& sim, const RunControl& ctl, RunResult& r, double cpu0,
              std::chrono::steady_clock::time_point wall0)
      : sim_(sim), ctl_(ctl), r_(r), cpu0_(cpu0), wall0_(wall0) {}

  void poll(const char* phase, std::int64_t done_before) {
    if (ctl_.cancel && ctl_.cancel->load(std::memory_order_relaxed)) throw Cancelled{};
    if (ctl_.on_progress) {
      const RunParameters& p = r_.params;
      Progress pr;
      pr.phase = phase;
      pr.steps_done = done_before + sim_.step();
      const double settle = std::string_view(phase) == "settle" ? double(p.settle_max_steps)
                                                                : double(r_.settle_steps);
      pr.steps_planned = settle + double(ctl_.drive_steps ? *ctl_.drive_steps : p.drive_steps);
      ctl_.on_progress(pr);
    }
  }

  // Under gravity until the mean kinetic energy per grain falls below the tolerance.
  void settle() {
    const Scene& sc = sim_.scene();
    const RunParameters& p = r_.params;
    BodyForceModel body;
    body.gy = -sc.gravity.g;
    sim_.set_body_force(body);
    sim_.reset_clock();
    begin_phase(Phase::settle);
    sim_.restart();
    Watchdog wd(sim_, false, "settle");
    const double tolerance =
        sc.settle.kinetic_tolerance * p.mass_mean * sc.gravity.g * sc.grains.diameter;
    // A layer that is still falling gains more than the tolerance within 0.1 ms; checking
    // every millisecond therefore never mistakes the start of a fall for rest.
    const std::int64_t every = std::max<std::int64_t>(1000, std::llround(1e-3 / p.dt));
    for (;;) {
      std::int64_t left = every;
      while (left > 0) {
        const std::int64_t chunk = std::min(left, kCheckEvery);
        sim_.advance(chunk);
        left -= chunk;
        wd.check(sim_);
        poll("settle", 0);
      }
      const double ke = measure(sim_.state(), sim_.contacts()).e_kin;  // per grain
      if (ke < tolerance) break;
      if (sim_.step() >= p.settle_max_steps)
        wd.trip(sim_, -1, "kinetic_energy", ke, tolerance,
                "the layer did not settle within settle.max_time = " +
                    std::to_string(sc.settle.max_time) +
                    " s (kinetic energy per grain still above settle.kinetic_tolerance)");
    }
    r_.settle_steps = sim_.step();
    settle_peak_speed_ = wd.peak_speed();
    settle_start_speed_ = wd.start_speed();
    close_phase();
  }

  // After a cancel or a watchdog: the steps the interrupted phase did count too.
  void record_interrupted() {
    if (in_drive_)
      r_.drive_steps = sim_.step();
    else
      r_.settle_steps = sim_.step();
    close_phase();
  }

  // The layer settle() left, to the caller's store (unless it could not drive bit for bit).
  void offer_layer(const std::string& key) {
    if (!ctl_.on_layer_settled || !wraps_once(sim_.state(), sim_.scene().channel.length)) return;
    SettledLayer layer;
    layer.key = key;
    layer.grains = grains_of(sim_.state());
    layer.springs = sim_.contact_history();
    layer.settle_steps = r_.settle_steps;
    layer.settle_cpu_seconds = r_.settle_phase.cpu_seconds;
    layer.peak_speed = settle_peak_speed_;
    layer.start_speed = settle_start_speed_;
    ctl_.on_layer_settled(layer);
  }

  void report_settled() {
    if (ctl_.on_settled) ctl_.on_settled(sim_.state());
  }

  void drive(SampleSink& sink) {
    const Scene& sc = sim_.scene();
    const RunParameters& p = r_.params;
    const DriveCheckpoint* from = ctl_.resume_from ? &*ctl_.resume_from : nullptr;
    const bool driven = sc.drive.kind != DriveKind::none;
    if (from) {
      sim_.set_body_force(drive_body_force(sc));
      sim_.resume(from->sim);
    } else {
      start_drive(sim_);
    }
    in_drive_ = true;
    begin_phase(from && from->measured ? Phase::measured : Phase::transient);
    Watchdog wd =
        from ? Watchdog(driven, "drive", from->watchdog) : Watchdog(sim_, driven, "drive");

    const std::int64_t total = ctl_.drive_steps ? *ctl_.drive_steps : p.drive_steps;
    const std::int64_t k = p.sample_interval;
    CycleAverager averager = from ? CycleAverager(from->averages) : CycleAverager();
    SolidWatch solid(sc, !ctl_.drive_steps,
                     sc.settle.kinetic_tolerance * p.mass_mean * sc.gravity.g * sc.grains.diameter);
    ConvergenceWatch converged(sc, !ctl_.drive_steps);
    if (from) {
      solid.restore(from->solid);
      converged.restore(from->convergence_cycle_seen);
    }
    std::int64_t samples = from ? from->samples : 0;
    auto emit = [&] {
      const int cycle = int(std::floor(sim_.time() * sc.drive.frequency));
      if (phase_ == Phase::transient && cycle >= sc.run.transient_cycles)
        begin_phase(Phase::measured);
      Sample s = measure(sim_.state(), sim_.contacts());
      s.step = sim_.step();
      s.time = sim_.time();
      s.cycle = cycle;
      sink.on_sample(s);
      // Frames of the run's own cycles only: not of the cycle its last sample may begin.
      int frame_cycle = -1;
      if (ctl_.on_snapshot && sc.output.snapshots &&
          snapshot_due(*sc.output.snapshots, s.step, k, p.dt, sc.drive.frequency, &frame_cycle) &&
          (ctl_.drive_steps || frame_cycle < sc.run.transient_cycles + sc.run.measured_cycles))
        ctl_.on_snapshot(take_snapshot(sim_, *sc.output.snapshots, p.dt, frame_cycle));
      averager.on_sample(s);
      solid.on_sample(s, sim_.state());
      converged.on_sample(s, averager);
      ++samples;
    };
    const auto t0 = std::chrono::steady_clock::now();
    const double drive_wall_before = from ? from->drive_wall_seconds : 0.0;
    auto since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    if (!from) emit();  // a resumed run emitted its step's sample before the checkpoint
    std::int64_t last_check = from ? from->last_check : 0;
    auto checkpoint = [&] {
      DriveCheckpoint c;
      c.engine_version = kEngineVersion;
      c.settle_key = checkpoint_key(r_.settle_key, sim_.scene(), r_.params);
      c.total_drive_steps = total;
      c.sim = sim_.checkpoint();
      c.samples = samples;
      c.last_check = last_check;
      c.measured = phase_ == Phase::measured;
      c.watchdog = wd.state();
      c.averages = averager.state();
      c.solid = solid.state();
      c.convergence_cycle_seen = converged.last_cycle_seen();
      progress_fields(r_, c, [](const auto& src, auto& dst) { dst = src; });
      PhaseCost& open = c.measured ? c.measured_phase : c.transient_phase;
      open.steps += sim_.step() - phase_step0_;
      open.cpu_seconds += cpu_now() - phase_cpu0_;
      c.cpu_seconds = r_.cpu_seconds + cpu_now() - cpu0_;
      c.wall_seconds = r_.wall_seconds + since(wall0_);
      c.drive_wall_seconds = drive_wall_before + since(t0);
      c.neighbor_builds = r_.neighbor_builds + sim_.neighbors().builds();
      c.two_step_sweeps = r_.two_step_sweeps + sim_.two_step_sweeps();
      return c;
    };
    while (sim_.step() < total && !solid.stopped() && !converged.stopped()) {
      const std::int64_t next_sample = (sim_.step() / k + 1) * k;
      const std::int64_t target = std::min({total, next_sample, last_check + kCheckEvery});
      sim_.advance(target - sim_.step());
      if (sim_.step() % k == 0) emit();
      if (sim_.step() - last_check >= kCheckEvery || sim_.step() == total) {
        last_check = sim_.step();
        wd.check(sim_);
        // Before the cancel check: a daemon that stops asks for one last checkpoint.
        if (ctl_.on_checkpoint && ctl_.checkpoint_due && sim_.step() < total && !solid.stopped() &&
            !converged.stopped() && ctl_.checkpoint_due(sim_.step()))
          ctl_.on_checkpoint(checkpoint());
        poll("drive", r_.settle_steps);
      }
    }
    r_.drive_wall_seconds = drive_wall_before + since(t0);
    r_.drive_steps = sim_.step();
    close_phase();
    r_.cycles = averager.cycles();
    // Only cycles that ran to their end count.
    // (total + 1/2) steps: a cycle that ends within half a step of the last one is complete.
    const int complete = int(std::floor((double(total) + 0.5) * p.dt * sc.drive.frequency));
    const int first = std::min(sc.run.transient_cycles, complete);
    int count =
        ctl_.drive_steps ? complete - first : std::min(sc.run.measured_cycles, complete - first);
    if (converged.stopped()) {
      r_.converged_stop = converged.evidence();
      r_.converged_stop->planned_drive_steps = total;
      count = r_.converged_stop->measured_cycles;
    }
    r_.e_kin = averager.e_kin(first, count);
    r_.t_gran = averager.t_gran(first, count);
    if (solid.stopped()) {
      // E_kin ~ T_gran ~ 0: the quiet period's own means. A period like it cannot average
      // more than its largest sample, which is therefore the error bar.
      SolidStop st = solid.evidence();
      st.planned_drive_steps = total;
      r_.e_kin = Estimate{st.e_kin_mean, st.e_kin_max, 1};
      r_.t_gran = Estimate{st.t_gran_mean, st.t_gran_max, 1};
      r_.solid_stop = st;
    }
    if (ctl_.on_finished) ctl_.on_finished(in_lab_frame(sim_.state(), sc, sim_.time()));
  }

  // X(t) = A0 sin(w t), V(t) = A0 w cos(w t) added to the container-frame state.
  static GrainState in_lab_frame(GrainState s, const Scene& sc, double t) {
    if (sc.drive.kind == DriveKind::none) return s;
    const double omega = 2.0 * std::numbers::pi * sc.drive.frequency;
    const double shift = sc.drive.amplitude * std::sin(omega * t);
    const double speed = sc.drive.amplitude * omega * std::cos(omega * t);
    const bool horizontal = sc.drive.kind == DriveKind::horizontal;
    for (double& q : horizontal ? s.x : s.y) q += shift;
    for (double& v : horizontal ? s.vx : s.vy) v += speed;
    return s;
  }

 private:
  PhaseCost& cost_of(Phase p) {
    return p == Phase::settle      ? r_.settle_phase
           : p == Phase::transient ? r_.transient_phase
                                   : r_.measured_phase;
  }
  void begin_phase(Phase p) {
    close_phase();
    phase_ = p;
    phase_cpu0_ = cpu_now();
    phase_step0_ = sim_.step();
  }
  void close_phase() {
    if (phase_ == Phase::none) return;
    PhaseCost& c = cost_of(phase_);
    c.steps += sim_.step() - phase_step0_;
    c.cpu_seconds += cpu_now() - phase_cpu0_;
    phase_ = Phase::none;
  }

  Simulation& sim_;
  const RunControl& ctl_;
  RunResult& r_;  // its costs and counters hold a resumed run's totals before the resume
  double cpu0_;
  std::chrono::steady_clock::time_point wall0_;
  bool in_drive_ = false;
  Phase phase_ = Phase::none;
  double phase_cpu0_ = 0;
  std::int64_t phase_step0_ = 0;
  double settle_peak_speed_ = 0, settle_start_speed_ = 0;
};

}  // namespace

BodyForceModel drive_body_force(const Scene& sc) {
  BodyForceModel body;
  body.gy = -sc.gravity.g;
  if (sc.drive.kind != DriveKind::none) {
    const double omega = 2.0 * std::numbers::pi * sc.drive.frequency;
    body.omega = omega;
    const double a = sc.drive.amplitude * omega * omega;  // -X''(t) = A0 w^2 sin(w t)
    (sc.drive.kind == DriveKind::horizontal ? body.drive_x : body.drive_y) = a;
  }
  return body;
}

void start_drive(Simulation& sim) {
  const Scene& sc = sim.scene();
  const BodyForceModel body = drive_body_force(sc);
  if (sc.drive.kind != DriveKind::none) {
    // X(t) = A0 sin(w t): the container starts at full speed, the grains at rest in the lab.
    const double kick = sc.drive.amplitude * body.omega;
    auto& v = sc.drive.kind == DriveKind::horizontal ? sim.state().vx : sim.state().vy;
    for (double& vi : v) vi -= kick;
  }
  sim.set_body_force(body);
  sim.reset_clock();
  sim.restart();
}

std::vector<GrainInit> settled_layer(const Scene& scene) {
  std::vector<GrainInit> settled;
  RunControl ctl;
  ctl.drive_steps = 1;
  ctl.on_settled = [&](const GrainState& g) { settled = grains_of(g); };
  NullSampleSink sink;
  const RunResult r = run_scene(scene, sink, ctl);
  if (r.status != RunStatus::completed || settled.empty())
    throw std::runtime_error(std::string("settled_layer: the run ended ") + to_string(r.status) +
                             (r.watchdog ? ": " + r.watchdog->quantity + ": " + r.watchdog->message
                                         : std::string()));
  return settled;
}

namespace {

// A checkpoint continues only the run that took it: the same scene (as far as the grain
// count, the settle key and the drive's length tell), started no other way. Returns whether
// that run started from a given state (a chain's), which has no settle key of its own.
bool check_resumable(const DriveCheckpoint& c, const std::string& scene_key, std::int64_t total) {
  const bool from_state = c.settle_key == kFromStateKeyPrefix + scene_key ||
                          c.settle_key.empty();  // so written by engines before 2026-12-25
  if (c.settle_key != scene_key && !from_state)
    throw CheckpointRefused("checkpoint of settle key " + c.settle_key + ", this scene's is " +
                            scene_key);
  if (c.total_drive_steps != total || c.sim.step < 0 || c.sim.step >= total)
    throw CheckpointRefused("checkpoint at drive step " + std::to_string(c.sim.step) + " of " +
                            std::to_string(c.total_drive_steps) + ", this drive has " +
                            std::to_string(total));
  return from_state;
}

// The run before the checkpoint, as the run that took it counted it.
void restore_progress(RunResult& r, const DriveCheckpoint& c) {
  r.resumed_at_step = c.sim.step;
  progress_fields(r, c, [](auto& to, const auto& from) { to = from; });
  r.cpu_seconds = c.cpu_seconds;
  r.wall_seconds = c.wall_seconds;
  r.neighbor_builds = c.neighbor_builds;
  r.two_step_sweeps = c.two_step_sweeps;
}

}  // namespace

RunResult run_scene(const Scene& scene, SampleSink& sink, const RunControl& ctl) {
  return run_scene(resolve_unchecked(scene), sink, ctl);
}

RunResult run_scene(const ResolvedScene& resolved, SampleSink& sink, const RunControl& ctl) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_now();
  const Scene& scene = resolved.scene;
  RunResult r;
  r.effects = ctl.effects ? *ctl.effects : resolved.effects;
  const DriveCheckpoint* from = ctl.resume_from ? &*ctl.resume_from : nullptr;
  if (from && (ctl.initial_state || ctl.settled_layer))
    throw CheckpointRefused("run_scene: resume_from excludes initial_state and settled_layer");
  if (from && from->sim.state.size() != std::size_t(scene.grains.count))
    throw CheckpointRefused("checkpoint of " + std::to_string(from->sim.state.size()) +
                            " grains for a scene of " + std::to_string(scene.grains.count));
  const SettledLayer* layer = ctl.settled_layer ? &*ctl.settled_layer : nullptr;
  if (layer && ctl.initial_state)
    throw std::invalid_argument("run_scene: initial_state and settled_layer are alternatives");
  if (layer && layer->grains.size() != std::size_t(scene.grains.count))
    throw std::invalid_argument("run_scene: a settled layer of " +
                                std::to_string(layer->grains.size()) + " grains for a scene of " +
                                std::to_string(scene.grains.count));
  if (ctl.initial_state) check_initial_state(scene, *ctl.initial_state);
  // A spring scene's layer without springs (stored before they were kept) would not drive bit
  // for bit: the run settles itself.
  const bool springs = r.effects.tangential == TangentialModel::spring;
  const bool reuse = layer &&
                     layer->peak_speed <= Watchdog::speed_limit(scene, layer->start_speed) &&
                     (!springs || !layer->springs.empty());
  std::vector<GrainInit> packing;
  if (from)
    packing = grains_of(from->sim.state);  // the Simulation takes its state from the checkpoint
  else if (!reuse && !ctl.initial_state)
    packing = initial_packing(scene);
  const std::vector<GrainInit>& grains = reuse               ? layer->grains
                                         : ctl.initial_state ? *ctl.initial_state
                                                             : packing;
  Simulation sim(scene, resolved.params, r.effects, grains, ctl.tuning);
  r.params = sim.parameters();
  const std::string& scene_key = resolved.settle_key;
  if (!ctl.initial_state) r.settle_key = scene_key;
  if (layer && layer->key != r.settle_key)
    throw std::invalid_argument("run_scene: the settled layer's key " + layer->key +
                                " is not this scene's " + r.settle_key);
  if (from) {
    if (check_resumable(*from, scene_key,
                        ctl.drive_steps ? *ctl.drive_steps : r.params.drive_steps))
      r.settle_key.clear();  // as the run that took it reports itself
    restore_progress(r, *from);
  }
  PhaseRunner runner(sim, ctl, r, cpu0, wall0);
  try {
    if (from) {
      // Settled and kicked before the checkpoint.
    } else if (reuse) {
      if (!layer->springs.empty()) sim.set_contact_history(layer->springs);
      r.settle_reused = true;
      r.reused_settle_steps = layer->settle_steps;
      r.reused_settle_cpu_seconds = layer->settle_cpu_seconds;
    } else if (scene.gravity.g > 0.0 && (!ctl.initial_state || ctl.settle_initial_state)) {
      runner.settle();
      if (!ctl.initial_state) runner.offer_layer(r.settle_key);
    }
    if (!from) runner.report_settled();
    runner.drive(sink);
  } catch (const WatchdogTrip& t) {
    r.status = RunStatus::watchdog;
    r.watchdog = t.diagnostic();
    runner.record_interrupted();
  } catch (const Cancelled&) {
    r.status = RunStatus::cancelled;
    runner.record_interrupted();
  }
  // Added to a resumed run's counts before the checkpoint (zero for a run from its start).
  r.neighbor_builds += sim.neighbors().builds();
  r.two_step_sweeps += sim.two_step_sweeps();
  r.simd = sim.simd_path();
  r.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_seconds += cpu_now() - cpu0;
  return r;
}

}  // namespace granlab
