// The f_c search's plan: a first batch with one point below onset that still brackets f_c at
// every amplitude of the paper, and later batches that add no solid point the fit cannot use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/critical_frequency.hpp"
#include "jobs/fc_search_plan.hpp"
#include "jobs/job_analysis.hpp"
#include "scene/scene_json.hpp"

namespace granlab::daemon {
namespace {

// The quick preset's measured f_c at A0 = 3 cm, with its σ: 1.4128 ± 0.0150 Hz
// (docs/ACCURACY.md, row "preset quick") and 1.435 ± 0.012 Hz (docs/VALIDATION.md, the f_c
// search through the daemon). As ratios to the force-balance estimate there, widened by 2 σ.
double f0_at(double amplitude) {
  const Scene paper = parse_scene_fields(
      {{"preset", "ristow1997"}, {"drive", {{"amplitude", amplitude}, {"frequency", 1.0}}}});
  return force_balance_frequency(paper, amplitude);
}
double quick_ratio_low() {
  return (1.4128 - 2 * 0.0150) / f0_at(0.03);
}
double quick_ratio_high() {
  return (1.435 + 2 * 0.012) / f0_at(0.03);
}

// T_gran as the quick preset's searches measured it at 3 cm: a line above onset, rounded
// near it (a softplus, 4 % of slope × f_c above the line at f_c, 1 σ at ε = 0.16), a creeping
// level below (0.8 %, as creeping at 0.9 f0), error bars of 0.4 % of slope × f_c (2-4e-12 J against
// 3.6e-10 J/Hz × 1.45 Hz). In units of slope × f_c.
struct Layer {
  double fc;
  double at(double f) const {
    const double w = 0.06 * fc;
    const double x = (f - fc) / w;
    return w / fc * (x > 30 ? x : std::log1p(std::exp(x))) + 0.008;
  }
  static constexpr double sigma = 0.004;
};

FrequencySeries measured(const Layer& layer, const std::vector<double>& f, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, Layer::sigma);
  FrequencySeries s{"T_gran", {}};
  for (double x : f) s.points.push_back({x, layer.at(x) + (rng ? noise(*rng) : 0.0), Layer::sigma});
  return s;
}

std::vector<RunRecord> runs_of(const Layer& layer, const std::vector<double>& f) {
  std::vector<RunRecord> runs;
  for (double x : f) {
    RunRecord r;
    r.id = std::int64_t(runs.size()) + 1;
    r.amplitude = 0.03;
    r.frequency = x;
    r.purpose = RunPurpose::search;
    r.state = RunState::succeeded;
    r.t_gran = {layer.at(x), Layer::sigma, 5};
    r.e_kin = {10 * layer.at(x), 10 * Layer::sigma, 5};
    runs.push_back(r);
  }
  return runs;
}

JobRequest search_request(double tolerance) {
  JobRequest req;
  req.kind = JobKind::fc_search;
  req.amplitude = 0.03;
  req.tolerance = tolerance;
  return req;
}

TEST(FcSearchPlan, FirstBatchHasOnePointBelowTheEstimateAt3cm) {
  const double f0 = f0_at(0.03);
  EXPECT_NEAR(f0, 1.300, 0.001);  // docs/model.md#motion-threshold
  for (bool solid_runs_stop : {true, false}) {
    const auto f = initial_frequencies(f0, solid_runs_stop);
    EXPECT_EQ(f.size() % 2, 0u);  // whole batches for 2 (and 4, 8) workers
    EXPECT_EQ(std::count_if(f.begin(), f.end(), [&](double x) { return x < f0; }), 1);
    // Where the bracket costs least: cold soonest when solid runs stop, else the highest
    // frequency still solid (every run goes to its end, its steps as 1/f).
    EXPECT_DOUBLE_EQ(f.front(), (solid_runs_stop ? 0.6 : 0.8) * f0);
  }
}

// At every amplitude of the paper, for every f_c the quick preset measured: exactly one point
// below f_c, and every other on the linear branch: above the rounded onset (the quick preset's
// line begins at ε = 0.24; the point at ε = 0.16 lay 13 σ above it) and below where T_gran
// leaves the line (at ε = 1.3 it lay 4 % below it).
TEST(FcSearchPlan, FirstBatchBracketsTheQuickPresetsFcFromHalfACentimetreTo9cm) {
  ASSERT_LT(quick_ratio_low(), quick_ratio_high());
  for (double a : {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.09}) {
    const double f0 = f0_at(a);
    const auto f = initial_frequencies(f0);
    for (double r :
         {quick_ratio_low(), 0.5 * (quick_ratio_low() + quick_ratio_high()), quick_ratio_high()}) {
      const double fc = r * f0;
      int below = 0, on_line = 0;
      for (double x : f) {
        if (x < fc) ++below;
        const double eps = x / fc - 1;
        if (eps >= 0.2 && eps <= 1.0) ++on_line;
      }
      EXPECT_EQ(below, 1) << "A0 = " << a << " m, f_c = " << fc << " Hz";
      EXPECT_EQ(on_line, int(f.size()) - 1) << "A0 = " << a << " m, f_c = " << fc << " Hz";
    }
  }
}

// The estimator itself on the first batch: f_c determinable from it alone, the one point
// below onset the only one off the line, and the truth within the error bar.
TEST(FcSearchPlan, FirstBatchAloneDeterminesFc) {
  const double f0 = f0_at(0.03);
  std::mt19937_64 rng(7);
  for (double r : {quick_ratio_low(), quick_ratio_high()}) {
    const Layer layer{r * f0};
    for (std::mt19937_64* noise : {static_cast<std::mt19937_64*>(nullptr), &rng}) {
      const CriticalFrequency cf =
          critical_frequency(measured(layer, initial_frequencies(f0), noise));
      ASSERT_TRUE(cf.determinable) << cf.reason;
      EXPECT_EQ(cf.first_above_onset, 1);
      EXPECT_NEAR(cf.fc.value, layer.fc, 3 * cf.sigma_total);
      EXPECT_LT(cf.sigma_total / cf.fc.value, 0.02);  // the standard preset's tolerance
    }
  }
}

// Where the bracket stands below onset changes no answer: it never joins the line, so f_c,
// its σ and the exponent points planned from them are the same to the bit with the bracket
// at 0.6 f0 (now) or 0.8 f0 (before).
TEST(FcSearchPlan, TheBracketsFrequencyChangesNeitherFcNorTheNextStep) {
  const double f0 = f0_at(0.03);
  for (double r : {quick_ratio_low(), quick_ratio_high()}) {
    const Layer layer{r * f0};
    auto now = runs_of(layer, initial_frequencies(f0));
    auto before = now;
    ASSERT_DOUBLE_EQ(now.front().frequency, 0.6 * f0);
    before.front().frequency = 0.8 * f0;
    before.front().t_gran.value = layer.at(0.8 * f0);
    before.front().e_kin.value = 10 * layer.at(0.8 * f0);
    const AmplitudeAnalysis a = analyze_amplitude(now, 0.03), b = analyze_amplitude(before, 0.03);
    ASSERT_TRUE(a.fc.determinable) << a.fc.reason;
    EXPECT_EQ(a.fc.fc.value, b.fc.fc.value);
    EXPECT_EQ(a.fc.sigma_total, b.fc.sigma_total);
    for (const auto& [x, y] : {std::pair{&a.e_kin, &b.e_kin}, std::pair{&a.t_gran, &b.t_gran}}) {
      ASSERT_EQ(x->has_value(), y->has_value());
      if (*x && (*x)->determinable) {
        EXPECT_EQ((*x)->exponent.value, (*y)->exponent.value);
      }
    }
    const FcSearchStep sa = next_fc_search_step(search_request(0.02), now, 2);
    const FcSearchStep sb = next_fc_search_step(search_request(0.02), before, 2);
    EXPECT_EQ(sa.frequencies, sb.frequencies);
    EXPECT_EQ(sa.message, sb.message);
  }
}

TEST(FcSearchPlan, ConvergedFirstBatchGoesOnToExponentPointsAboveFc) {
  const double f0 = f0_at(0.03);
  const Layer layer{1.1 * f0};
  const FcSearchStep step =
      next_fc_search_step(search_request(0.02), runs_of(layer, initial_frequencies(f0)), 2);
  ASSERT_TRUE(step.converged) << step.message;
  EXPECT_EQ(step.purpose, RunPurpose::exponent);
  ASSERT_FALSE(step.frequencies.empty());
  for (double x : step.frequencies) EXPECT_GT(x, layer.fc);
}

// Refining: the batch goes where σ(f_c) shrinks most, but only where T_gran is a line,
// ε = 0.2-1 (below, the rounded onset; above, T_gran falls below the line).
TEST(FcSearchPlan, RefiningBatchStaysOnTheLinearBranch) {
  const double f0 = f0_at(0.03);
  const Layer layer{1.1 * f0};
  const FcSearchStep step =
      next_fc_search_step(search_request(0.001), runs_of(layer, initial_frequencies(f0)), 4);
  ASSERT_FALSE(step.converged);
  ASSERT_EQ(step.frequencies.size(), 4u) << step.message;
  EXPECT_EQ(step.purpose, RunPurpose::search);
  for (double x : step.frequencies) {
    EXPECT_GE(x, 1.2 * 0.99 * layer.fc) << step.message;
    EXPECT_LE(x, 2.0 * 1.01 * layer.fc) << step.message;
  }
}

// When the bracketing run failed, every point left is on the line: the next batch adds one
// point below its root, not a batch of them, and fills the other workers above.
TEST(FcSearchPlan, LostBracketIsReplacedByOnePointBelowTheRoot) {
  const double f0 = f0_at(0.03);
  const Layer layer{1.1 * f0};
  auto runs = runs_of(layer, initial_frequencies(f0));
  runs.front().state = RunState::failed;
  const FcSearchStep step = next_fc_search_step(search_request(0.02), runs, 4);
  ASSERT_FALSE(step.finished) << step.message;
  ASSERT_EQ(step.frequencies.size(), 4u) << step.message;
  const double lowest_on_line = runs[1].frequency;
  EXPECT_EQ(std::count_if(step.frequencies.begin(), step.frequencies.end(),
                          [&](double x) { return x < layer.fc; }),
            1);
  for (double x : step.frequencies) {
    if (x > layer.fc) {
      EXPECT_GE(x, lowest_on_line);
    }
  }
}

// A run that stopped as solid marks everything below it solid: with too few points for a line,
// the search spreads its next batch above it, not down to a third of the lowest frequency.
TEST(FcSearchPlan, NothingIsPlannedBelowARunThatStoppedAsSolid) {
  const Layer layer{1.43};
  auto runs = runs_of(layer, {1.0, 1.2, 2.0});
  runs[0].state = RunState::failed;
  runs[1].summary = {{"solid_stop", {{"cycle", 1}}}};
  const FcSearchStep step = next_fc_search_step(search_request(0.02), runs, 2);
  ASSERT_FALSE(step.finished) << step.message;
  ASSERT_FALSE(step.frequencies.empty());
  for (double x : step.frequencies) EXPECT_GT(x, 1.2) << step.message;
}

}  // namespace
}  // namespace granlab::daemon
