// The paper's tangential law (its eq. 2; docs/model.md#tangential-force): a dashpot capped by
// Coulomb friction, F_s = -sign(v_s) min(gamma_s |v_s|, mu |F_n|), with no memory. The default
// (friction.model "viscous").
//
// A tangential law is one header beside the normal law's (contact_law_*.hpp); the generic loop
// in contact_force_kernel.hpp takes one of each. It gives:
//   kHistory                       whether it keeps a spring per contact (spring_slots.hpp);
//   Params, Params::from_scene     its constants;
//   Pair, pair(p, 1/m_i + 1/m_j, slot), wall(p, m_i)
//                                  a candidate's coefficients (here none: an empty Pair) and a
//                                  grain's against the bottom;
//   force(...)                     the tangential force on grain i along s.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

// -sign(vs) min(gamma_s |vs|, mu |F_n|), written as a clamp.
inline double coulomb_capped_viscous(double vs, double fn, double mu, double gamma_s) {
  const double cap = mu * std::fabs(fn);
  return std::clamp(-gamma_s * vs, -cap, cap);
}

struct ViscousFriction {
  static constexpr bool kHistory = false;
  struct Params {
    static Params from_scene(const Scene&, const RunParameters&) { return {}; }
  };
  struct Pair {};  // nothing per candidate: records keep their size ([[no_unique_address]])
  using Wall = Pair;
  static Pair pair(const Params&, double, std::uint32_t) { return {}; }
  static Wall wall(const Params&, double) { return {}; }
  static double force(double vs, double fn, double mu, double gamma_s) {
    return coulomb_capped_viscous(vs, fn, mu, gamma_s);
  }
};

}  // namespace granlab
