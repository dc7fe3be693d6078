// The early stop of solid runs (run.stop_when_solid): a layer below onset ends after the
// first period-long window without relative motion, with its evidence; a fluid layer runs all
// its cycles;
// and the stop changes nothing but the number of cycles (the same samples up to the stop).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

// A0 = 1 mm and soft springs keep five cycles at 5 Hz cheap; f_c is ~7 Hz there
// (A0 w^2 = g tan(Theta)).
Scene layer_at(double frequency, bool stop) {
  return test::small_layer({{"drive", {{"amplitude", 1e-3}, {"frequency", frequency}}},
                            {"contact", {{"kn", 1e3}}},
                            {"run",
                             {{"transient_cycles", 1},
                              {"measured_cycles", 4},
                              {"stop_when_solid", stop}}}});
}

// Still (no grain moved beyond the threshold) or cold (as little kinetic energy as a settled
// layer: the viscous tangential force lets a locked layer creep), and the evidence says which.
void expect_still_or_cold(const SolidStop& st) {
  if (st.cold) {
    EXPECT_GE(st.largest_move, st.threshold);
    EXPECT_LT(st.e_kin_mean, st.cold_limit);
  } else {
    EXPECT_LT(st.largest_move, st.threshold);
  }
  EXPECT_GT(st.cold_limit, 0.0);
}

TEST(SolidStop, BelowOnsetStopsAfterTheFirstQuietCycleWithItsEvidence) {
  Collect full_samples, stopped_samples;
  const RunResult full = run_scene(layer_at(5.0, false), full_samples);
  const RunResult stopped = run_scene(layer_at(5.0, true), stopped_samples);
  ASSERT_EQ(full.status, RunStatus::completed);
  ASSERT_EQ(stopped.status, RunStatus::completed);
  ASSERT_TRUE(stopped.solid_stop.has_value());
  const SolidStop& st = *stopped.solid_stop;
  // The kick's cycle never qualifies; here grains still find their pockets in cycle 1.
  EXPECT_GE(st.cycle, 1);
  EXPECT_LE(st.cycle, 2);
  expect_still_or_cold(st);
  EXPECT_DOUBLE_EQ(st.threshold, 1e-3 * 1e-3);
  EXPECT_EQ(st.planned_drive_steps, full.drive_steps);
  // At most 3 of the 5 cycles: the stop comes at the first sample of the next cycle.
  EXPECT_LE(stopped.drive_steps, full.drive_steps * 3 / 5 + full.params.sample_interval);
  // Up to the stop the two runs are the same run, bit for bit.
  ASSERT_LE(stopped_samples.samples.size(), full_samples.samples.size());
  for (std::size_t i = 0; i < stopped_samples.samples.size(); ++i)
    ASSERT_EQ(stopped_samples.samples[i].e_kin, full_samples.samples[i].e_kin) << i;
  // E_kin ~ T_gran ~ 0 within the bound, as the full run measures it too.
  EXPECT_LE(stopped.e_kin.value, st.e_kin_max);
  EXPECT_LE(stopped.t_gran.value, st.t_gran_max);
  EXPECT_EQ(stopped.e_kin.sigma, st.e_kin_max);
  EXPECT_EQ(stopped.t_gran.sigma, st.t_gran_max);
  // The full run agrees: its measured cycles average no more than the solid cycle's bound.
  EXPECT_LE(full.e_kin.value, st.e_kin_max);
  EXPECT_LE(full.t_gran.value, st.t_gran_max);
  std::printf(
      "[ figures ] stop after the window from period %.2g: %lld of %lld drive steps; largest "
      "move %.3g m (threshold %.3g m); E_kin %.3g J (full run %.3g +- %.2g J)\n",
      st.window_start, (long long)stopped.drive_steps, (long long)full.drive_steps, st.largest_move,
      st.threshold, stopped.e_kin.value, full.e_kin.value, full.e_kin.sigma);
  const nlohmann::json j = to_json(stopped);
  EXPECT_EQ(j["solid_stop"]["cycle"], st.cycle);
  EXPECT_EQ(j["solid_stop"]["drive_steps_saved"], full.drive_steps - stopped.drive_steps);
}

TEST(SolidStop, TheQuietWindowIsOnePeriodFromAQuarterPeriodMark) {
  // Windows start every quarter period: the run ends one period after the quiet window's
  // start (at its next sample), which a test aligned on whole cycles could only reach later.
  Collect sink;
  const RunResult stopped = run_scene(layer_at(3.0, true), sink);
  ASSERT_TRUE(stopped.solid_stop.has_value());
  const SolidStop& st = *stopped.solid_stop;
  EXPECT_EQ(st.window_start * 4, std::floor(st.window_start * 4));
  EXPECT_EQ(st.cycle, int(std::floor(st.window_start)));
  const double period_steps = 1.0 / (3.0 * stopped.params.dt);
  const double end = (st.window_start + 1.0) * period_steps;
  EXPECT_GE(double(stopped.drive_steps), end - 1.0);
  EXPECT_LE(double(stopped.drive_steps), end + double(stopped.params.sample_interval) + 1.0);
  expect_still_or_cold(st);
  EXPECT_LE(st.e_kin_mean, st.e_kin_max);
  EXPECT_EQ(stopped.e_kin.value, st.e_kin_mean);
  EXPECT_EQ(stopped.t_gran.sigma, st.t_gran_max);
  std::printf("[ figures ] 3 Hz: quiet window from period %.2g, %lld drive steps\n",
              st.window_start, (long long)stopped.drive_steps);
}

TEST(SolidStop, AFluidLayerRunsEveryCycle) {
  Collect sink;
  const RunResult r = run_scene(layer_at(12.0, true), sink);
  ASSERT_EQ(r.status, RunStatus::completed);
  EXPECT_FALSE(r.solid_stop.has_value());
  EXPECT_EQ(r.e_kin.count, 4);
  EXPECT_GT(r.e_kin.value, 1e-12);  // ~1e3 x the solid layer's
}

TEST(SolidStop, IsRefusedWithoutADriveAndOutOfRange) {
  try {
    test::small_layer({{"drive", {{"kind", "none"}, {"amplitude", nullptr}}},
                       {"run", {{"stop_when_solid", true}}}});
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().front().path, "run.stop_when_solid");
  }
  try {
    test::small_layer({{"run", {{"stop_when_solid", true}, {"solid_displacement", 0.05}}}});
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().front().path, "run.solid_displacement");
  }
}

TEST(SolidStop, TheCanonicalFormCarriesItOnlyWhenOn) {
  const nlohmann::json off = scene_to_json(layer_at(5.0, false));
  const nlohmann::json on = scene_to_json(layer_at(5.0, true));
  EXPECT_FALSE(off["run"].contains("stop_when_solid"));
  EXPECT_EQ(on["run"]["stop_when_solid"], true);
  EXPECT_EQ(on["run"]["solid_displacement"], 1e-3);
}

}  // namespace
}  // namespace granlab
