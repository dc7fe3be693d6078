// The plain records the wide contact passes read and write (linear_pairs_avx512.hpp): data
// only, no instruction, so they are shared by every compiled copy (simd_target.hpp) and by the
// tests that check the passes lane by lane (the passes' copies name them wide::Operand ...).
#pragma once

#include <cstdint>

namespace granlab::lanes {

struct alignas(32) Operand {
  double vx, vy, w, r;
};
// A pair's force on i (on j its negation) and the torque magnitudes r_i F_t, r_j F_t.
struct alignas(32) PairTerms {
  double cx, cy, ri_ft, rj_ft;
};

// A grain's contact sums while wide pairs add to them.
struct alignas(32) SumRecord {
  double fx, fy, torque, unused;
};

// The tangential spring (tangential_spring.hpp, the linear law's constant k_t) of eight
// contacts: their slots (SpringSlot: the force, then the stamp, 16 bytes) by index, each
// contact's gamma_t, and the step. SpringFriction::force lane by lane, with its operations.
struct SpringLanes {
  double* slots;  // SpringSlot array, as doubles
  double kt, dt;
  std::int64_t step;
};

// The touching pairs' inputs: grains, coefficient, separation (dx, dy) and its square d2; every
// array holds a multiple of 8 entries, padding included. With a spring, each pair's slot and
// gamma_t too.
struct PairInputs {
  const std::uint32_t *i, *j;
  const double *gamma_n, *dx, *dy, *d2;
  const std::uint32_t* slot = nullptr;
  const double* gamma_t = nullptr;
};

// gamma_n: every pair's coefficient when they are all one value (the mean_pair model), which
// the passes then take as a constant (Uniform) instead of per contact.
struct LinearConstants {
  double kn, limit, mu, gamma_s, gamma_n;
};

struct WallConstants {
  double kn, limit, mu_wall, gamma_s, bottom_radius, gamma_n;
};

}  // namespace granlab::lanes
