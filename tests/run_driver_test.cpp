// The one run driver (engine/run_driver.hpp): each start of the variant gives the run that
// run_scene gives with the same start in its controls, bit for bit; the start is the variant's
// alone; a run's end carries its status, its watchdog's reason and its end state.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "engine/run_driver.hpp"
#include "engine_test_support.hpp"
#include "scene/scene_json.hpp"

namespace granlab {
namespace {

using nlohmann::json;

struct Recorded final : SampleSink {
  std::vector<double> e_kin;
  void on_sample(const Sample& s) override { e_kin.push_back(s.e_kin); }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

ResolvedScene shaken() {
  return resolve_scene(
      test::small_layer({{"drive", {{"frequency", 10.0}}},
                         {"run", {{"transient_cycles", 1}, {"measured_cycles", 1}}}}));
}

TEST(RunDriver, EachStartIsTheRunRunSceneGivesWithThatStart) {
  const ResolvedScene s = shaken();
  // Settling first: the layer it settled is offered, and its end state kept.
  Recorded settled_sink;
  std::optional<SettledLayer> layer;
  const RunEnd settled = drive_run(
      s, SettleFirst{std::nullopt, [&](const SettledLayer& l) { layer = l; }}, settled_sink, {});
  ASSERT_EQ(settled.status, RunStatus::completed);
  ASSERT_TRUE(layer.has_value());
  EXPECT_EQ(layer->key, s.settle_key);
  EXPECT_EQ(settled.final_state.size(), std::size_t(s.scene.grains.count));
  EXPECT_FALSE(settled.settle_reused);
  Recorded direct;
  run_scene(s, direct, {});
  EXPECT_TRUE(same_bits(settled_sink.e_kin, direct.e_kin));

  // From the stored layer: not settled again, the same drive.
  Recorded reused_sink;
  const RunEnd reused = drive_run(s, SettleFirst{layer, nullptr}, reused_sink, {});
  EXPECT_TRUE(reused.settle_reused);
  EXPECT_TRUE(same_bits(reused_sink.e_kin, direct.e_kin));

  // A chain's next run, from the first's end state.
  Recorded chained_sink;
  const RunEnd chained = drive_run(s, ContinueFromState{settled.final_state}, chained_sink, {});
  RunControl by_hand;
  by_hand.initial_state = settled.final_state;
  by_hand.settle_initial_state = false;
  Recorded by_hand_sink;
  const RunResult r = run_scene(s, by_hand_sink, by_hand);
  EXPECT_TRUE(same_bits(chained_sink.e_kin, by_hand_sink.e_kin));
  EXPECT_TRUE(chained.settle_key.empty());
  EXPECT_EQ(chained.steps, r.settle_steps + r.drive_steps);
  EXPECT_EQ(chained.summary["drive_steps"], r.drive_steps);

  // From a checkpoint: the samples after it, the same end.
  std::optional<DriveCheckpoint> checkpoint;
  RunControl taking;
  taking.checkpoint_due = [&](std::int64_t step) { return !checkpoint && step > 2000; };
  taking.on_checkpoint = [&](const DriveCheckpoint& c) { checkpoint = c; };
  Recorded ignored;
  drive_run(s, SettleFirst{}, ignored, taking);
  ASSERT_TRUE(checkpoint.has_value());
  Recorded resumed_sink;
  const RunEnd resumed = drive_run(s, ResumeFromCheckpoint{*checkpoint}, resumed_sink, {});
  const std::vector<double> tail(direct.e_kin.begin() + checkpoint->samples, direct.e_kin.end());
  EXPECT_TRUE(same_bits(resumed_sink.e_kin, tail));
  EXPECT_EQ(std::memcmp(&resumed.e_kin.value, &settled.e_kin.value, sizeof(double)), 0);
}

TEST(RunDriver, TheStartIsTheVariantsAlone) {
  const ResolvedScene s = shaken();
  Recorded sink;
  RunControl hooks;
  hooks.initial_state = std::vector<GrainInit>{};
  EXPECT_THROW(drive_run(s, SettleFirst{}, sink, hooks), std::invalid_argument);
  EXPECT_TRUE(sink.e_kin.empty());
}

TEST(RunDriver, AWatchdogStopAndAFailureEndWithTheirReasons) {
  // Grains pressed into each other at the start: the overlap watchdog stops the run.
  json j = scene_to_json(test::small_layer());
  j["watchdog"]["max_overlap"] = 1e-6;
  const Scene tripped = parse_scene_fields(j);  // feasibility would refuse it
  Recorded sink;
  const RunEnd end = drive_run(resolve_unchecked(tripped), SettleFirst{}, sink, {});
  ASSERT_EQ(end.status, RunStatus::watchdog);
  EXPECT_FALSE(end.error.empty());
  EXPECT_TRUE(end.summary.is_object());
  const RunEnd failed = failed_run("engine error: no such thing");
  EXPECT_EQ(failed.status, RunStatus::failed);
  EXPECT_EQ(failed.error, "engine error: no such thing");
  EXPECT_TRUE(failed.summary.is_null());
  EXPECT_STREQ(to_string(RunStatus::failed), "failed");
  EXPECT_EQ(enum_from_name<RunStatus>("stopped_by_watchdog"), RunStatus::watchdog);
}

}  // namespace
}  // namespace granlab
