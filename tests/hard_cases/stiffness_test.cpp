// Hard cases, stiffness and time step: springs 100x stiffer than the paper's at the engine's
// own dt, and dt on either side of the stability bound for each integrator.
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/binary_collision.hpp"
#include "hard_case_support.hpp"

namespace granlab {
namespace {

const IntegratorKind kBoth[] = {IntegratorKind::gear5, IntegratorKind::verlet};

// A small layer: 12 grains in two rows, a channel of six diameters.
nlohmann::json tiny_layer(IntegratorKind kind, double kn) {
  return {{"preset", "ristow1997"},
          {"grains", {{"count", 12}}},
          {"channel", {{"length", 6 * 0.56e-3}}},
          {"contact", {{"kn", kn}}},
          {"integrator", {{"kind", to_string(kind)}}},
          {"drive", {{"amplitude", 0.03}, {"frequency", 2.0}}},
          {"run", {{"transient_cycles", 0}, {"measured_cycles", 1}}}};
}

TEST(HardStiffness, Kn1e8CollisionsFaithfulAtChosenDt) {
  for (IntegratorKind kind : kBoth) {
    const Scene s = parse_scene({{"preset", "ristow1997"},
                                 {"contact", {{"kn", 1e8}}},
                                 {"bottom", {{"kind", "none"}}},
                                 {"gravity", {{"g", 0.0}}},
                                 {"drive", {{"kind", "none"}, {"frequency", 100.0}}},
                                 {"integrator", {{"kind", to_string(kind)}}}});
    const RunParameters p = derive_run_parameters(s);
    ASSERT_LE(p.dt, p.dt_stable) << to_string(kind);
    const PairContact want = pair_contact(s, 0.5 * p.mass_mean);
    const CollisionMeasurement m =
        measure_collision(s, 0.5 * s.grains.diameter, CollisionPartner::grain, 0.4, 1.0);
    ASSERT_TRUE(m.separated) << to_string(kind);
    EXPECT_NEAR(m.restitution, 0.75, 0.01 * 0.75) << to_string(kind);
    EXPECT_NEAR(m.duration, want.duration, 0.02 * want.duration) << to_string(kind);
  }
}

TEST(HardStiffness, Kn1e8LayerSettlesAndShakesStably) {
  for (IntegratorKind kind : kBoth) {
    const Scene s = parse_scene(tiny_layer(kind, 1e8));
    test::RecordingSink sink;
    RunControl ctl;
    ctl.drive_steps = 2000000;
    const RunResult r = test::run_to_end(s, sink, ctl);
    // The container starts at A0 w = 0.377 m/s against grains at rest in the lab: the kinetic
    // energy per grain in the container's frame cannot exceed a few (1/2) m (A0 w)^2.
    const double bound = 4.0 * 0.5 * r.params.mass_mean * std::pow(0.03 * 4 * M_PI, 2);
    EXPECT_TRUE(std::isfinite(sink.max_e_kin)) << to_string(kind);
    EXPECT_LT(sink.max_e_kin, bound) << to_string(kind);
    EXPECT_EQ(r.drive_steps, 2000000) << to_string(kind);
  }
}

// dt a hair below the bound runs; a hair above is refused before anything runs.
class DtAtTheBound : public ::testing::TestWithParam<IntegratorKind> {
 protected:
  nlohmann::json scene_at(double fraction_of_bound) const {
    nlohmann::json j = tiny_layer(GetParam(), 1e4);
    const double bound = derive_run_parameters(parse_scene(j)).dt_stable;
    j["integrator"]["dt"] = fraction_of_bound * bound;
    j["drive"] = {{"kind", "none"}, {"frequency", 20.0}};
    return j;
  }
};

// Stable, not accurate: at the bound (k_n = 1e4 N/m: 5.9 steps per contact for Verlet, 36 for
// Gear, whose corrector limits it) the packing jitters, but no watchdog trips and its kinetic
// energy stays below 1 % of m g <d> per grain.
TEST_P(DtAtTheBound, JustBelowRunsStably) {
  const nlohmann::json j = scene_at(0.99);
  ASSERT_EQ(test::refusal_of(j).value, "accepted");
  const Scene s = parse_scene(j);
  test::RecordingSink sink;
  const RunResult r = test::run_to_end(s, sink);  // settles, then rests one 50 ms "cycle"
  EXPECT_GT(r.settle_steps, 0);
  EXPECT_GT(sink.samples, 0);
  const double mgd = r.params.mass_mean * s.gravity.g * s.grains.diameter;
  EXPECT_LT(sink.max_e_kin, 1e-2 * mgd);
  std::printf("[ figures  ] %s at 0.99 dt_stable: max kinetic energy %.3g m g <d> per grain\n",
              to_string(GetParam()), sink.max_e_kin / mgd);
}

TEST_P(DtAtTheBound, JustAboveRefused) {
  const FieldError e = test::refusal_of(scene_at(1.01));
  EXPECT_EQ(e.path, "integrator.dt");
  EXPECT_NE(e.allowed.find("stability bound"), std::string::npos) << e.allowed;
}

INSTANTIATE_TEST_SUITE_P(Integrators, DtAtTheBound, ::testing::ValuesIn(kBoth),
                         [](const auto& p) { return std::string(to_string(p.param)); });

}  // namespace
}  // namespace granlab
