// Simulate only the effects a scene calls for: each kernel compiled without an effect gives
// the same result as the full kernel with that effect's coefficient set to zero.
#include <cstring>

#include <gtest/gtest.h>

#include "engine/effect_set.hpp"
#include "engine/initial_packing.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

// A layer dropped from its initial packing onto the bottom: many contacts of every kind.
GrainState evolve(const Scene& s, const EffectSet& e, bool zero_inertia = false,
                  BodyForceModel body = {0.0, -9.81, 0, 0, 0}) {
  Simulation sim(s, e, initial_packing(s));
  if (zero_inertia)
    for (double& ii : sim.state().inv_inertia) ii = 0.0;
  sim.set_body_force(body);
  sim.restart();
  sim.advance(30000);
  return sim.state();
}

// Positions and velocities (spins differ by design where rotation is off).
void expect_same(const GrainState& a, const GrainState& b) {
  test::expect_same_bits(a, b, false);
}

// gamma_s given explicitly: its cap depends on rotation, the comparison must not.
const nlohmann::json kBase = {{"friction", {{"gamma_s", 1e-4}}}};

TEST(EffectKernels, NoGrainFrictionEqualsZeroMu) {
  nlohmann::json p = kBase;
  p["friction"]["mu"] = 0.0;
  const Scene s = test::small_layer(p);
  EffectSet off = effects_for(s);
  ASSERT_FALSE(off.friction_grain);
  EffectSet on = off;
  on.friction_grain = true;
  expect_same(evolve(s, off), evolve(s, on));
}

TEST(EffectKernels, NoBottomFrictionEqualsZeroMuWall) {
  nlohmann::json p = kBase;
  p["friction"]["mu_wall"] = 0.0;
  const Scene s = test::small_layer(p);
  EffectSet off = effects_for(s);
  ASSERT_FALSE(off.friction_bottom);
  EffectSet on = off;
  on.friction_bottom = true;
  expect_same(evolve(s, off), evolve(s, on));
}

TEST(EffectKernels, NoRotationEqualsInfiniteInertia) {
  nlohmann::json p = kBase;
  p["rotation"]["enabled"] = false;
  const Scene s = test::small_layer(p);
  EffectSet off = effects_for(s);
  ASSERT_FALSE(off.rotation);
  EffectSet on = off;
  on.rotation = true;
  expect_same(evolve(s, off), evolve(s, on, /*zero_inertia=*/true));
}

TEST(EffectKernels, NoGravityEqualsZeroG) {
  const Scene s = test::small_layer(kBase);
  EffectSet on = effects_for(s);
  on.drive = DriveKind::none;
  EffectSet off = on;
  off.gravity = false;
  ASSERT_FALSE(off.body_force());
  const BodyForceModel none{0, 0, 0, 0, 0};
  expect_same(evolve(s, off, false, none), evolve(s, on, false, none));
}

// The scenario is sensitive to what the equivalences switch off, so they are not vacuous.
TEST(EffectKernels, ScenarioFeelsFrictionAndRotation) {
  const Scene s = test::small_layer(kBase);
  const EffectSet full = effects_for(s);
  EffectSet no_rotation = full;
  no_rotation.rotation = false;
  EffectSet no_friction = full;
  no_friction.friction_grain = no_friction.friction_bottom = no_friction.rotation = false;
  const GrainState a = evolve(s, full), b = evolve(s, no_rotation), c = evolve(s, no_friction);
  EXPECT_NE(std::memcmp(a.vx.data(), b.vx.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.vx.data(), c.vx.data(), a.size() * sizeof(double)), 0);
}

TEST(EffectKernels, ClippingIsInertWithoutDamping) {
  // With e_n = 1 the normal force k delta is never attractive, so clipping changes nothing.
  nlohmann::json p = kBase;
  p["contact"]["restitution"] = 1.0;
  const Scene s = test::small_layer(p);
  EffectSet off = effects_for(s);
  EffectSet on = off;
  on.normal_clipping = true;
  expect_same(evolve(s, off), evolve(s, on));
}

TEST(EffectKernels, ClippingActsWithDamping) {
  const Scene s = test::small_layer(kBase);
  EffectSet off = effects_for(s);
  EffectSet on = off;
  on.normal_clipping = true;
  const GrainState a = evolve(s, off), b = evolve(s, on);
  EXPECT_NE(std::memcmp(a.vy.data(), b.vy.data(), a.size() * sizeof(double)), 0);
}

TEST(EffectKernels, ChosenFromTheScene) {
  const EffectSet full = effects_for(test::small_layer());
  EXPECT_TRUE(full.friction_grain && full.friction_bottom && full.rotation && full.gravity);
  EXPECT_EQ(full.drive, DriveKind::horizontal);
  const EffectSet frictionless =
      effects_for(test::small_layer({{"friction", {{"mu", 0.0}, {"mu_wall", 0.0}}}}));
  EXPECT_FALSE(frictionless.rotation) << "no tangential force: spinning is never simulated";
  EXPECT_EQ(kernel_name(full),
            "linear/per_pair+friction(grain,bottom)+rotation+bottom:glued_row+gravity+"
            "drive:horizontal+verlet");
}

TEST(EffectKernels, ImpossibleCombinationRefused) {
  const Scene s = test::small_layer();
  EffectSet e = effects_for(s);
  e.friction_grain = e.friction_bottom = false;
  e.rotation = true;
  EXPECT_THROW(Simulation(s, e, initial_packing(s)), std::invalid_argument);
}

}  // namespace
}  // namespace granlab
