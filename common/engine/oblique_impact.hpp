// One oblique impact in free space, measured: a grain against an equal grain or against a
// sphere of the glued bottom row, arriving at the angle psi from the contact normal (tan psi =
// v_t / v_n), without spin, gravity or drive. What comes out is what Walton's three-parameter
// model of an impact (e_n, mu, beta0; Foerster et al., Phys. Fluids 6 (1994) 1108) speaks of:
// the tangential restitution beta, the ratio of the contact point's tangential velocity after
// to before (beta = -v_t' / v_t), and the rebound spin. For the tests and bench/oblique_impacts.
#pragma once

#include "engine/binary_collision.hpp"
#include "scene/scene.hpp"

namespace granlab {

struct ObliqueImpact {
  double restitution = 0;  // -v_n' / v_n
  double beta = 0;         // -v_t' / v_t at the contact point
  double spin = 0;         // r omega' / v_t of the (first) grain, after the impact
  bool separated = false;
};

// `psi` in radians (0: head-on), `v0` the impact speed, m/s. The scene gives the laws, the
// integrator and dt; its drive and gravity are switched off.
ObliqueImpact measure_oblique_impact(const Scene& scene, double radius, CollisionPartner partner,
                                     double psi, double v0 = 0.1);

// Walton's model: beta = beta0 while the contact sticks, else on the Coulomb line
// -1 + mu (1 + e) (1 + 1/K) cot psi (K = I / (m r^2) = 2/5 for solid spheres): the smaller.
double walton_beta(double beta0, double mu, double restitution, double psi, double k = 0.4);
// The rebound spin r omega' / v_t for a tangential restitution beta: the impulse that turns
// v_t into -beta v_t turns the grain by (1 + beta) (m_eff / m) / (1 + K) (sign: that of the
// measured spin's convention in measure_oblique_impact, positive).
double walton_spin(double beta, CollisionPartner partner, double k = 0.4);

}  // namespace granlab
