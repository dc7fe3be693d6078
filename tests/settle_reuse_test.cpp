// A run started from a stored settled layer (RunControl::settled_layer) drives bit for bit as
// the run that settled it: the whole result and every sample, for Verlet and Gear, a glued
// row and a flat bottom, and for another frequency of the same settle key.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "engine/engine_run.hpp"
#include "engine/settle_key.hpp"
#include "engine_test_support.hpp"

namespace granlab {
namespace {

using nlohmann::json;

struct Recorded final : SampleSink {
  std::vector<Sample> samples;
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

struct Outcome {
  RunResult result;
  std::vector<Sample> samples;
  std::vector<GrainInit> settled;     // from on_settled
  std::vector<SettledLayer> offered;  // from on_layer_settled
  GrainState final_state;
};

Outcome run(const Scene& s, std::optional<SettledLayer> layer = std::nullopt) {
  Outcome o;
  Recorded sink;
  RunControl ctl;
  ctl.settled_layer = std::move(layer);
  ctl.on_settled = [&](const GrainState& g) { o.settled = grains_of(g); };
  ctl.on_layer_settled = [&](const SettledLayer& l) { o.offered.push_back(l); };
  ctl.on_finished = [&](const GrainState& g) { o.final_state = g; };
  o.result = run_scene(s, sink, ctl);
  o.samples = std::move(sink.samples);
  return o;
}

// Two transient cycles and one measured at 10 Hz: 0.3 s of drive.
Scene shaken(const json& patch, double frequency = 10.0) {
  json j = {{"drive", {{"amplitude", 0.01}, {"frequency", frequency}}},
            {"run", {{"transient_cycles", 2}, {"measured_cycles", 1}}}};
  if (!patch.is_null()) j.merge_patch(patch);  // `{}` in a call is null
  return test::small_layer(j);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_bits(const Sample& a, const Sample& b, std::size_t k) {
  EXPECT_EQ(a.step, b.step) << "sample " << k;
  EXPECT_EQ(a.cycle, b.cycle) << "sample " << k;
  EXPECT_EQ(a.contacts, b.contacts) << "sample " << k;
  for (auto [p, q] : {std::pair{a.time, b.time},
                      {a.e_kin, b.e_kin},
                      {a.t_gran, b.t_gran},
                      {a.e_rot, b.e_rot},
                      {a.vx_mean, b.vx_mean},
                      {a.vy_mean, b.vy_mean},
                      {a.y_mean, b.y_mean}})
    ASSERT_EQ(std::memcmp(&p, &q, sizeof p), 0) << "sample " << k << ": " << p << " vs " << q;
}

// Everything the drive produced, bit for bit.
void expect_same_drive(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.result.status, RunStatus::completed);
  ASSERT_EQ(b.result.status, RunStatus::completed);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_GT(a.samples.size(), 100u);
  for (std::size_t k = 0; k < a.samples.size(); ++k)
    expect_same_bits(a.samples[k], b.samples[k], k);
  EXPECT_EQ(a.result.drive_steps, b.result.drive_steps);
  EXPECT_TRUE(same_bits(a.result.e_kin.value, b.result.e_kin.value));
  EXPECT_TRUE(same_bits(a.result.e_kin.sigma, b.result.e_kin.sigma));  // NaN for one cycle
  EXPECT_TRUE(same_bits(a.result.t_gran.value, b.result.t_gran.value));
  EXPECT_TRUE(same_bits(a.result.t_gran.sigma, b.result.t_gran.sigma));
  ASSERT_EQ(a.result.cycles.size(), b.result.cycles.size());
  for (std::size_t c = 0; c < a.result.cycles.size(); ++c) {
    EXPECT_EQ(a.result.cycles[c].e_kin, b.result.cycles[c].e_kin);
    EXPECT_EQ(a.result.cycles[c].t_gran, b.result.cycles[c].t_gran);
  }
  test::expect_same_bits(a.final_state, b.final_state);
}

void expect_reuse_is_exact(const Scene& s) {
  const Outcome settled = run(s);
  ASSERT_EQ(settled.offered.size(), 1u);
  const SettledLayer& layer = settled.offered[0];
  EXPECT_EQ(layer.key, settle_key(s));
  EXPECT_EQ(layer.settle_steps, settled.result.settle_steps);
  EXPECT_GT(layer.settle_steps, 0);
  // The layer is on_settled's grains as exact doubles.
  ASSERT_EQ(layer.grains.size(), settled.settled.size());
  for (std::size_t i = 0; i < layer.grains.size(); ++i) {
    const GrainInit &g = layer.grains[i], &h = settled.settled[i];
    for (auto [p, q] : {std::pair{g.x, h.x},
                        {g.y, h.y},
                        {g.vx, h.vx},
                        {g.vy, h.vy},
                        {g.w, h.w},
                        {g.radius, h.radius}})
      ASSERT_EQ(std::memcmp(&p, &q, sizeof p), 0) << "grain " << i;
  }

  const Outcome reused = run(s, layer);
  EXPECT_TRUE(reused.result.settle_reused);
  EXPECT_EQ(reused.result.settle_steps, 0);
  EXPECT_EQ(reused.result.settle_phase.steps, 0);
  EXPECT_EQ(reused.result.reused_settle_steps, settled.result.settle_steps);
  EXPECT_TRUE(reused.offered.empty());  // nothing new to store
  expect_same_drive(settled, reused);
}

TEST(SettleReuse, VerletGluedRowDrivesBitForBit) {
  expect_reuse_is_exact(shaken({}));
}

TEST(SettleReuse, Gear5GluedRowDrivesBitForBit) {
  expect_reuse_is_exact(shaken({{"integrator", {{"kind", "gear5"}}}}));
}

TEST(SettleReuse, VerletAndGear5FlatBottomDriveBitForBit) {
  expect_reuse_is_exact(shaken({{"bottom", {{"kind", "flat"}}}}));
  expect_reuse_is_exact(
      shaken({{"bottom", {{"kind", "flat"}}}, {"integrator", {{"kind", "gear5"}}}}));
}

// A spring scene's layer carries its contacts' springs, and drives bit for bit only with them.
TEST(SettleReuse, ASpringLayerCarriesItsSpringsAndDrivesBitForBit) {
  for (const char* kind : {"verlet", "gear5"}) {
    const Scene s = shaken({{"friction", {{"model", "spring"}}}, {"integrator", {{"kind", kind}}}});
    const Outcome settled = run(s);
    ASSERT_EQ(settled.offered.size(), 1u);
    EXPECT_GT(settled.offered[0].springs.pair_keys.size(), 30u) << kind;
    EXPECT_GT(settled.offered[0].springs.bottom_keys.size(), 10u) << kind;
    expect_reuse_is_exact(s);
  }
}

TEST(SettleReuse, ASpringLayerWithoutItsSpringsIsNotUsed) {
  const Scene s = shaken({{"friction", {{"model", "spring"}}}});
  const Outcome settled = run(s);
  ASSERT_EQ(settled.offered.size(), 1u);
  SettledLayer bare = settled.offered[0];
  bare.springs = {};
  const Outcome again = run(s, bare);
  EXPECT_FALSE(again.result.settle_reused);
  EXPECT_EQ(again.result.settle_steps, settled.result.settle_steps);
  expect_same_drive(settled, again);
}

// What a sweep does: the layer settled at one frequency starts the run at another.
TEST(SettleReuse, ALayerSettledAtOneFrequencyStartsAnother) {
  const Scene at5 = shaken({}, 10.0), at7 = shaken({}, 14.0);
  ASSERT_EQ(settle_key(at5), settle_key(at7));
  const SettledLayer layer = run(at5).offered.at(0);
  const Outcome own = run(at7), reused = run(at7, layer);
  EXPECT_TRUE(reused.result.settle_reused);
  expect_same_drive(own, reused);
}

// The settled grains given as an initial_state without settling drive the same way too.
TEST(SettleReuse, TheSettledGrainsAsAnInitialStateDriveTheSame) {
  const Scene s = shaken({{"integrator", {{"kind", "gear5"}}}});
  const Outcome own = run(s);
  Outcome given;
  Recorded sink;
  RunControl ctl;
  ctl.initial_state = own.settled;
  ctl.settle_initial_state = false;
  ctl.on_finished = [&](const GrainState& g) { given.final_state = g; };
  ctl.on_layer_settled = [&](const SettledLayer& l) { given.offered.push_back(l); };
  given.result = run_scene(s, sink, ctl);
  given.samples = std::move(sink.samples);
  EXPECT_TRUE(given.offered.empty());  // not the scene's own packing: never offered
  EXPECT_TRUE(given.result.settle_key.empty());
  expect_same_drive(own, given);
}

// A scene whose settle watchdog allows less speed than the layer's settling reached would
// have stopped while settling: it settles itself rather than reuse the layer.
TEST(SettleReuse, ALayerFasterThanTheWatchdogAllowsIsNotUsed) {
  const Scene s = shaken({});
  SettledLayer layer = run(s).offered.at(0);
  EXPECT_GT(layer.peak_speed, 0.0);
  EXPECT_LE(layer.peak_speed, Watchdog::speed_limit(s, layer.start_speed));
  layer.peak_speed = 2.0 * Watchdog::speed_limit(s, layer.start_speed);
  const Outcome o = run(s, layer);
  EXPECT_FALSE(o.result.settle_reused);
  EXPECT_GT(o.result.settle_steps, 0);
}

TEST(SettleReuse, ALayerOfAnotherKeyOrSizeIsRefused) {
  const Scene s = shaken({});
  SettledLayer layer = run(s).offered.at(0);
  const Scene other = shaken({{"seed", 7}});
  EXPECT_THROW(run(other, layer), std::invalid_argument);
  layer.grains.pop_back();
  EXPECT_THROW(run(s, layer), std::invalid_argument);
}

// Steps and CPU per phase: settling, the transient cycles up to the first sample of the first
// measured cycle, the measured cycles.
TEST(SettleReuse, EachPhaseCountsItsStepsAndCpu) {
  const Scene s = shaken({});
  const Outcome o = run(s);
  const RunResult& r = o.result;
  EXPECT_EQ(r.settle_phase.steps, r.settle_steps);
  std::int64_t first_measured = -1;
  for (const Sample& smp : o.samples)
    if (smp.cycle >= s.run.transient_cycles) {
      first_measured = smp.step;
      break;
    }
  ASSERT_GT(first_measured, 0);
  EXPECT_EQ(r.transient_phase.steps, first_measured);
  EXPECT_EQ(r.transient_phase.steps + r.measured_phase.steps, r.drive_steps);
  for (const PhaseCost* c : {&r.settle_phase, &r.transient_phase, &r.measured_phase})
    EXPECT_GT(c->cpu_seconds, 0.0);
  EXPECT_LE(
      r.settle_phase.cpu_seconds + r.transient_phase.cpu_seconds + r.measured_phase.cpu_seconds,
      r.cpu_seconds);
}

}  // namespace
}  // namespace granlab
