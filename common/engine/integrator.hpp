// Time integration of the grains, split around the force evaluation: predict() moves the
// grains to step n+1, the force kernel evaluates the contacts there, correct() completes the
// step. One implementation per scheme (integrator_verlet.hpp, integrator_gear5.hpp), each
// compiled with and without rotation and body force (make_integrator).
#pragma once

#include <memory>

#include "engine/effect_set.hpp"
#include "engine/grain_state.hpp"

namespace granlab {

// The uniform acceleration of every grain: gravity plus the drive's inertial term -X''(t).
struct BodyAcceleration {
  double ax = 0.0, ay = 0.0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // (Re)start from the current velocities and forces, e.g. at t = 0 or after the drive's kick.
  virtual void prime(GrainState& s, BodyAcceleration a_now) = 0;
  // Moves the grains to the next step and leaves fx, fy, torque zeroed for the force kernel
  // (zeroing here, where the forces are read for the last time, saves a pass over them).
  // Returns an upper bound on the distance any grain moved (for the neighbour list).
  virtual double predict(GrainState& s, BodyAcceleration a_now) = 0;
  // Completes the step from the new forces; velocities are full-step values afterwards.
  virtual double correct(GrainState& s, BodyAcceleration a_next) = 0;
  // correct() of this step and predict() of the next in one pass where the scheme allows it;
  // the same arithmetic in the same order, so the results are bitwise those of the two calls.
  virtual double correct_and_predict(GrainState& s, BodyAcceleration a_next) {
    const double moved = correct(s, a_next);
    return moved + predict(s, a_next);
  }
};

std::unique_ptr<Integrator> make_integrator(const EffectSet& effects, double dt, std::size_t n);

}  // namespace granlab
