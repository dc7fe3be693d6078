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
  // Returns an upper bound on the distance any grain moved (for the neighbour list).
  virtual double predict(GrainState& s, BodyAcceleration a_now) = 0;
  virtual double correct(GrainState& s, BodyAcceleration a_next) = 0;
  // Velocities in s.vx/vy/w are full-step values after correct().
};

std::unique_ptr<Integrator> make_integrator(const EffectSet& effects, double dt, std::size_t n);

}  // namespace granlab
