#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granlab {

Simulation::Simulation(const Scene& scene, const EffectSet& effects,
                       const std::vector<GrainInit>& grains, const EngineTuning& tuning)
    : Simulation(scene, derive_run_parameters(scene), effects, grains, tuning) {}

Simulation::Simulation(const Scene& scene, const RunParameters& params, const EffectSet& effects,
                       const std::vector<GrainInit>& grains, const EngineTuning& tuning)
    : scene_(scene),
      params_(params),
      effects_(effects),
      grain_range_(std::max<std::size_t>(1, tuning.grain_range)) {
  force_params_ = force_params_for(scene, params_);

  const std::size_t n = grains.size();
  // A layer of up to two ranges is one: its state fits in L1 or L2 anyway, and a call that
  // covers it packs each grain once (wide_linear_contacts.hpp). The same bits either way.
  if (grain_range_ >= (n + 1) / 2) grain_range_ = std::max<std::size_t>(1, n);  // n <= 2 ranges
  state_.resize(n);
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const GrainInit& g = grains[i];
    const double d = 2.0 * g.radius;
    const double m = scene.grains.density * std::numbers::pi * d * d * d / 6.0;
    state_.x[i] = g.x;
    state_.y[i] = g.y;
    state_.vx[i] = g.vx;
    state_.vy[i] = g.vy;
    state_.w[i] = g.w + 0.0;  // no -0: a free flight keeps w as it is, a spin kick makes it +0
    state_.radius[i] = g.radius;
    state_.mass[i] = m;
    state_.inv_mass[i] = 1.0 / m;
    state_.inv_inertia[i] = 10.0 / (m * d * d);  // I = m d^2 / 10, solid sphere
    r_max = std::max(r_max, g.radius);
  }
  BottomGeometry bottom{scene.bottom.kind, 0.5 * scene.bottom.diameter, params_.bottom_spacing};
  neighbors_.configure(scene.channel.length, r_max, tuning.skin_fraction * r_max, bottom);
  simd_ = tuning.simd.value_or(default_simd_path());
  forces_ = make_force_kernel(effects_, scene, params_, simd_);
  forces_->set_grains(state_);
  forces_->use_wide_contacts(tuning.wide_contacts);
  integrator_ = make_integrator(effects_, params_.dt, n, n >= tuning.long_layer_grains,
                                tuning.free_flights, simd_);
  near_on_ = tuning.near_candidates;
  sweeps_on_ = tuning.two_step_sweeps && effects_.integrator == IntegratorKind::verlet &&
               n >= tuning.long_layer_grains && n >= 4 * grain_range_;
  radius_max_ = r_max;
  mass_min_ = n > 0 ? state_.mass[0] : 0.0;
  for (double m : state_.mass) mass_min_ = std::min(mass_min_, m);
  restart();
}

BodyAcceleration Simulation::body_at(std::int64_t step) const {
  BodyAcceleration a{body_.gx, body_.gy};
  if (body_.omega != 0.0) {
    const double s = std::sin(body_.omega * (double(step) * params_.dt));
    a.ax += body_.drive_x * s;
    a.ay += body_.drive_y * s;
  }
  return a;
}

// A near-candidate subset lives until the next list build, at the latest the next wrap.
static_assert(Simulation::kWrapInterval <= kNearLifetimeSteps);

void Simulation::restart() {
  wrap_positions();
  neighbors_.build(state_);
  for (auto* f : {&state_.fx, &state_.fy, &state_.torque}) std::fill(f->begin(), f->end(), 0.0);
  std::fill(state_.pushed.begin(), state_.pushed.end(), 0);
  if (near_on_) forces_->prepare(state_, neighbors_, 0.0);
  tally_.step = step_;
  forces_->compute(state_, neighbors_, tally_);
  integrator_->prime(state_, body_at(step_));
}

void Simulation::reset_clock() {
  forces_->shift_history_clock(step_, -step_);
  step_ = 0;
}

void Simulation::set_contact_history(const ContactHistory& h) {
  wrap_positions();
  neighbors_.build(state_);
  forces_->restore_contact_history(h, step_, neighbors_);
}

void Simulation::wrap_positions() {
  const double length = scene_.channel.length;
  for (double& x : state_.x) {
    x = std::fmod(x, length);
    if (x < 0.0) x += length;
  }
}

void Simulation::advance(std::int64_t steps) {
  if (steps <= 0) return;
  add_travel(integrator_->predict(state_, body_at(step_)));
  for (std::int64_t k = 0; k < steps;) {
    ++step_;
    // Wrapping at fixed steps, not at rebuilds, keeps the results independent of the list.
    if (step_ % kWrapInterval == 0) {
      wrap_positions();
      neighbors_.build(state_);
    } else if (neighbors_.needs_rebuild()) {
      neighbors_.build(state_);
    }
    // Two steps in one sweep when neither is the call's last (that one ends with full-step
    // velocities) and the second is no wrap step: sweep_holds() settles the list for both.
    const bool sweep =
        sweeps_on_ && k + 2 < steps && (step_ + 1) % kWrapInterval != 0 && sweep_holds();
    if (near_on_) forces_->prepare(state_, neighbors_, sweep ? sweep_move_ : 0.0);
    if (sweep) {
      sweep_two_steps();
      ++step_;
      k += 2;
    } else {
      one_step(k + 1 == steps);
      ++k;
    }
  }
}

void Simulation::one_step(bool last) {
  const BodyAcceleration a_next = body_at(step_);
  // Forces and integration by ranges of grains: a range's forces are final once its own
  // pairs are done (pairs have i < j), so it is integrated while still in cache. A layer of
  // 34,200 grains does not fit in L2; one pass per step instead of two keeps the cost per
  // grain-step flat (docs/PERFORMANCE.md).
  const std::size_t n = state_.size();
  TravelParts moved{};
  tally_.contacts = 0;
  tally_.step = step_;
  for (std::size_t begin = 0; begin < n; begin += grain_range_) {
    const std::size_t end = std::min(n, begin + grain_range_);
    forces_->compute_grains(state_, neighbors_, begin, end, tally_);
    if (last)
      integrator_->correct_grains(state_, a_next, begin, end, moved);
    else
      integrator_->correct_and_predict_grains(state_, a_next, begin, end, moved);
  }
  add_travel(integrator_->travel(moved));
}

SimulationCheckpoint Simulation::checkpoint() const {
  return {step_, state_, integrator_->history(), tally_.contacts, forces_->contact_history(step_)};
}

void Simulation::resume(const SimulationCheckpoint& c) {
  if (c.state.size() != state_.size())
    throw std::invalid_argument("Simulation::resume: checkpoint of " +
                                std::to_string(c.state.size()) + " grains, this run has " +
                                std::to_string(state_.size()));
  state_ = c.state;
  step_ = c.step;
  integrator_->restore_history(c.history);
  tally_.contacts = c.contacts;
  // The list's build time and skin never change the results (tests/determinism_test.cpp).
  neighbors_.build(state_);
  forces_->restore_contact_history(c.springs, step_, neighbors_);
}

double Simulation::take_overlap_excess() {
  const double e = tally_.overlap_excess;
  tally_.overlap_excess = -1.0;
  return e;
}

}  // namespace granlab
