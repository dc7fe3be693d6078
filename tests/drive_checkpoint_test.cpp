// A run resumed from a checkpoint (RunControl::resume_from) continues bit for bit: the samples
// before the checkpoint from the run that took it, the samples after it from the resumed run,
// together equal to the uninterrupted run's, and the same result — for Verlet and Gear, in the
// transient and in the measured cycles, across two interruptions, and with the solid and the
// convergence watches that end a run early. A checkpoint always goes through its bytes
// (encode_checkpoint / decode_checkpoint), as the daemon stores it; bytes of another engine
// version, corrupted or truncated, and a checkpoint of another scene are refused.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "engine/drive_checkpoint.hpp"
#include "engine/engine_run.hpp"
#include "engine/engine_version.hpp"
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
  GrainState final_state;
  std::optional<std::string> checkpoint;  // the first one taken at or after `at`
};

// A run (or its resumption from `from`) that takes one checkpoint at the first check at or
// after drive step `at` and, like a process killed then, keeps only the samples up to it.
Outcome run(const Scene& s, std::optional<std::int64_t> at = std::nullopt,
            const std::string* from = nullptr) {
  Outcome o;
  Recorded sink;
  RunControl ctl;
  if (from) ctl.resume_from = decode_checkpoint(*from);
  ctl.on_finished = [&](const GrainState& g) { o.final_state = g; };
  if (at) {
    ctl.checkpoint_due = [&](std::int64_t step) { return !o.checkpoint && step >= *at; };
    ctl.on_checkpoint = [&](const DriveCheckpoint& c) {
      EXPECT_EQ(c.samples - (from ? ctl.resume_from->samples : 0),
                std::int64_t(sink.samples.size()))
          << "every sample up to the checkpoint is in the sink when it is taken";
      o.checkpoint = encode_checkpoint(c);
    };
  }
  o.result = run_scene(s, sink, ctl);
  o.samples = std::move(sink.samples);
  return o;
}

// Two transient cycles and two measured at 10 Hz: 0.4 s of drive.
Scene shaken(const json& patch) {
  json j = {{"drive", {{"amplitude", 0.01}, {"frequency", 10.0}}},
            {"run", {{"transient_cycles", 2}, {"measured_cycles", 2}}}};
  if (!patch.is_null()) j.merge_patch(patch);
  return test::small_layer(j);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same_sample(const Sample& a, const Sample& b, std::size_t k) {
  ASSERT_EQ(a.step, b.step) << "sample " << k;
  EXPECT_EQ(a.cycle, b.cycle) << "sample " << k;
  EXPECT_EQ(a.contacts, b.contacts) << "sample " << k;
  for (auto [p, q] : {std::pair{a.time, b.time},
                      {a.e_kin, b.e_kin},
                      {a.t_gran, b.t_gran},
                      {a.e_rot, b.e_rot},
                      {a.vx_mean, b.vx_mean},
                      {a.vy_mean, b.vy_mean},
                      {a.y_mean, b.y_mean}})
    ASSERT_TRUE(same_bits(p, q)) << "sample " << k << ": " << p << " vs " << q;
}

// The interrupted run's samples up to its checkpoint, then the resumed run's.
std::vector<Sample> joined(const Outcome& first, const std::string& checkpoint,
                           const std::vector<Sample>& rest) {
  const DriveCheckpoint c = decode_checkpoint(checkpoint);
  std::vector<Sample> all(first.samples.begin(), first.samples.begin() + c.samples);
  all.insert(all.end(), rest.begin(), rest.end());
  return all;
}

void expect_same_run(const Outcome& straight, const std::vector<Sample>& samples,
                     const Outcome& resumed) {
  ASSERT_EQ(straight.result.status, RunStatus::completed);
  ASSERT_EQ(resumed.result.status, RunStatus::completed);
  ASSERT_GT(straight.samples.size(), 100u);
  ASSERT_EQ(samples.size(), straight.samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k)
    expect_same_sample(samples[k], straight.samples[k], k);
  const RunResult& a = straight.result;
  const RunResult& b = resumed.result;
  EXPECT_EQ(a.settle_steps, b.settle_steps);
  EXPECT_EQ(a.drive_steps, b.drive_steps);
  EXPECT_TRUE(same_bits(a.e_kin.value, b.e_kin.value));
  EXPECT_TRUE(same_bits(a.e_kin.sigma, b.e_kin.sigma));
  EXPECT_TRUE(same_bits(a.t_gran.value, b.t_gran.value));
  EXPECT_TRUE(same_bits(a.t_gran.sigma, b.t_gran.sigma));
  EXPECT_EQ(a.e_kin.count, b.e_kin.count);
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  for (std::size_t c = 0; c < a.cycles.size(); ++c) {
    EXPECT_EQ(a.cycles[c].samples, b.cycles[c].samples) << "cycle " << c;
    EXPECT_TRUE(same_bits(a.cycles[c].e_kin, b.cycles[c].e_kin)) << "cycle " << c;
    EXPECT_TRUE(same_bits(a.cycles[c].t_gran, b.cycles[c].t_gran)) << "cycle " << c;
  }
  EXPECT_EQ(a.transient_phase.steps, b.transient_phase.steps);
  EXPECT_EQ(a.measured_phase.steps, b.measured_phase.steps);
  EXPECT_EQ(a.solid_stop.has_value(), b.solid_stop.has_value());
  EXPECT_EQ(a.converged_stop.has_value(), b.converged_stop.has_value());
  EXPECT_TRUE(same_bits(straight.final_state.x, resumed.final_state.x));
  EXPECT_TRUE(same_bits(straight.final_state.vy, resumed.final_state.vy));
  EXPECT_TRUE(same_bits(straight.final_state.w, resumed.final_state.w));
  EXPECT_EQ(a.resumed_at_step, -1);
}

struct Case {
  const char* integrator;
  double at_fraction;  // of the drive: 0.3 is in the transient, 0.7 in the measured cycles
};

class DriveCheckpointResume : public ::testing::TestWithParam<Case> {};

TEST_P(DriveCheckpointResume, TheJoinedSeriesAndTheResultAreTheUninterruptedRunsBitForBit) {
  const Scene s = shaken({{"integrator", {{"kind", GetParam().integrator}}}});
  const Outcome straight = run(s);
  const auto at = std::int64_t(GetParam().at_fraction * double(straight.result.drive_steps));
  const Outcome first = run(s, at);
  ASSERT_TRUE(first.checkpoint.has_value());
  const DriveCheckpoint c = decode_checkpoint(*first.checkpoint);
  EXPECT_EQ(c.measured, GetParam().at_fraction > 0.5);
  EXPECT_GE(c.sim.step, at);
  EXPECT_LT(c.sim.step, at + kRunCheckInterval + 1);
  EXPECT_EQ(c.engine_version, kEngineVersion);
  const Outcome resumed = run(s, std::nullopt, &*first.checkpoint);
  EXPECT_EQ(resumed.result.resumed_at_step, c.sim.step);
  Outcome as_straight = resumed;
  as_straight.result.resumed_at_step = -1;
  expect_same_run(straight, joined(first, *first.checkpoint, resumed.samples), as_straight);
  // The costs count the steps before the checkpoint too.
  EXPECT_EQ(resumed.result.transient_phase.steps + resumed.result.measured_phase.steps,
            straight.result.drive_steps);
  EXPECT_GT(resumed.result.cpu_seconds, c.cpu_seconds);
}

INSTANTIATE_TEST_SUITE_P(, DriveCheckpointResume,
                         ::testing::Values(Case{"verlet", 0.3}, Case{"verlet", 0.7},
                                           Case{"gear5", 0.3}, Case{"gear5", 0.7}),
                         [](const auto& p) {
                           return std::string(p.param.integrator) +
                                  (p.param.at_fraction < 0.5 ? "_transient" : "_measured");
                         });

// A layer held by its springs (a drive too weak to lift it: its contacts stick): the checkpoint
// carries every spring, and the resumed run is the uninterrupted one bit for bit.
TEST(DriveCheckpoint, ASpringLayerResumesBitForBitWithItsSprings) {
  for (const char* kind : {"verlet", "gear5"}) {
    const Scene s = shaken({{"friction", {{"model", "spring"}}},
                            {"integrator", {{"kind", kind}}},
                            {"drive", {{"amplitude", 1e-4}}},
                            {"run", {{"transient_cycles", 1}, {"measured_cycles", 1}}}});
    const Outcome straight = run(s);
    const double fraction = std::string(kind) == "verlet" ? 0.3 : 0.7;
    const auto at = std::int64_t(fraction * double(straight.result.drive_steps));
    const Outcome first = run(s, at);
    ASSERT_TRUE(first.checkpoint.has_value());
    const DriveCheckpoint c = decode_checkpoint(*first.checkpoint);
    EXPECT_GT(c.sim.springs.pair_keys.size(), 30u) << kind;
    EXPECT_GT(c.sim.springs.bottom_keys.size(), 10u) << kind;
    const Outcome resumed = run(s, std::nullopt, &*first.checkpoint);
    Outcome as_straight = resumed;
    as_straight.result.resumed_at_step = -1;
    expect_same_run(straight, joined(first, *first.checkpoint, resumed.samples), as_straight);
    // Without its springs the same checkpoint gives another run: they are state.
    DriveCheckpoint bare = c;
    bare.sim.springs = {};
    const std::string bytes = encode_checkpoint(bare);
    const Outcome other = run(s, std::nullopt, &bytes);
    EXPECT_FALSE(same_bits(other.final_state.x, straight.final_state.x)) << kind;
  }
}

// A chain's run starts from its predecessor's end state, without settling: its checkpoint
// resumes it bit for bit (the study's slow up/down chains are such runs, hours long), also one
// written before its checkpoints named the scene (an empty settle key).
TEST(DriveCheckpoint, AChainedRunFromAGivenStateResumesBitForBit) {
  const Scene s = shaken(nullptr);
  const Outcome before = run(s);
  ASSERT_EQ(before.result.status, RunStatus::completed);
  const std::vector<GrainInit> start = grains_of(before.final_state);
  auto chained = [&](std::optional<std::int64_t> at, const std::string* from) {
    Outcome o;
    Recorded sink;
    RunControl ctl;
    if (from)
      ctl.resume_from = decode_checkpoint(*from);
    else {
      ctl.initial_state = start;
      ctl.settle_initial_state = false;
    }
    ctl.on_finished = [&](const GrainState& g) { o.final_state = g; };
    if (at) {
      ctl.checkpoint_due = [&](std::int64_t step) { return !o.checkpoint && step >= *at; };
      ctl.on_checkpoint = [&](const DriveCheckpoint& c) { o.checkpoint = encode_checkpoint(c); };
    }
    o.result = run_scene(s, sink, ctl);
    o.samples = std::move(sink.samples);
    return o;
  };
  const Outcome straight = chained(std::nullopt, nullptr);
  EXPECT_TRUE(straight.result.settle_key.empty());
  const Outcome first = chained(straight.result.drive_steps / 2, nullptr);
  ASSERT_TRUE(first.checkpoint);
  EXPECT_EQ(decode_checkpoint(*first.checkpoint).settle_key, "state:" + settle_key(s));
  DriveCheckpoint old = decode_checkpoint(*first.checkpoint);
  old.settle_key.clear();
  const std::string old_bytes = encode_checkpoint(old);
  for (const std::string* bytes : {&*first.checkpoint, &old_bytes}) {
    const Outcome resumed = chained(std::nullopt, bytes);
    EXPECT_TRUE(resumed.result.settle_key.empty()) << "reported as the run that took it";
    Outcome as_straight = resumed;
    as_straight.result.resumed_at_step = -1;
    expect_same_run(straight, joined(first, *bytes, resumed.samples), as_straight);
  }
  // Still a checkpoint of this scene only.
  Recorded sink;
  RunControl ctl;
  ctl.resume_from = decode_checkpoint(*first.checkpoint);
  EXPECT_THROW(run_scene(shaken({{"contact", {{"kn", 1.2e4}}}}), sink, ctl), CheckpointRefused);
}

TEST(DriveCheckpoint, TwoInterruptionsInARowStillGiveTheUninterruptedRun) {
  const Scene s = shaken(nullptr);
  const Outcome straight = run(s);
  const std::int64_t n = straight.result.drive_steps;
  const Outcome first = run(s, n / 4);
  ASSERT_TRUE(first.checkpoint);
  const Outcome second = run(s, 3 * n / 4, &*first.checkpoint);
  ASSERT_TRUE(second.checkpoint);
  const Outcome third = run(s, std::nullopt, &*second.checkpoint);
  // `second` emitted from the first checkpoint on: its own sample indices start there.
  const DriveCheckpoint c1 = decode_checkpoint(*first.checkpoint);
  const DriveCheckpoint c2 = decode_checkpoint(*second.checkpoint);
  std::vector<Sample> all(first.samples.begin(), first.samples.begin() + c1.samples);
  all.insert(all.end(), second.samples.begin(), second.samples.begin() + (c2.samples - c1.samples));
  all.insert(all.end(), third.samples.begin(), third.samples.end());
  Outcome as_straight = third;
  as_straight.result.resumed_at_step = -1;
  expect_same_run(straight, all, as_straight);
}

// The watches that end a run early remember what they saw before the checkpoint.
TEST(DriveCheckpoint, TheSolidAndConvergenceStopsComeAtTheSameSampleAfterAResume) {
  for (const json& patch :
       {json{{"drive", {{"amplitude", 1e-3}, {"frequency", 5.0}}},
             {"contact", {{"kn", 1e3}}},
             {"run", {{"transient_cycles", 1}, {"measured_cycles", 4}, {"stop_when_solid", true}}}},
        json{{"drive", {{"amplitude", 1e-3}, {"frequency", 12.0}}},
             {"contact", {{"kn", 1e3}}},
             {"run", {{"transient_cycles", 1}, {"measured_cycles", 8}, {"target_sigma", 0.5}}}}}) {
    const Scene s = test::small_layer(patch);
    const Outcome straight = run(s);
    ASSERT_TRUE(straight.result.solid_stop || straight.result.converged_stop) << patch.dump();
    // Just before the stop: the watch's memory of the cycles before decides it.
    const std::int64_t at = straight.result.drive_steps - 2 * kRunCheckInterval;
    const Outcome first = run(s, at);
    ASSERT_TRUE(first.checkpoint) << patch.dump();
    const Outcome resumed = run(s, std::nullopt, &*first.checkpoint);
    Outcome as_straight = resumed;
    as_straight.result.resumed_at_step = -1;
    expect_same_run(straight, joined(first, *first.checkpoint, resumed.samples), as_straight);
    if (straight.result.solid_stop) {
      ASSERT_TRUE(resumed.result.solid_stop);
      EXPECT_EQ(resumed.result.solid_stop->cycle, straight.result.solid_stop->cycle);
      EXPECT_TRUE(same_bits(resumed.result.solid_stop->largest_move,
                            straight.result.solid_stop->largest_move));
    } else {
      ASSERT_TRUE(resumed.result.converged_stop);
      EXPECT_EQ(resumed.result.converged_stop->measured_cycles,
                straight.result.converged_stop->measured_cycles);
    }
  }
}

TEST(DriveCheckpoint, BytesOfAnotherEngineVersionCorruptedOrTruncatedAreRefused) {
  const Scene s = shaken(nullptr);
  const Outcome first = run(s, 1000);
  ASSERT_TRUE(first.checkpoint);
  const std::string& bytes = *first.checkpoint;
  EXPECT_NO_THROW(decode_checkpoint(bytes));

  std::string other = bytes;  // the engine version sits after the magic and the format
  const std::int32_t version = kEngineVersion + 1;
  std::memcpy(other.data() + 12, &version, sizeof version);
  try {
    decode_checkpoint(other);
    ADD_FAILURE() << "another engine version was accepted";
  } catch (const CheckpointRefused& e) {
    EXPECT_NE(std::string(e.what()).find("engine version " + std::to_string(version)),
              std::string::npos)
        << e.what();
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_THROW(decode_checkpoint(flipped), CheckpointRefused);
  EXPECT_THROW(decode_checkpoint(bytes.substr(0, bytes.size() - 9)), CheckpointRefused);
  EXPECT_THROW(decode_checkpoint(bytes.substr(0, 10)), CheckpointRefused);
  EXPECT_THROW(decode_checkpoint("not a checkpoint at all, just text"), CheckpointRefused);
}

TEST(DriveCheckpoint, ACheckpointOfAnotherSceneIsRefused) {
  const Scene s = shaken(nullptr);
  const Outcome first = run(s, 1000);
  ASSERT_TRUE(first.checkpoint);
  Recorded sink;
  RunControl ctl;
  ctl.resume_from = decode_checkpoint(*first.checkpoint);
  // Another settle key (the springs), another drive length, another grain count.
  EXPECT_THROW(run_scene(shaken({{"contact", {{"kn", 1.2e4}}}}), sink, ctl), CheckpointRefused);
  EXPECT_THROW(run_scene(shaken({{"run", {{"measured_cycles", 3}}}}), sink, ctl),
               CheckpointRefused);
  EXPECT_THROW(run_scene(shaken({{"grains", {{"count", 59}}}}), sink, ctl), CheckpointRefused);
  EXPECT_TRUE(sink.samples.empty());
}

}  // namespace
}  // namespace granlab
