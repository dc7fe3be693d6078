// Cundall and Strack's tangential spring (friction.model "spring"; docs/model.md#tangential-
// spring): each contact keeps the tangential displacement xi of its contact point since it
// began, and F_t = -k_t xi - gamma_t v_s, capped at mu |F_n|. While the cap holds, the contact
// slides and its spring is reset to the cap (xi such that k_t xi + gamma_t v_s is mu |F_n|, as
// LAMMPS's `tangential linear_history` does): a sliding contact's spring then springs back as
// soon as the contact sticks again, instead of holding a stretch it could not carry.
//
// The spring is kept as its elastic force f = -k_t xi, advanced by df = -k_t v_s dt: for the
// linear law's constant k_t the same; for Hertz's Mindlin stiffness, which grows and shrinks
// with the contact radius, the incremental form (LAMMPS `mindlin/force`), so that a change of
// the overlap alone never changes the spring's force and the spring adds no energy.
//
// k_t = ratio * dF_n/d delta (Law::stiffness: k_n for the linear law, so ratio = k_t / k_n;
// 1.5 k sqrt(delta) for Hertz, and Mindlin's k_t = 8 G* a is the ratio 2 (1 - nu) / (2 - nu)
// of it). gamma_t = 2 zeta_t sqrt(k_t m_t), 1/m_t = (1 + r^2 m / I)(1/m_i + 1/m_j): each pair's
// own, so every sticking impact has the tangential restitution beta0 (spring_parameters.hpp),
// or one value for all when the scene gives gamma_t or has one gamma_n (mean_pair).
// The tangential law's interface is described in tangential_viscous.hpp.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/run_parameters.hpp"
#include "engine/spring_slots.hpp"
#include "scene/scene.hpp"

namespace granlab {

// ConstantStiffness: the normal law's dF_n/d delta is one constant (the linear law), so each
// candidate's gamma_t is computed once per list build; otherwise (Hertz) gamma_t is
// damp * sqrt(k_t) at each contact, damp = 2 zeta_t sqrt(m_t).
template <bool ConstantStiffness>
struct SpringFriction {
  static constexpr bool kHistory = true;
  struct Params {
    double ratio = 0;    // k_t / (dF_n/d delta)
    double kt = 0;       // N/m, the constant k_t (ConstantStiffness only)
    double zeta = 0;     // zeta_t, each pair's own dashpot
    double gamma_t = 0;  // N s/m, one dashpot for all contacts (when one_gamma)
    bool one_gamma = false;
    double inertia_factor = 1;  // 1 + r^2 m / I: 3.5 for solid spheres that turn, else 1
    double dt = 0;

    static Params from_scene(const Scene& s, const RunParameters& run) {
      Params p;
      p.ratio = run.kt_over_kn;
      p.kt = run.kt_over_kn * s.contact.kn;
      p.zeta = run.tangential_damping_ratio;
      p.one_gamma = ConstantStiffness && (s.friction.gamma_t.has_value() ||
                                          s.contact.damping == DampingModel::mean_pair);
      p.gamma_t = run.gamma_t_mean;
      p.inertia_factor = run.tangential_inertia_factor;
      p.dt = run.dt;
      return p;
    }
  };
  struct Pair {
    double damp = 0;         // gamma_t (ConstantStiffness), else 2 zeta_t sqrt(m_t)
    std::uint32_t slot = 0;  // the candidate's spring (SpringSlots)
  };
  using Wall = double;  // a grain's damp against the bottom

  static double damp_of(const Params& p, double m_eff) {
    const double m_t = m_eff / p.inertia_factor;
    if constexpr (ConstantStiffness)
      return p.one_gamma ? p.gamma_t : 2.0 * p.zeta * std::sqrt(p.kt * m_t);
    else
      return 2.0 * p.zeta * std::sqrt(m_t);
  }
  static Pair pair(const Params& p, double inv_mass_sum, std::uint32_t slot) {
    return {damp_of(p, 1.0 / inv_mass_sum), slot};
  }
  // Against the bottom m_eff = m_i (the bottom is infinitely heavy and does not turn).
  static Wall wall(const Params& p, double mass) { return damp_of(p, mass); }

  // The force on grain i along s at `step`, from the contact's slot; `stiffness` is the normal
  // law's dF_n/d delta at this overlap. A contact whose slot was evaluated at step - 1 goes on;
  // any other starts from xi = 0. A second evaluation at the same step (Simulation::restart
  // after the drive's kick) reads the spring as the first one left it and changes nothing.
  static double force(const Params& p, double damp, double stiffness, double vs, double fn,
                      double mu, SpringSlot& h, std::int64_t step) {
    double kt, gamma;
    if constexpr (ConstantStiffness) {
      (void)stiffness;
      kt = p.kt;
      gamma = damp;
    } else {
      kt = p.ratio * stiffness;
      gamma = damp * std::sqrt(kt);
    }
    const bool again = h.stamp == step;
    double f = again ? h.force : (h.stamp == step - 1 ? h.force : 0.0) - kt * (vs * p.dt);
    double ft = f - gamma * vs;
    const double cap = mu * std::fabs(fn);
    if (std::fabs(ft) > cap) {  // sliding: the force is the cap, the spring what it leaves
      ft = std::copysign(cap, ft);
      f = ft + gamma * vs;
    }
    if (!again) h = {f, step};
    return ft;
  }
};

}  // namespace granlab
