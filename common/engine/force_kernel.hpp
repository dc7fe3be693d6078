// The contact force kernel's interface: what Simulation calls. The loop itself is written once
// in contact_force_kernel.hpp and compiled for each effect set there.
#pragma once

#include "engine/simd_path.hpp"

#include <cstdint>
#include <memory>

#include "engine/contact_history.hpp"
#include "engine/effect_set.hpp"
#include "engine/grain_state.hpp"
#include "engine/near_candidates.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/run_parameters.hpp"

namespace granlab {

// What every contact law shares; each law's own constants are its Params (contact_law_*.hpp).
struct ForceParams {
  double mu = 0, mu_wall = 0;  // Coulomb coefficients, grain-grain and grain-bottom
  double gamma_s = 0;          // tangential dashpot, N s/m
  double bottom_radius = 0;    // glued spheres, m (0 for a flat wall or none)
  double overlap_limit = 0.2;  // fraction of the smaller radius (watchdog)
};

ForceParams force_params_for(const Scene& scene, const RunParameters& run);

// What one force evaluation saw, for samples and watchdogs; and the one thing it is told.
struct ContactTally {
  std::int64_t contacts = 0;
  // max over contacts of overlap - limit * min(r_i, r_j); > 0 means the watchdog must stop.
  double overlap_excess = -1.0;
  // In: the step whose forces these are, the tangential springs' clock (spring_slots.hpp).
  std::int64_t step = 0;
};

class ForceKernel {
 public:
  virtual ~ForceKernel() = default;
  // Adds the contact forces to fx, fy (and torque when rotation is on), which the caller has
  // zeroed (Integrator::predict does it in passing), and flags the grains it pushed in
  // `pushed`. tally.contacts counts this evaluation.
  void compute(GrainState& s, const NeighborList& nl, ContactTally& tally) const {
    tally.contacts = 0;
    compute_grains(s, nl, 0, s.size(), tally);
  }
  // Before a step's compute calls, at that step's positions: narrows the candidates to test to
  // those that can touch while every grain moves up to `ahead` more (the two-step sweep's
  // second step). Without it the calls test every candidate: the same sums, only slower.
  virtual void prepare(const GrainState& s, const NeighborList& nl, double ahead) const = 0;
  virtual NearCounts near_counts() const = 0;  // for tests and benchmarks
  // Whole calls eight contacts at a time where the kernel has that path (the linear law with
  // friction and rotation, on AVX-512: wide_linear_contacts.hpp). Only speed: the same bits.
  virtual void use_wide_contacts(bool on) = 0;
  virtual std::int64_t wide_calls() const = 0;  // calls that took it, for tests and benchmarks
  // The contacts of the pairs whose first grain is in [begin, end) and of those grains with
  // the bottom; adds to tally.contacts. Since pairs have i < j, once the ranges below `end`
  // are done, the forces on grains [0, end) are final: Simulation integrates them at once,
  // while they are in cache, with the same sums in the same order as one whole pass.
  virtual void compute_grains(GrainState& s, const NeighborList& nl, std::size_t begin,
                              std::size_t end, ContactTally& tally) const = 0;
  // compute_grains() in two parts, for the two-step sweep (simulation_sweep.cpp): the pairs
  // whose second grain is below `split`, then (`upper`) the others and the bottom. A grain's
  // partners at or above `split` are its last ones, so the sums are those of one call.
  virtual void compute_grains_split(GrainState& s, const NeighborList& nl, std::size_t begin,
                                    std::size_t end, std::uint32_t split, bool upper,
                                    ContactTally& tally) const = 0;
  // The grains' coefficients against the bottom and the strongest contact's, from their
  // masses and radii: once, before the first compute (Simulation's constructor does it).
  virtual void set_grains(const GrainState& s) = 0;
  // A bound on |F_n| of any contact with this overlap and a relative speed up to 2 v.
  virtual double normal_force_bound(double overlap, double v) const = 0;

  // The tangential springs (a tangential law with history, tangential_spring.hpp; the others
  // have none and these do nothing): those of the contacts evaluated at `step`, in a form no
  // list owns; replacing them all by a history evaluated at `step` (nl: the list built at its
  // positions); moving their clock with Simulation's from step `now` by `by` (those not
  // evaluated at `now` are forgotten).
  virtual bool has_contact_history() const = 0;
  virtual ContactHistory contact_history(std::int64_t step) const = 0;
  virtual void restore_contact_history(const ContactHistory& h, std::int64_t step,
                                       const NeighborList& nl) = 0;
  virtual void shift_history_clock(std::int64_t now, std::int64_t by) = 0;
};

// The law is effects.law; its constants come from the scene (the law's Params::from_scene).
// `path`: which compiled copy (simd_path.hpp); every one gives the same bits.
std::unique_ptr<ForceKernel> make_force_kernel(const EffectSet& effects, const Scene& scene,
                                               const RunParameters& run,
                                               SimdPath path = default_simd_path());

}  // namespace granlab
