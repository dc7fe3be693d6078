// The tangential spring's constants from the scene (friction.model "spring"): its stiffness
// ratio, the damping ratio zeta_t that gives a sticking impact the tangential restitution
// beta0, and the other way round. beta0 is defined as Walton's: the contact point's tangential
// velocity after an impact that sticks throughout is -beta0 times the one before.
//
// Sticking, the tangential motion is an oscillator m_t xi'' = -k_t xi - gamma_t xi' that runs
// while the normal contact lasts; beta0 is -xi'(t_c) / xi'(0). In the units of the normal
// contact (m* = 1, k = 1, impact speed 1) it depends only on the normal law's damping, the
// ratio q k_t / k (q = 1 + r^2 m / I) and zeta_t, so it is computed once per scene (a unit
// collision, RK4) and is the same for every pair and impact speed: for the linear law because
// each pair's gamma_t scales with its own m_t, for Hertz because Mindlin's k_t and the dashpot
// scale with the contact radius as Tsuji's normal dashpot does.
#pragma once

#include "scene/scene.hpp"

namespace granlab {

// 1 + r^2 m / I for solid spheres that turn (I = m d^2 / 10), else 1: 1/m_t = q (1/m_i + 1/m_j).
double tangential_inertia_factor(const Scene& s);

// k_t / (dF_n/d delta): the scene's kt_over_kn for the linear law; Mindlin's 2 (1 - nu) /
// (2 - nu) for Hertz (k_t = 8 G* a against dF_n/d delta = 2 E* a, one material).
double spring_stiffness_ratio(const Scene& s);

// beta0 of the scene's contact law with a tangential damping ratio zeta_t.
double sticking_restitution(const Scene& s, double zeta_t);

// The smallest zeta_t >= 0 whose beta0 is `beta0`; NaN when no zeta_t reaches it (see
// spring_reach). beta0 falls as zeta_t grows from 0 for the linear law; for Hertz with
// Mindlin's k_t it rises first (a sticking contact swings through more than a half period).
double damping_ratio_for_beta0(const Scene& s, double beta0);

// The beta0 a scene's law can have: at zeta_t = 0, the smallest and the largest over the
// zeta_t searched (NaN when its sticking impact never ends: e_n = 0 without clipping).
struct SpringReach {
  double undamped = 0, smallest = 0, largest = 0;
};
SpringReach spring_reach(const Scene& s);

}  // namespace granlab
