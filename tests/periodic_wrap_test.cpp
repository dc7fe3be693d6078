// The periodic boundary holds at any speed: a fast grain crosses it hundreds of times and
// ends where free flight puts it, and two grains meet and bounce across the seam.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/binary_collision.hpp"
#include "engine/effect_set.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

TEST(PeriodicWrap, FastGrainCrossesTheSeamManyTimes) {
  const Scene s = test::free_scene(1, {{"integrator", {{"kind", "verlet"}}}});
  const double v = 100.0;  // m/s: the 0.1 m channel crossed every millisecond
  std::vector<GrainInit> g = {{0.05, 0.01, 0.28e-3, v, 0.0, 0.0}};
  Simulation sim(s, effects_for(s), g);
  const std::int64_t steps = 5000000;
  sim.advance(steps);
  const double travelled = v * sim.time();
  EXPECT_GT(travelled / s.channel.length, 100.0);
  const double expected = std::fmod(0.05 + travelled, s.channel.length);
  double x = std::fmod(sim.state().x[0], s.channel.length);
  if (x < 0) x += s.channel.length;
  EXPECT_NEAR(x, expected, 1e-9);  // 1e-9 m after ~10 m of flight
  EXPECT_DOUBLE_EQ(sim.state().y[0], 0.01);
}

TEST(PeriodicWrap, CollisionAcrossTheSeam) {
  const Scene s = test::free_scene(2, {{"integrator", {{"kind", "verlet"}}}});
  const double r = 0.28e-3, L = s.channel.length, v0 = 5.0;
  // Grain 0 just left of x = L moving right, grain 1 just right of x = 0 moving left.
  std::vector<GrainInit> g = {{L - r - 2e-6, 0.01, r, +0.5 * v0, 0, 0},
                              {r + 2e-6, 0.01, r, -0.5 * v0, 0, 0}};
  Simulation sim(s, effects_for(s), g);
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    sim.advance(1);
    touched = touched || sim.contacts() > 0;
  }
  ASSERT_TRUE(touched) << "the grains never met across the seam";
  const double v_rel = sim.state().vx[1] - sim.state().vx[0];  // positive: separating
  EXPECT_NEAR(v_rel / v0, 0.75, 0.01);
  EXPECT_NEAR(sim.state().vy[0], 0.0, 1e-12);
}

}  // namespace
}  // namespace granlab
