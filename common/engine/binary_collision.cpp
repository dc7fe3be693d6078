#include "engine/binary_collision.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "engine/contact_law_hertz.hpp"
#include "engine/effect_set.hpp"
#include "engine/run_parameters.hpp"
#include "engine/simulation.hpp"

namespace granlab {

namespace {

double crossing(double t0, double g0, double t1, double g1) {
  return t0 + (t1 - t0) * g0 / (g0 - g1);
}

}  // namespace

Scene collision_scene(const Scene& base, CollisionPartner partner) {
  Scene s = base;
  s.gravity.g = 0.0;
  s.drive.kind = DriveKind::none;
  s.drive.amplitude = 0.0;
  s.grains.count = partner == CollisionPartner::grain ? 2 : 1;
  if (partner == CollisionPartner::grain) s.bottom.kind = BottomKind::none;
  return s;
}

CollisionMeasurement measure_collision(const Scene& base, double r, CollisionPartner partner,
                                       double phase, double v0) {
  const Scene s = collision_scene(base, partner);
  const bool glued = s.bottom.kind == BottomKind::glued_row;
  const double rb = glued ? 0.5 * s.bottom.diameter : 0.0;
  const double dt = derive_run_parameters(s).dt;
  const double clearance = (10.0 + phase) * v0 * dt;  // touch during step 10 (+ phase)

  std::vector<GrainInit> g;
  if (partner == CollisionPartner::grain) {
    g.push_back({0.25 * s.channel.length, 10 * r, r, +0.5 * v0, 0, 0});
    g.push_back({0.25 * s.channel.length + 2 * r + clearance, 10 * r, r, -0.5 * v0, 0, 0});
  } else {
    const double x = glued ? 100.5 * s.bottom.diameter : 0.25 * s.channel.length;
    g.push_back({x, r + rb + clearance, r, 0, -v0, 0});
  }
  Simulation sim(s, effects_for(s), g);
  const GrainState& st = sim.state();
  auto gap = [&] {
    return partner == CollisionPartner::grain ? st.x[1] - st.x[0] - 2 * r : st.y[0] - r - rb;
  };
  const RunParameters& p = sim.parameters();
  // Generous: the approach, then twenty contact times.
  const double t_max = clearance / v0 + 20.0 * std::max(p.t_contact, p.t_contact_bottom);
  const std::int64_t max_steps = std::int64_t(t_max / p.dt) + 10;

  CollisionMeasurement m;
  double prev = gap(), t_on = -1.0;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    const double t0 = sim.time();
    sim.advance(1);
    const double now = gap();
    if (t_on < 0 && prev > 0 && now <= 0) t_on = crossing(t0, prev, sim.time(), now);
    if (t_on >= 0 && prev <= 0 && now > 0) {
      m.duration = crossing(t0, prev, sim.time(), now) - t_on;
      m.separated = true;
      break;
    }
    prev = now;
  }
  if (!m.separated) m.duration = std::numeric_limits<double>::infinity();
  const double v_out =
      partner == CollisionPartner::grain ? st.vx[1] - st.vx[0] : st.vy[0];
  m.restitution = std::max(0.0, v_out / v0);
  return m;
}

PairContact expected_collision(const Scene& s, double r, CollisionPartner partner, double v0) {
  const double m = s.grains.density * M_PI * 8.0 * r * r * r / 6.0;
  const bool grain = partner == CollisionPartner::grain;
  if (s.contact.law != ContactLawKind::hertz) return pair_contact(s, grain ? 0.5 * m : m);
  const double rb = s.bottom.kind == BottomKind::glued_row ? 0.5 * s.bottom.diameter : 0.0;
  const double r_eff = grain ? 0.5 * r : hertz_wall_radius(r, rb);
  const double k = hertz_stiffness(
      hertz_effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio), r_eff);
  return {s.contact.restitution,
          hertz_contact_time(k, grain ? 0.5 * m : m, v0, s.contact.restitution)};
}

double calibration_speed(const Scene& s) {
  return s.contact.law == ContactLawKind::hertz ? hertz_impact_speed(s) : 0.1;
}

}  // namespace granlab
