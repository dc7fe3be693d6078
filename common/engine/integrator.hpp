// Time integration of the grains, split around the force evaluation: predict() moves the
// grains to step n+1, the force kernel evaluates the contacts there, correct() completes the
// step. One implementation per scheme (integrator_verlet.hpp, integrator_gear5.hpp), each
// compiled with and without rotation and body force (make_integrator).
#pragma once

#include "engine/simd_path.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "engine/effect_set.hpp"
#include "engine/grain_state.hpp"

namespace granlab {

// The uniform acceleration of every grain: gravity plus the drive's inertial term -X''(t).
struct BodyAcceleration {
  double ax = 0.0, ay = 0.0;
};

// Scheme-specific maxima of how far grains moved, gathered grain range by grain range and
// turned into one bound by Integrator::travel(): the same bound as one pass over all grains.
using TravelParts = std::array<double, 4>;

// From this many grains the state no longer fits in L2. Verlet then also stores zero forces
// only where they are non-zero, so idle grains' force lines are not written back (below it the
// plain store is cheaper). At every size it reads forces, spins and masses only of the 8-grain
// chunks the kernel pushed (GrainState::pushed); Gear has one pass for every size. The same
// bits either way.
constexpr std::size_t kCleanStoreGrains = 4096;

class Integrator {
 public:
  virtual ~Integrator() = default;
  // (Re)start from the current velocities and forces, e.g. at t = 0 or after the drive's kick.
  virtual void prime(GrainState& s, BodyAcceleration a_now) = 0;
  // Moves the grains to the next step and leaves fx, fy, torque zeroed for the force kernel
  // (zeroing here, where the forces are read for the last time, saves a pass over them).
  // Returns an upper bound on the distance any grain moved (for the neighbour list).
  virtual double predict(GrainState& s, BodyAcceleration a_now) = 0;
  // Completes the step of grains [begin, end) from their new forces; velocities are full-step
  // values afterwards. Grains are independent here, so any split into ranges gives the same
  // bits as one pass.
  virtual void correct_grains(GrainState& s, BodyAcceleration a_next, std::size_t begin,
                              std::size_t end, TravelParts& moved) = 0;
  // correct_grains() of this step and predict() of the next for grains [begin, end) in one
  // pass: the same arithmetic in the same order, so the results are bitwise those of the two.
  virtual void correct_and_predict_grains(GrainState& s, BodyAcceleration a_next, std::size_t begin,
                                          std::size_t end, TravelParts& moved) = 0;
  // The distance bound from the gathered maxima.
  virtual double travel(const TravelParts& moved) const = 0;
  // What the scheme keeps beyond GrainState (Gear's higher derivatives; Verlet: nothing), so a
  // checkpoint taken between steps continues bit for bit.
  virtual std::vector<double> history() const { return {}; }
  virtual void restore_history(const std::vector<double>& h) { (void)h; }

  double correct(GrainState& s, BodyAcceleration a_next) {
    TravelParts moved{};
    correct_grains(s, a_next, 0, s.size(), moved);
    return travel(moved);
  }
  double correct_and_predict(GrainState& s, BodyAcceleration a_next) {
    TravelParts moved{};
    correct_and_predict_grains(s, a_next, 0, s.size(), moved);
    return travel(moved);
  }
};

// `long_layer`: the state does not fit in L2 (n >= kCleanStoreGrains); `free_flights`: Verlet
// moves runs of grains the kernel did not push without reading their forces. The same bits
// either way.
std::unique_ptr<Integrator> make_integrator(const EffectSet& effects, double dt, std::size_t n,
                                            bool long_layer, bool free_flights = true,
                                            SimdPath path = default_simd_path());

}  // namespace granlab
