// Hard cases, friction and geometry: mu and mu_w at 0 and 1, the paper's 1:4 size ratio
// against the bottom, the widest polydispersity, a single grain, overlapping initial grains,
// a channel shorter than three grains.
#include <cmath>
#include <string>

#include "engine/effect_set.hpp"
#include "engine/initial_packing.hpp"
#include "engine/initial_state_check.hpp"
#include "engine_test_support.hpp"
#include "hard_case_support.hpp"

namespace granlab {
namespace {

// One full cycle of a 60-grain layer at A0 = 3 cm, f = 2 Hz (soft springs, unit-test cost).
RunResult one_cycle(const nlohmann::json& patch, test::RecordingSink& sink,
                    const RunControl& ctl = {}) {
  return test::run_to_end(test::small_layer(patch), sink, ctl);
}

// Kinetic energy per grain in the container's frame: at most a few (1/2) m (A0 w)^2.
double drive_energy_bound(const RunResult& r) {
  return 4.0 * 0.5 * r.params.mass_mean * std::pow(0.03 * 4 * M_PI, 2);
}

class Friction : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(Friction, StableThroughACycle) {
  const auto [mu, mu_wall] = GetParam();
  test::RecordingSink sink;
  const RunResult r = one_cycle({{"friction", {{"mu", mu}, {"mu_wall", mu_wall}}}}, sink);
  EXPECT_LT(sink.max_e_kin, drive_energy_bound(r));
  EXPECT_GT(sink.max_e_kin, 0.0);
  if (mu == 0.0 && mu_wall == 0.0)
    EXPECT_EQ(sink.max_e_rot, 0.0) << "nothing can spin a grain without friction";
  else
    EXPECT_GT(sink.max_e_rot, 0.0);
  // A bound on spin: rolling without slipping at the drive's speed, (1/2) I (v/r)^2 = m v^2 / 5.
  EXPECT_LT(sink.max_e_rot, 4.0 * r.params.mass_mean * std::pow(0.03 * 4 * M_PI, 2) / 5.0);
}

INSTANTIATE_TEST_SUITE_P(Limits, Friction,
                         ::testing::Combine(::testing::Values(0.0, 1.0), ::testing::Values(0.0, 1.0)),
                         [](const auto& p) {
                           return "mu" + std::to_string(int(std::get<0>(p.param))) + "_muw" +
                                  std::to_string(int(std::get<1>(p.param)));
                         });

// The paper's bottom: spheres a quarter of the grains' diameter. No grain sinks between them:
// every centre stays above the height of a grain resting in a pocket, less the overlap limit.
TEST(HardGeometry, QuarterSizeBottomHoldsTheLayer) {
  const Scene s = test::small_layer();
  ASSERT_DOUBLE_EQ(s.bottom.diameter / s.grains.diameter, 0.25);
  Simulation sim(s, effects_for(s), test::settled_layer(s));
  test::start_horizontal_drive(sim, 0.03, 2.0);
  const double rb = 0.5 * s.bottom.diameter, spacing = sim.parameters().bottom_spacing;
  double lowest = 1e9;
  while (sim.time() < 0.5) {
    sim.advance(2000);
    for (std::size_t i = 0; i < sim.state().size(); ++i) {
      const double r = sim.state().radius[i];
      const double pocket = std::sqrt((r + rb) * (r + rb) - 0.25 * spacing * spacing);
      lowest = std::min(lowest, sim.state().y[i] / (pocket - s.watchdog.max_overlap * rb));
    }
  }
  EXPECT_GT(lowest, 1.0) << "a grain sank into the bottom row";
}

TEST(HardGeometry, WidestPolydispersityStable) {
  test::RecordingSink sink;
  const RunResult r = one_cycle({{"grains", {{"diameter_spread", 0.28e-3}}}}, sink);
  EXPECT_LT(sink.max_e_kin, drive_energy_bound(r));
  EXPECT_GT(r.e_kin.value, 0.0);
}

TEST(HardGeometry, SingleGrainStable) {
  test::RecordingSink sink;
  const RunResult r = one_cycle({{"grains", {{"count", 1}}}, {"channel", {{"length", 13 * 0.14e-3}}}},
                                sink);
  EXPECT_LT(sink.max_e_kin, drive_energy_bound(r));
  EXPECT_TRUE(std::isfinite(r.e_kin.value));
}

// Two grains placed `gap` x their contact distance apart (1: just touching).
std::vector<GrainInit> pair_at(const Scene& s, double gap) {
  const double r = 0.5 * s.grains.diameter, x = 0.5 * s.channel.length;
  return {{x, 0.01, r, 0, 0, 0}, {x + gap * 2 * r, 0.01, r, 0, 0, 0}};
}

TEST(HardGeometry, OverlappingInitialGrainsRefused) {
  const Scene s = test::free_scene(2);
  RunControl ctl;
  ctl.initial_state = pair_at(s, 0.5);  // overlapping by a full radius
  test::RecordingSink sink;
  try {
    run_scene(s, sink, ctl);
    FAIL() << "an overlap of a full radius was accepted";
  } catch (const InvalidInput& e) {
    const FieldError& f = e.errors().front();
    EXPECT_EQ(f.path, "initial_state[0]") << f.message();
    EXPECT_NE(f.value.find("overlapping initial_state[1]"), std::string::npos) << f.message();
    EXPECT_NE(f.allowed.find("watchdog.max_overlap"), std::string::npos) << f.message();
  }
  EXPECT_EQ(sink.samples, 0) << "nothing may run before the refusal";
}

TEST(HardGeometry, SlightOverlapOfASettledLayerAccepted) {
  const Scene s = test::free_scene(2);
  EXPECT_NO_THROW(check_initial_state(s, pair_at(s, 0.99)));  // 1 % of the contact distance
  EXPECT_THROW(check_initial_state(s, pair_at(s, 0.85)), InvalidInput);  // 30 % of a radius
}

TEST(HardGeometry, ChannelShorterThanThreeGrainsRefused) {
  const FieldError e = test::refusal_of({{"preset", "ristow1997"},
                                         {"grains", {{"count", 1}}},
                                         {"channel", {{"length", 2.5 * 0.56e-3}}},
                                         {"drive", {{"amplitude", 0.03}, {"frequency", 2.0}}}});
  EXPECT_EQ(e.path, "channel.length");
}

}  // namespace
}  // namespace granlab
