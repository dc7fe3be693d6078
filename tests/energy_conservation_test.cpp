// An elastic, frictionless gas without gravity or drive conserves energy and momentum: the
// energy error after 10^5 steps at the default dt is below 1e-3 and shrinks at least 3x when dt
// is halved (same physical time), for each integrator; momentum is conserved to round-off.
//
// The convergence is measured on the sum of |energy change| over all collisions: the error of
// a single end point in a chaotic gas is a random walk of per-collision errors of either sign
// (seen here: ratios from 0.4 to 24 between dt and dt/2 for different seeds), while the summed
// magnitude scales with the integrator's order.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/effect_set.hpp"
#include "engine/seeded_random.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

// `count` grains scattered without overlap over a band of the channel, speeds ~1 m/s.
std::vector<GrainInit> gas(const Scene& s, int count, std::uint64_t seed) {
  SeededRandom rng(seed);
  std::vector<GrainInit> g;
  const double r_max = 0.5 * (s.grains.diameter + s.grains.diameter_spread);
  while (int(g.size()) < count) {
    GrainInit c;
    c.radius = 0.5 * rng.uniform(s.grains.diameter - s.grains.diameter_spread,
                                 s.grains.diameter + s.grains.diameter_spread);
    c.x = rng.uniform(0.0, s.channel.length);
    c.y = rng.uniform(0.0, 40 * r_max);
    bool free = true;
    for (const auto& o : g) {
      double dx = c.x - o.x;
      dx -= s.channel.length * std::round(dx / s.channel.length);
      if (std::hypot(dx, c.y - o.y) < c.radius + o.radius + 1e-6) free = false;
    }
    if (!free) continue;
    c.vx = rng.uniform(-1.0, 1.0);
    c.vy = rng.uniform(-1.0, 1.0);
    g.push_back(c);
  }
  return g;
}

struct Drift {
  double energy = 0;     // |E(end) - E(0)| / E(0)
  double collision_error = 0;  // sum of |E| changes between contact-free instants, / E(0)
  double momentum = 0;   // |dP| / sum m |v|
  std::int64_t contacts_seen = 0;
};

Drift run_gas(IntegratorKind kind, double dt_factor, std::int64_t base_steps, std::uint64_t seed) {
  Scene s = test::free_scene(120, {{"contact", {{"restitution", 1.0}}},
                                   {"friction", {{"mu", 0.0}, {"mu_wall", 0.0}}},
                                   {"integrator", {{"kind", to_string(kind)}}}});
  const double dt0 = derive_run_parameters(s).dt;
  s.integrator.auto_steps = false;
  s.integrator.dt = dt0 * dt_factor;
  Simulation sim(s, effects_for(s), gas(s, 120, seed));
  auto energy = [&] {
    return test::kinetic_energy(sim.state()) +
           test::spring_energy(sim.state(), s.contact.kn, s.channel.length);
  };
  auto momentum = [&](double& px, double& py, double& scale) {
    px = py = scale = 0;
    const GrainState& st = sim.state();
    for (std::size_t i = 0; i < st.size(); ++i) {
      px += st.mass[i] * st.vx[i];
      py += st.mass[i] * st.vy[i];
      scale += st.mass[i] * std::hypot(st.vx[i], st.vy[i]);
    }
  };
  const double e0 = energy();
  double px0, py0, scale;
  momentum(px0, py0, scale);
  Drift d;
  const std::int64_t steps = std::llround(double(base_steps) / dt_factor);
  double free_energy = e0;  // kinetic energy at the last instant without any contact
  for (std::int64_t done = 0; done < steps; done += 10) {
    sim.advance(10);
    d.contacts_seen += sim.contacts();
    if (sim.contacts() == 0) {  // no overlap at this step's force evaluation
      const double e = test::kinetic_energy(sim.state());
      d.collision_error += std::fabs(e - free_energy) / e0;
      free_energy = e;
    }
  }
  double px, py, unused;
  momentum(px, py, unused);
  d.energy = std::fabs(energy() - e0) / e0;
  d.momentum = std::hypot(px - px0, py - py0) / scale;
  return d;
}

class ElasticGas : public ::testing::TestWithParam<IntegratorKind> {};

// Three independent gases, their errors summed.
Drift run_gases(IntegratorKind kind, double dt_factor) {
  Drift total;
  for (std::uint64_t seed : {7, 8, 9}) {
    const Drift d = run_gas(kind, dt_factor, 100000, seed);
    total.energy = std::max(total.energy, d.energy);
    total.collision_error += d.collision_error;
    total.momentum = std::max(total.momentum, d.momentum);
    total.contacts_seen += d.contacts_seen;
  }
  return total;
}

TEST_P(ElasticGas, EnergyErrorSmallAndConverging) {
  const Drift full = run_gases(GetParam(), 1.0);
  const Drift half = run_gases(GetParam(), 0.5);
  EXPECT_GT(full.contacts_seen, 0) << "the gas must collide for the test to mean anything";
  EXPECT_LT(full.energy, 1e-3);
  EXPECT_LT(full.collision_error, 3e-3);  // three gases
  EXPECT_GT(full.collision_error / half.collision_error, 3.0)
      << "summed collision error " << full.collision_error << " at dt, "
      << half.collision_error << " at dt/2";
  RecordProperty("energy_error_dt", std::to_string(full.energy));
  RecordProperty("collision_error_dt", std::to_string(full.collision_error));
  RecordProperty("collision_error_half_dt", std::to_string(half.collision_error));
}

TEST_P(ElasticGas, MomentumConservedToRoundOff) {
  const Drift d = run_gas(GetParam(), 1.0, 100000, 7);
  EXPECT_LT(d.momentum, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Integrators, ElasticGas,
                         ::testing::Values(IntegratorKind::gear5, IntegratorKind::verlet),
                         [](const auto& p) { return std::string(to_string(p.param)); });

}  // namespace
}  // namespace granlab
