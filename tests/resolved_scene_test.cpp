// A scene resolved once (engine/resolved_scene.hpp): "auto" is calibrated when the run is
// planned, and the stored number gives the same parameters bit for bit without calibrating
// again; a malformed stored resolution is refused naming its field; a run of the resolved scene
// is the run of the scene.
#include <gtest/gtest.h>

#include <cstring>

#include <nlohmann/json.hpp>

#include "engine/engine_run.hpp"
#include "engine/resolved_scene.hpp"
#include "engine/settle_key.hpp"
#include "engine_test_support.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_canonical.hpp"
#include "scene/scene_json.hpp"

namespace granlab {
namespace {

using nlohmann::json;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

Scene auto_layer() {
  return test::small_layer({{"integrator", {{"kind", "verlet"}, {"steps_per_contact", "auto"}}}});
}

TEST(ResolvedScene, AutoIsCalibratedOnceAndItsNumberGivesTheSameParametersAgain) {
  const Scene s = auto_layer();
  const ResolvedScene r = resolve_scene(s);
  ASSERT_TRUE(r.calibrated_steps.has_value());
  EXPECT_GE(*r.calibrated_steps, 20.0);
  const RunParameters fresh = derive_run_parameters(s);
  EXPECT_TRUE(fresh.dt_calibrated);
  EXPECT_TRUE(same_bits(r.params.dt, fresh.dt));
  EXPECT_EQ(r.params.drive_steps, fresh.drive_steps);
  EXPECT_EQ(r.settle_key, settle_key(s, fresh));
  // From the stored texts, as an executor reads a planned run.
  const ResolvedScene again = resolved_from_texts(canonical_text(s), resolution_json(r).dump());
  EXPECT_EQ(again.calibrated_steps, r.calibrated_steps);
  EXPECT_TRUE(same_bits(again.params.dt, r.params.dt));
  EXPECT_TRUE(same_bits(again.params.dt_stable, r.params.dt_stable));
  EXPECT_EQ(again.params.sample_interval, r.params.sample_interval);
  EXPECT_TRUE(again.params.dt_calibrated);
  EXPECT_EQ(again.settle_key, r.settle_key);
  EXPECT_TRUE(again.effects == r.effects);
}

TEST(ResolvedScene, TheStoredNumberIsUsedNotCalibratedAgain) {
  const Scene s = auto_layer();
  const ResolvedScene r = resolve_scene(s);
  const double other = *r.calibrated_steps + 7.0;  // no rung of the calibration's ladder
  const ResolvedScene stored = resolved_again(s, other);
  EXPECT_NEAR(stored.params.steps_per_contact, other, 1e-9 * other);
  EXPECT_NE(stored.params.dt, r.params.dt);
  EXPECT_NE(stored.settle_key, r.settle_key) << "another dt settles another layer";
  // A resolution stored without a number (a run planned before resolutions were kept):
  // resolved afresh.
  EXPECT_TRUE(same_bits(resolved_again(s, std::nullopt).params.dt, r.params.dt));
}

TEST(ResolvedScene, AGivenStepCountHasNothingToResolve) {
  const Scene s =
      test::small_layer({{"integrator", {{"kind", "verlet"}, {"steps_per_contact", 30}}}});
  const ResolvedScene r = resolve_scene(s);
  EXPECT_FALSE(r.calibrated_steps.has_value());
  EXPECT_EQ(resolution_json(r), json::object());
  EXPECT_TRUE(same_bits(resolved_again(s, 99.0).params.dt, r.params.dt)) << "a number is ignored";
}

TEST(ResolvedScene, AMalformedResolutionIsRefusedNamingItsField) {
  const auto field_of = [](const json& j) {
    try {
      calibrated_steps_from_json(j);
    } catch (const InvalidInput& e) {
      return e.errors().at(0).path;
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of(json::array()), "resolution");
  EXPECT_EQ(field_of({{"steps_per_contact", -3}}), "resolution.steps_per_contact");
  EXPECT_EQ(field_of({{"steps_per_contact", "auto"}}), "resolution.steps_per_contact");
  EXPECT_EQ(calibrated_steps_from_json({{"steps_per_contact", 25}}), 25.0);
  EXPECT_EQ(calibrated_steps_from_json(json::object()), std::nullopt);
}

TEST(ResolvedScene, PlanningRefusesWhatTheEngineWouldRunUnfaithfully) {
  // dt past the stability bound: refused by resolve_scene, run by a tool that asks for it.
  json j = scene_to_json(test::small_layer());
  j["integrator"] = {{"kind", "verlet"}, {"steps_per_contact", 2}};
  const Scene s = parse_scene_fields(j);
  try {
    resolve_scene(s);
    ADD_FAILURE() << "a dt above the stability bound was resolved";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().at(0).path, "integrator.steps_per_contact");
  }
  EXPECT_NO_THROW(resolve_unchecked(s));
}

TEST(ResolvedScene, ARunOfTheResolvedSceneIsTheRunOfTheScene) {
  const Scene s = auto_layer();
  struct Count final : SampleSink {
    std::vector<double> e;
    void on_sample(const Sample& x) override { e.push_back(x.e_kin); }
  } a, b;
  const RunResult ra = run_scene(s, a);
  const RunResult rb = run_scene(resolve_scene(s), b);
  ASSERT_EQ(ra.status, RunStatus::completed);
  ASSERT_EQ(a.e.size(), b.e.size());
  ASSERT_GT(a.e.size(), 10u);
  for (std::size_t k = 0; k < a.e.size(); ++k) ASSERT_TRUE(same_bits(a.e[k], b.e[k])) << k;
  EXPECT_EQ(ra.settle_key, rb.settle_key);
  EXPECT_TRUE(same_bits(ra.e_kin.value, rb.e_kin.value));
}

}  // namespace
}  // namespace granlab
