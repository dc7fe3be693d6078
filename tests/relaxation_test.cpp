// Relaxation time, window means and the loop against waiting time (analysis/relaxation.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/relaxation.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

// A level that falls from `from` to `to` with time constant tau (cycles), plus noise.
std::vector<double> decay(int n, double from, double to, double tau, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, noise);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(to + (from - to) * std::exp(-i / tau) + g(rng));
  return v;
}

TEST(Relaxation, AStepThatIsSteadyAtOnceRelaxesInZeroCycles) {
  const auto v = decay(68, 1.0, 1.0, 1.0, 0.01, 1);
  const Relaxation r = relaxation_time(v);
  EXPECT_TRUE(r.steady);
  EXPECT_EQ(r.cycles, 0);
  EXPECT_NEAR(r.level, 1.0, 0.01);
}

TEST(Relaxation, ASlowDecayIsFoundWhereItReachesTheNoise) {
  // From 3 to 1 with τ = 6 cycles and 1 % noise: within 3σ of a 4-cycle mean (1.5 %) after
  // ln(2/0.015) τ ≈ 29 cycles, reported at a block boundary.
  const auto v = decay(68, 3.0, 1.0, 6.0, 0.01, 2);
  const Relaxation r = relaxation_time(v);
  EXPECT_TRUE(r.steady);
  EXPECT_GE(r.cycles, 20);
  EXPECT_LE(r.cycles, 36);
  EXPECT_EQ(r.cycles % 4, 0);
}

TEST(Relaxation, AStillDriftingRunIsNotSteady) {
  std::vector<double> v;
  for (int i = 0; i < 68; ++i) v.push_back(100.0 - i);  // a ramp: never steady
  const Relaxation r = relaxation_time(v);
  EXPECT_FALSE(r.steady);
  EXPECT_EQ(r.cycles, 56);  // the tail's start: a lower bound
}

TEST(Relaxation, TooShortARunHasNoRelaxationTime) {
  const Relaxation r = relaxation_time({1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_FALSE(r.steady);
  EXPECT_TRUE(std::isnan(r.level));
  EXPECT_THROW(relaxation_time({1, 2, 3}, 0), InvalidInput);
}

TEST(WindowMean, ARunStoppedEarlyGivesItsLastCycles) {
  const std::vector<double> v = {5, 5, 1, 1, 1, 1};
  EXPECT_DOUBLE_EQ(window_mean(v, 0, 2), 5.0);
  EXPECT_DOUBLE_EQ(window_mean(v, 2, 4), 1.0);
  EXPECT_DOUBLE_EQ(window_mean(v, 64, 4), 1.0);  // past the end: the frozen state
}

TEST(Loop, LogWidthIsTheMeanLogRatioOfDownOverUp) {
  EXPECT_DOUBLE_EQ(loop_log_width({{1, 2}, {1, 1}, {1, 1}}), 0.0);
  EXPECT_NEAR(loop_log_width({{1, 2}, {1, 1}, {2, 2}}), std::log(2.0), 1e-15);
  EXPECT_THROW(loop_log_width({{1}, {0}, {1}}), InvalidInput);
  EXPECT_THROW(loop_log_width({{1, 2}, {1}, {1, 1}}), InvalidInput);
}

TEST(Loop, AWidthThatDecaysAsOneOverTheWaitExtrapolatesToItsFloor) {
  const std::vector<int> waits = {0, 8, 16, 32, 64};
  std::vector<std::vector<double>> seeds;
  for (double jitter : {-0.01, 0.0, 0.01}) {
    std::vector<double> w;
    for (int wait : waits) w.push_back(0.05 + 1.0 / (wait + 2.0) + jitter);
    seeds.push_back(w);
  }
  const LoopAgainstWait l = loop_against_wait(waits, seeds);
  ASSERT_TRUE(l.determinable) << l.reason;
  EXPECT_NEAR(l.infinite_wait.value, 0.05, 1e-9);
  EXPECT_NEAR(l.width[0].value, 0.55, 1e-12);
  EXPECT_NEAR(l.width[0].sigma, 0.01 / std::sqrt(3.0), 1e-12);
}

TEST(Loop, OnePackingCannotBeExtrapolated) {
  const LoopAgainstWait l = loop_against_wait({0, 8, 64}, {{0.3, 0.2, 0.1}});
  EXPECT_FALSE(l.determinable);
  EXPECT_NE(l.reason.find("one packing"), std::string::npos);
  EXPECT_THROW(loop_against_wait({0, 8}, {{0.3}}), InvalidInput);
}

}  // namespace
}  // namespace granlab
