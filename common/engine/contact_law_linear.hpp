// The paper's normal contact law (its eq. 1; docs/model.md#contact-law): a linear
// spring-dashpot along the normal. The tangential law is a separate type (tangential_*.hpp).
//
// A contact law is one header (HOOMD-blue's evaluator / param_type pattern). The generic loop
// in contact_force_kernel.hpp does the geometry and the bookkeeping; the law type gives:
//   Params, Params::from_scene(scene, run)  its constants, derived from the scene;
//   Pair, pair(p, 1/m_i + 1/m_j, r_i, r_j)   a pair's coefficients, once per list build;
//   wall(p, m_i, r_i, r_bottom)              a grain's against the bottom (r_bottom 0: flat);
//   strongest(p, m_max, r_max)               coefficients bounding every pair's and wall's;
//   normal(p, overlap, vn, pair),
//   stiffness(p, overlap, pair)              dF_n/d delta of the spring (a tangential spring's
//                                            k_t is a ratio of it; kConstantStiffness: one value),
//   normal_bound(p, strongest, overlap, v)   |F_n| bound at relative speeds up to 2 v.
// A new law is a new header and one line in force_kernel_instances.hpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/run_parameters.hpp"
#include "engine/tangential_viscous.hpp"
#include "scene/scene.hpp"

namespace granlab {

struct LinearContactParams {
  double kn = 0;            // N/m
  double damping_coef = 0;  // 2 zeta sqrt(kn): gamma_n = damping_coef * sqrt(m_eff)
  double gamma_n = 0;       // N s/m, the one value of the mean_pair model

  static LinearContactParams from_scene(const Scene& s, const RunParameters& run) {
    return {s.contact.kn, 2.0 * run.damping_ratio * std::sqrt(s.contact.kn), run.gamma_n_mean};
  }
};

// Damping from e_n for each pair's own effective mass: gamma_n = 2 zeta sqrt(kn m_eff).
struct PerPairDamping {
  static constexpr bool kOneGammaN = false;
  static double gamma(const LinearContactParams& p, double inv_mass_sum) {
    return p.damping_coef / std::sqrt(inv_mass_sum);
  }
  // Against the bottom m_eff = m_i: the bottom's mass is infinite.
  static double wall_gamma(const LinearContactParams& p, double mass) {
    return p.damping_coef * std::sqrt(mass);
  }
};

// One gamma_n for every pair, from two mean grains (LAMMPS's choice in the anchor deck).
struct MeanPairDamping {
  static constexpr bool kOneGammaN = true;  // every pair's and wall's is p.gamma_n
  static double gamma(const LinearContactParams& p, double) { return p.gamma_n; }
  static double wall_gamma(const LinearContactParams& p, double) { return p.gamma_n; }
};

template <class Damping>
struct LinearSpringDashpot {
  using Params = LinearContactParams;
  using Pair = double;  // gamma_n, N s/m: it depends only on the two masses

  static Pair pair(const Params& p, double inv_mass_sum, double, double) {
    return Damping::gamma(p, inv_mass_sum);
  }
  static Pair wall(const Params& p, double mass, double, double) {
    return Damping::wall_gamma(p, mass);
  }
  // Every pair's and the bottom's gamma_n is at most that of the heaviest grain's m_eff.
  static Pair strongest(const Params& p, double mass_max, double) {
    return std::max(p.gamma_n, p.damping_coef * std::sqrt(mass_max));
  }

  // Normal force on grain i along n (from j to i); positive pushes the grains apart.
  // vn = (v_i - v_j) . n, negative while approaching. Not clipped here (scene option).
  static double normal(const Params& p, double overlap, double vn, Pair gamma_n) {
    return p.kn * overlap - gamma_n * vn;
  }

  static constexpr bool kConstantStiffness = true;
  static double stiffness(const Params& p, double, Pair) { return p.kn; }

  static double normal_bound(const Params& p, Pair gamma_max, double overlap, double v) {
    return p.kn * overlap + gamma_max * 2.0 * v;
  }
};

}  // namespace granlab
