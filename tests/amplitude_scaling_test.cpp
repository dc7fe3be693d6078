// Scaling of f_c with A0, the constants A0 f_c² and Γ'_c, the collapse, hysteresis and the
// suggestion of next frequencies.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "analysis/amplitude_scaling.hpp"
#include "analysis/hysteresis.hpp"
#include "analysis/next_frequency.hpp"
#include "analysis_test_support.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

TEST(AmplitudeScaling, SquareRootLawRecovered) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<AmplitudePoint> pts;
  const double c = 0.058;  // A0 f_c² in m Hz²
  for (double a0 : {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.09}) {
    const double fc = std::sqrt(c / a0);
    pts.push_back({a0, fc * (1 + noise(rng)), 0.01 * fc});
  }
  const AmplitudeScaling r = amplitude_scaling(pts);
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_LT(std::abs(r.slope.value + 0.5), 3 * r.slope.sigma);
  EXPECT_LT(std::abs(r.a0_fc2.mean.value - c), 3 * r.a0_fc2.mean.sigma);
  EXPECT_NEAR(r.theta_deg, 11.537, 0.001);  // asin(0.2)
}

TEST(AmplitudeScaling, PaperCriticalFrequencies) {
  // The paper's f_c: 0.91 Hz at 7 cm, 1.4 Hz at 3 cm; two amplitudes: constants, no slope.
  const AmplitudeScaling r = amplitude_scaling({{0.07, 0.91, 0.03}, {0.03, 1.40, 0.04}});
  EXPECT_FALSE(r.determinable);
  EXPECT_NEAR(r.a0_fc2.mean.value, 0.0584, 0.001);
  const double gamma_7 = 0.07 * std::pow(2 * M_PI * 0.91, 2) / (9.81 * std::tan(std::asin(0.2)));
  EXPECT_NEAR(r.gamma_c.values[1], gamma_7, 1e-12);  // sorted by A0: 3 cm first
  EXPECT_NEAR(r.gamma_c.mean.value, 1.15, 0.02);
}

TEST(AmplitudeScaling, BadAmplitudeRefused) {
  try {
    amplitude_scaling({{0.03, 1.4, 0}, {-0.07, 0.9, 0}});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().front().path, "amplitudes[1].a0");
  }
}

TEST(Collapse, PaperCurvesCollapseUnderGammaPrime) {
  std::vector<AmplitudeCurve> curves;
  for (auto [file, a0] : {std::pair{"fig4a_Ekin_vs_f_A0_7cm.csv", 0.07},
                          std::pair{"fig4a_Ekin_vs_f_A0_3cm.csv", 0.03}}) {
    const CsvTable t = test::reference_table(file);
    curves.push_back({a0, t.column("f_Hz"), t.column("E_kin")});
  }
  const Collapse c = collapse_quality(curves);
  EXPECT_GT(c.compared_points, 5);
  EXPECT_LT(c.rms_log_ratio, 0.5 * c.unscaled_rms_log_ratio);
  RecordProperty("collapse", std::to_string(c.rms_log_ratio) + " vs unscaled " +
                                 std::to_string(c.unscaled_rms_log_ratio));
}

FrequencySeries noisy_copy(const FrequencySeries& s, std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> noise(0.0, sigma);
  FrequencySeries out{s.quantity, {}};
  for (const FrequencyPoint& p : s.points) out.points.push_back({p.f, p.value + noise(rng), sigma});
  return out;
}

TEST(Hysteresis, SameCurveBothWaysIsNotHysteretic) {
  test::Truth t;
  std::mt19937_64 rng(31);
  const FrequencySeries base = test::synthetic_t_gran(t, test::sweep(t), rng, true);
  const Hysteresis h = hysteresis(noisy_copy(base, rng, 1e-4), noisy_copy(base, rng, 1e-4));
  ASSERT_TRUE(h.determinable);
  EXPECT_FALSE(h.hysteretic) << h.verdict;
  EXPECT_EQ(h.points.size(), base.points.size());
}

TEST(Hysteresis, ShiftedBranchIsDetected) {
  test::Truth t;
  std::mt19937_64 rng(32);
  const FrequencySeries base = test::synthetic_t_gran(t, test::sweep(t), rng, true);
  FrequencySeries down = noisy_copy(base, rng, 1e-4);
  down.points[6].value += 1e-3;  // 7 σ of the difference
  const Hysteresis h = hysteresis(noisy_copy(base, rng, 1e-4), down);
  EXPECT_TRUE(h.hysteretic) << h.verdict;
  EXPECT_DOUBLE_EQ(h.f_at_max, down.points[6].f);
  EXPECT_GT(h.max_abs_z, 5.0);
}

TEST(Hysteresis, NeedsErrorBars) {
  const FrequencySeries a{"T_gran", {{1, 0, 0}, {2, 1, 0}}};
  EXPECT_THROW(hysteresis(a, a), InvalidInput);
}

TEST(NextFrequency, SuggestionReducesTheUncertaintyOfFc) {
  test::Truth t;
  std::mt19937_64 rng(41);
  std::vector<double> f = test::sweep(t, 3, 5);
  const FrequencySeries before = test::synthetic_t_gran(t, f, rng, true);
  const CriticalFrequency r0 = critical_frequency(before);
  ASSERT_TRUE(r0.determinable) << r0.reason;
  const auto next = next_frequencies(r0, {0.5, 10.0}, 1);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_LT(next[0].predicted_sigma, r0.fc.sigma);
  // Measure there (noisy, from the truth) and check the real σ follows the prediction.
  f.push_back(next[0].f);
  std::mt19937_64 same(41);
  const CriticalFrequency r1 = critical_frequency(test::synthetic_t_gran(t, f, same, true));
  ASSERT_TRUE(r1.determinable);
  EXPECT_LT(r1.fc.sigma, r0.fc.sigma);
}

TEST(NextFrequency, OpenSideIsExplored) {
  test::Truth t;
  std::mt19937_64 rng(42);
  std::vector<double> high;
  for (int i = 0; i < 6; ++i) high.push_back(2.0 + 0.3 * i);
  // Every point on the line: one point below it brackets f_c; the rest go on the line.
  const auto below = next_frequencies(
      critical_frequency(test::synthetic_t_gran(t, high, rng, true)), {0.5, 10.0}, 2);
  ASSERT_EQ(below.size(), 2u);
  EXPECT_LT(below[0].f, t.fc);
  EXPECT_GE(below[1].f, 2.0);
  std::vector<double> low{0.5, 0.6, 0.7, 0.8, 0.9};
  const auto above = next_frequencies(critical_frequency(test::synthetic_t_gran(t, low, rng, true)),
                                      {0.5, 10.0}, 2);
  ASSERT_FALSE(above.empty());
  for (const auto& s : above) EXPECT_GT(s.f, 0.9);
}

// A point below the highest one that does not join the line could never join it (the line
// grows from the top down and stops at the first point that fails): none is suggested there,
// even where the line alone would put the most useful point.
TEST(NextFrequency, NothingBelowThePointThatEndsTheLine) {
  test::Truth t;
  t.noise_t = 1e-5;
  std::mt19937_64 rng(43);
  std::vector<double> f{1.0, 1.47};
  for (int i = 0; i < 6; ++i) f.push_back(1.8 + 0.2 * i);
  FrequencySeries s = test::synthetic_t_gran(t, f, rng, true);
  s.points[1].value += 20 * t.noise_t;  // a rounded onset: well above the line
  const CriticalFrequency r = critical_frequency(s);
  ASSERT_TRUE(r.determinable) << r.reason;
  ASSERT_EQ(r.first_above_onset, 2);
  ASSERT_LT(r.fc.value + 2 * r.sigma_total, 1.47);  // the old lower end lay below it
  const auto next = next_frequencies(r, {0.5, 10.0}, 3);
  ASSERT_FALSE(next.empty());
  for (const auto& x : next) EXPECT_GT(x.f, 1.47) << x.why;
}

}  // namespace
}  // namespace granlab
