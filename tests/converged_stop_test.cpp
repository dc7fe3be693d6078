// Sequential estimation (run.target_sigma): a fluid layer ends its measurement once both cycle
// means are known to the target, never before kMinConvergedCycles; the stop changes nothing
// but the number of cycles (the same samples up to it, the averages of those cycles); a
// target nothing reaches measures every cycle.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <vector>

#include "engine/engine_json.hpp"
#include "engine/engine_run.hpp"
#include "engine_test_support.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

struct Collect final : SampleSink {
  std::vector<Sample> samples;
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

// A0 = 1 mm and soft springs keep eight cycles at 12 Hz cheap; f_c is ~7 Hz there, so the
// layer is fluid and its cycle means scatter by a few per cent.
Scene fluid_layer(std::optional<double> target) {
  nlohmann::json run = {{"transient_cycles", 1}, {"measured_cycles", 8}};
  if (target) run["target_sigma"] = *target;
  return test::small_layer({{"drive", {{"amplitude", 1e-3}, {"frequency", 12.0}}},
                            {"contact", {{"kn", 1e3}}},
                            {"run", run}});
}

TEST(ConvergedStop, AFluidLayerStopsOnceBothMeansAreKnownAndKeepsItsSamples) {
  Collect full_samples, stopped_samples;
  const RunResult full = run_scene(fluid_layer(std::nullopt), full_samples);
  const RunResult stopped = run_scene(fluid_layer(0.5), stopped_samples);
  ASSERT_EQ(full.status, RunStatus::completed);
  ASSERT_EQ(stopped.status, RunStatus::completed);
  EXPECT_FALSE(full.converged_stop.has_value());
  ASSERT_TRUE(stopped.converged_stop.has_value());
  const ConvergedStop& c = *stopped.converged_stop;
  // A 50 % target is met as soon as it may be judged.
  EXPECT_EQ(c.measured_cycles, kMinConvergedCycles);
  EXPECT_LE(c.e_kin_relative_sigma, 0.5);
  EXPECT_LE(c.t_gran_relative_sigma, 0.5);
  EXPECT_EQ(c.planned_drive_steps, full.drive_steps);
  EXPECT_LT(stopped.drive_steps, full.drive_steps * 6 / 9);
  // Up to the stop the two runs are the same run, bit for bit.
  ASSERT_LT(stopped_samples.samples.size(), full_samples.samples.size());
  for (std::size_t i = 0; i < stopped_samples.samples.size(); ++i)
    ASSERT_EQ(stopped_samples.samples[i].t_gran, full_samples.samples[i].t_gran) << i;
  // Its averages are those of the full run's first measured cycles.
  CycleAverager prefix;
  for (const Sample& s : full_samples.samples) prefix.on_sample(s);
  EXPECT_EQ(stopped.t_gran.count, kMinConvergedCycles);
  EXPECT_EQ(stopped.t_gran.value, prefix.t_gran(1, kMinConvergedCycles).value);
  EXPECT_EQ(stopped.e_kin.value, prefix.e_kin(1, kMinConvergedCycles).value);
  EXPECT_EQ(stopped.e_kin.sigma, prefix.e_kin(1, kMinConvergedCycles).sigma);
  std::printf(
      "[ figures ] stop after %d measured cycles: %lld of %lld drive steps; relative "
      "sigma E_kin %.3g, T_gran %.3g; T_gran %.4g (all 8 cycles: %.4g +- %.2g)\n",
      c.measured_cycles, (long long)stopped.drive_steps, (long long)full.drive_steps,
      c.e_kin_relative_sigma, c.t_gran_relative_sigma, stopped.t_gran.value, full.t_gran.value,
      full.t_gran.sigma);
  const nlohmann::json j = to_json(stopped);
  EXPECT_EQ(j["converged_stop"]["measured_cycles"], kMinConvergedCycles);
  EXPECT_EQ(j["converged_stop"]["drive_steps_saved"], full.drive_steps - stopped.drive_steps);
}

TEST(ConvergedStop, ATargetNothingReachesMeasuresEveryCycle) {
  Collect sink;
  const RunResult r = run_scene(fluid_layer(1e-9), sink);
  ASSERT_EQ(r.status, RunStatus::completed);
  EXPECT_FALSE(r.converged_stop.has_value());
  EXPECT_EQ(r.t_gran.count, 8);
}

TEST(ConvergedStop, IsRefusedOutOfRangeAndCanonicalOnlyWhenSet) {
  for (double bad : {0.0, -0.1, 1.5}) {
    try {
      fluid_layer(bad);
      FAIL() << "accepted " << bad;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.errors().front().path, "run.target_sigma");
    }
  }
  EXPECT_FALSE(scene_to_json(fluid_layer(std::nullopt))["run"].contains("target_sigma"));
  EXPECT_EQ(scene_to_json(fluid_layer(0.02))["run"]["target_sigma"], 0.02);
}

}  // namespace
}  // namespace granlab
