// Long Verlet layers advance two steps per pass over the grains (simulation_sweep.cpp). A
// speed knob only: the same bits as single steps, whether the sweep runs or falls back.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "engine/effect_set.hpp"
#include "engine/initial_packing.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

Scene long_layer() {
  return test::small_layer({{"grains", {{"count", 4200}}},
                            {"channel", {{"length", 0.02016 * 70}}},
                            {"integrator", {{"kind", "verlet"}}}});
}

struct Outcome {
  GrainState state;
  std::int64_t sweeps = 0, contacts = 0;
};

// A hot, shaken layer dropped onto the glued row: collisions within the run, grains crossing
// the periodic boundary, so the ring pairs carry forces.
Outcome run(const EngineTuning& t, std::int64_t steps = 3000) {
  const Scene s = long_layer();
  Simulation sim(s, effects_for(s), initial_packing(s), t);
  test::heat_and_shake(sim, 11);
  sim.advance(steps / 2);
  sim.advance(steps - steps / 2);  // two calls: each ends with a single step
  return {sim.state(), sim.two_step_sweeps(), sim.contacts()};
}

TEST(TwoStepSweep, EqualsSingleSteps) {
  EngineTuning off;
  off.two_step_sweeps = false;
  const Outcome swept = run({}), single = run(off);
  EXPECT_EQ(single.sweeps, 0);
  EXPECT_GT(swept.sweeps, 3000 / 2 * 8 / 10);  // most steps went two at a time
  EXPECT_EQ(swept.contacts, single.contacts);
  test::expect_same_bits(swept.state, single.state);
  std::int64_t spinning = 0;
  for (double w : swept.state.w) spinning += w != 0.0;
  EXPECT_GT(spinning, 1000);  // frictional contacts happened
}

// Ranges of one grain: once grains have candidate partners, those in its row lie two ranges
// on, so the sweep stops (it runs only while the thrown layer has no pairs yet), and the
// result, part sweeps and part single steps, is still the same.
TEST(TwoStepSweep, FallsBackWhenPartnersAreFar) {
  EngineTuning tiny;
  tiny.grain_range = 1;
  EngineTuning off;
  off.two_step_sweeps = false;
  const Outcome fallback = run(tiny), swept = run({}), single = run(off);
  EXPECT_GT(fallback.sweeps, 0);
  EXPECT_LT(fallback.sweeps, swept.sweeps / 4);
  test::expect_same_bits(fallback.state, single.state);
}

// Gear keeps single steps (its predictor has no travel bound of this form).
TEST(TwoStepSweep, OnlyForVerlet) {
  const Scene s = test::small_layer({{"grains", {{"count", 4200}}},
                                     {"channel", {{"length", 0.02016 * 70}}},
                                     {"integrator", {{"kind", "gear5"}}}});
  Simulation sim(s, effects_for(s), initial_packing(s));
  sim.advance(200);
  EXPECT_EQ(sim.two_step_sweeps(), 0);
}

// The packing lists long layers in order of x (the sweep needs partners in nearby ranges),
// short ones row after row, as before.
TEST(TwoStepSweep, LongLayersArePackedInOrderOfX) {
  auto xs = [](const Scene& s) {
    std::vector<double> x;
    for (const GrainInit& g : initial_packing(s)) x.push_back(g.x);
    return x;
  };
  const std::vector<double> long_x = xs(long_layer());
  EXPECT_EQ(long_x.size(), 4200u);
  EXPECT_TRUE(std::is_sorted(long_x.begin(), long_x.end()));
  const std::vector<double> short_x = xs(test::small_layer());
  EXPECT_FALSE(std::is_sorted(short_x.begin(), short_x.end()));
}

}  // namespace
}  // namespace granlab
