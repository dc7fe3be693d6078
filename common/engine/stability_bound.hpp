// Linear stability of the integrators, derived rather than guessed: the amplification matrix
// of one step applied to the test equation x'' = -w^2 x - 2 eta x' (a contact's spring and
// dashpot, or with w = 0 a pure velocity damping such as the tangential dashpot).
// See docs/stability.md for the derivation and the figures these functions give.
#pragma once

#include "scene/scene.hpp"

namespace granlab {

// Largest |eigenvalue| of one step for w*h = omega_h and eta*h = eta_h.
double amplification_radius(IntegratorKind kind, double omega_h, double eta_h);

// The modes of a packing, from the softest to the stiffest: w in [0, omega_max] with a damping
// that grows as for proportional damping, eta(w) = eta_max (w / omega_max)^2. A mode is stable
// if it cannot double its amplitude in `steps` steps: radius^steps <= 2. (Gear's corrector is
// slightly anti-dissipative for undamped modes, so "radius <= 1" alone would forbid every dt.)
bool stable_for_modes(IntegratorKind kind, double h, double omega_max, double eta_max,
                      double steps);

// The largest h that is stable for those modes (bisection on stable_for_modes).
double max_stable_step(IntegratorKind kind, double omega_max, double eta_max, double steps);

// Pure velocity damping x'' = -(gamma/m) x': the largest stable gamma*h/m.
double max_stable_damping(IntegratorKind kind);

}  // namespace granlab
