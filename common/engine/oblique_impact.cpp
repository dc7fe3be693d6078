#include "engine/oblique_impact.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/effect_set.hpp"
#include "engine/run_parameters.hpp"
#include "engine/simulation.hpp"

namespace granlab {

ObliqueImpact measure_oblique_impact(const Scene& base, double r, CollisionPartner partner,
                                     double psi, double v0) {
  const Scene s = collision_scene(base, partner);
  const bool grain = partner == CollisionPartner::grain;
  const double rb = s.bottom.kind == BottomKind::glued_row ? 0.5 * s.bottom.diameter : 0.0;
  const double vn = v0 * std::cos(psi), vt = v0 * std::sin(psi);
  const double dt = derive_run_parameters(s).dt;
  const double clearance = 10.0 * vn * dt;  // first touch in step 10

  // The normal is +x from grain 1 to grain 0 (or +y from the bottom sphere to the grain); the
  // tangent s = z x n. The grain (0) moves against n with v_n and along s with v_t.
  std::vector<GrainInit> g;
  double nx = 0, ny = 1;
  if (grain) {
    nx = 1;
    ny = 0;
    const double x1 = 0.25 * s.channel.length, x0 = x1 + 2 * r + clearance;
    g.push_back({x0, 10 * r, r, -0.5 * vn, 0.5 * vt, 0});
    g.push_back({x1, 10 * r, r, +0.5 * vn, -0.5 * vt, 0});
  } else {
    const double x = s.bottom.kind == BottomKind::glued_row ? 100.5 * s.bottom.diameter
                                                            : 0.25 * s.channel.length;
    g.push_back({x, r + rb + clearance, r, -vt, -vn, 0});  // s = z x y = -x
  }
  Simulation sim(s, effects_for(s), g);
  const GrainState& st = sim.state();
  const RunParameters& p = sim.parameters();
  // Relative velocities of the contact point along the fixed n and s (the grains move by a
  // fraction of their radius: the normal turns by less than 10^-4 rad).
  const double sx = -ny, sy = nx;
  auto relative = [&](double& v_n, double& v_s) {
    double dvx = st.vx[0], dvy = st.vy[0], spin = r * st.w[0];
    if (grain) {
      dvx -= st.vx[1];
      dvy -= st.vy[1];
      spin += r * st.w[1];
    }
    v_n = dvx * nx + dvy * ny;
    v_s = dvx * sx + dvy * sy - spin;
  };
  double vn0 = 0, vs0 = 0;
  relative(vn0, vs0);
  const double t_max = clearance / vn + 20.0 * std::max(p.t_contact, p.t_contact_bottom);
  const std::int64_t max_steps = std::int64_t(t_max / p.dt) + 10;
  ObliqueImpact m;
  bool began = false;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    sim.advance(1);
    const bool now = sim.contacts() > 0;
    if (now) began = true;
    if (began && !now) {
      m.separated = true;
      break;
    }
  }
  double vn1 = 0, vs1 = 0;
  relative(vn1, vs1);
  m.restitution = -vn1 / vn0;
  m.beta = -vs1 / vs0;
  // Friction against v_s > 0 pushes grain 0 along -s: its torque -r F_s turns it with omega
  // > 0, which lowers v_s, as the impulse does.
  m.spin = r * st.w[0] / vs0;
  return m;
}

double walton_beta(double beta0, double mu, double e, double psi, double k) {
  const double sliding = -1.0 + mu * (1.0 + e) * (1.0 + 1.0 / k) / std::tan(psi);
  return std::min(beta0, sliding);
}

double walton_spin(double beta, CollisionPartner partner, double k) {
  const double mass_share = partner == CollisionPartner::grain ? 0.5 : 1.0;
  return (1.0 + beta) * mass_share / (1.0 + k);
}

}  // namespace granlab
