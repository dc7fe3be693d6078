// f_c from T_gran: the paper's own points, synthetic truth, and every degenerate input.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "analysis/critical_frequency.hpp"
#include "analysis/power_law_onset.hpp"
#include "analysis_test_support.hpp"
#include "scene/field_error.hpp"

namespace granlab {
namespace {

CriticalFrequency paper_fc(const char* file) {
  return critical_frequency(test::reference_series(file, "T_gran"));
}

TEST(CriticalFrequency, PaperSevenCentimetres) {
  const CriticalFrequency r = paper_fc("fig4b_Tgran_vs_f_A0_7cm.csv");
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_NEAR(r.fc.value, 0.91, 0.03);
  EXPECT_GT(r.fc.sigma, 0.0);
  EXPECT_LT(r.fc.sigma, 0.03);
  RecordProperty("fc", std::to_string(r.fc.value) + " +- " + std::to_string(r.fc.sigma));
  EXPECT_EQ(r.variations.size(), 3u);
}

TEST(CriticalFrequency, PaperThreeCentimetres) {
  const CriticalFrequency r = paper_fc("fig4b_Tgran_vs_f_A0_3cm.csv");
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_NEAR(r.fc.value, 1.40, 0.04);
  EXPECT_LT(r.fc.sigma, 0.04);
  RecordProperty("fc", std::to_string(r.fc.value) + " +- " + std::to_string(r.fc.sigma));
}

TEST(CriticalFrequency, PaperDrawnLinesAgreeWithTheRootFoundHere) {
  // The paper's drawn extrapolation lines (digitized): a straight line through them crosses
  // zero where the paper puts f_c, and the f_c found here from the measured points is there.
  for (auto [line_file, points_file] :
       {std::pair{"fig4b_Tgran_linear_extrapolation_7cm.csv", "fig4b_Tgran_vs_f_A0_7cm.csv"},
        std::pair{"fig4b_Tgran_linear_extrapolation_3cm.csv", "fig4b_Tgran_vs_f_A0_3cm.csv"}}) {
    const FrequencySeries drawn = test::reference_series(line_file, "T_gran");
    std::vector<double> f, y;
    for (const FrequencyPoint& p : drawn.points) {
      f.push_back(p.f);
      y.push_back(p.value);
    }
    const Estimate root = fit_line(f, y, {}).root();
    EXPECT_NEAR(root.value, drawn.points.front().f, 0.005) << line_file;
    const CriticalFrequency r = paper_fc(points_file);
    ASSERT_TRUE(r.determinable);
    EXPECT_LT(std::abs(r.fc.value - root.value), 3.0 * r.sigma_total + 0.005) << points_file;
  }
}

TEST(CriticalFrequency, SyntheticTruthRecovered) {
  test::Truth t;
  std::mt19937_64 rng(7);
  const CriticalFrequency r =
      critical_frequency(test::synthetic_t_gran(t, test::sweep(t), rng, true));
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_LT(std::abs(r.fc.value - t.fc), 3.0 * r.fc.sigma);
  EXPECT_EQ(r.first_above_onset, 4);  // exactly the points above f_c
}

TEST(CriticalFrequency, WithoutErrorBarsScatterIsEstimated) {
  test::Truth t;
  std::mt19937_64 rng(8);
  const CriticalFrequency r =
      critical_frequency(test::synthetic_t_gran(t, test::sweep(t), rng, false));
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_TRUE(r.line.scatter_estimated);
  EXPECT_NEAR(std::sqrt(r.line.scale), t.noise_t, 0.5 * t.noise_t);
  EXPECT_LT(std::abs(r.fc.value - t.fc), 3.0 * r.fc.sigma);
}

TEST(CriticalFrequency, EveryPointSolidIsNotDeterminable) {
  FrequencySeries s{"T_gran", {}};
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 1e-6);
  for (int i = 0; i < 8; ++i) s.points.push_back({0.5 + 0.1 * i, 5e-5 + noise(rng), 0});
  const CriticalFrequency r = critical_frequency(s);
  EXPECT_FALSE(r.determinable);
  EXPECT_NE(r.reason.find("no onset"), std::string::npos) << r.reason;
  EXPECT_DOUBLE_EQ(r.above, 1.2);
  EXPECT_TRUE(std::isnan(r.fc.value) || r.fc.value == 0.0);
}

TEST(CriticalFrequency, EveryPointFluidIsNotBracketed) {
  test::Truth t;
  std::mt19937_64 rng(2);
  std::vector<double> f;
  for (int i = 0; i < 8; ++i) f.push_back(1.6 + 0.3 * i);
  const CriticalFrequency r = critical_frequency(test::synthetic_t_gran(t, f, rng, true));
  EXPECT_FALSE(r.determinable);
  EXPECT_NE(r.reason.find("not bracketed"), std::string::npos) << r.reason;
  EXPECT_DOUBLE_EQ(r.below, 1.6);
  EXPECT_NEAR(r.extrapolated, t.fc, 0.1);
}

TEST(CriticalFrequency, TooFewPoints) {
  const CriticalFrequency r = critical_frequency({"T_gran", {{1.0, 0.0, 0}, {2.0, 1.0, 0}}});
  EXPECT_FALSE(r.determinable);
  EXPECT_NE(r.reason.find("at least 3 points; got 2"), std::string::npos) << r.reason;
}

FieldError first_refusal(const FrequencySeries& s) {
  try {
    critical_frequency(s);
  } catch (const InvalidInput& e) {
    return e.errors().front();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST(CriticalFrequency, NanRefusedWithItsIndex) {
  const FieldError e = first_refusal(
      {"T_gran", {{1, 0, 0}, {2, std::numeric_limits<double>::quiet_NaN(), 0}, {3, 2, 0}}});
  EXPECT_EQ(e.path, "T_gran[1].value");
  EXPECT_EQ(e.value, "nan");
}

TEST(CriticalFrequency, NegativeFrequencyRefused) {
  const FieldError e = first_refusal({"T_gran", {{1, 0, 0}, {-2, 1, 0}, {3, 2, 0}}});
  EXPECT_EQ(e.path, "T_gran[1].f");
  EXPECT_NE(e.allowed.find("> 0"), std::string::npos);
}

TEST(CriticalFrequency, DuplicateFrequencyRefused) {
  const FieldError e = first_refusal({"T_gran", {{1, 0, 0}, {2, 1, 0}, {2, 1.1, 0}, {3, 2, 0}}});
  EXPECT_EQ(e.path, "T_gran[2].f");
  EXPECT_NE(e.allowed.find("T_gran[1].f has it"), std::string::npos) << e.allowed;
}

TEST(CriticalFrequency, MixedErrorBarsRefused) {
  const FieldError e = first_refusal({"T_gran", {{1, 0, 0.1}, {2, 1, 0}, {3, 2, 0.1}}});
  EXPECT_EQ(e.path, "T_gran[1].sigma");
}

TEST(CriticalFrequency, SelectionVariationsReported) {
  test::Truth t;
  std::mt19937_64 rng(3);
  const CriticalFrequency r =
      critical_frequency(test::synthetic_t_gran(t, test::sweep(t), rng, true));
  ASSERT_TRUE(r.determinable);
  ASSERT_EQ(r.variations.size(), 3u);
  EXPECT_TRUE(r.variations[2].adds_point_below_onset);
  double max_shift = 0;
  for (int i = 0; i < 2; ++i)
    max_shift = std::max(max_shift, std::abs(r.variations[size_t(i)].shift));
  EXPECT_DOUBLE_EQ(r.selection_shift, max_shift);
  EXPECT_NEAR(r.sigma_total, std::hypot(r.fc.sigma, r.selection_shift), 1e-15);
}

OnsetOptions window(double low, double high) {
  OnsetOptions o;
  o.window_low = low;
  o.window_high = high;
  return o;
}

TEST(CriticalFrequencyWindow, FixedWindowFitsExactlyItsPoints) {
  test::Truth t;
  std::mt19937_64 rng(11);
  const FrequencySeries s = test::synthetic_t_gran(t, test::sweep(t), rng, true);
  const CriticalFrequency r = critical_frequency(s, window(1.2 * t.fc, 2.0 * t.fc));
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_TRUE(r.window_fixed);
  std::vector<double> f, y, sigma;
  for (const FrequencyPoint& p : r.series.points)
    if (p.f >= 1.2 * t.fc && p.f <= 2.0 * t.fc) {
      f.push_back(p.f);
      y.push_back(p.value);
      sigma.push_back(p.sigma);
    }
  ASSERT_GE(f.size(), 3u);
  EXPECT_EQ(r.window_end - r.first_above_onset, int(f.size()));
  EXPECT_EQ(r.series.points[size_t(r.first_above_onset)].f, f.front());
  EXPECT_EQ(r.series.points[size_t(r.window_end - 1)].f, f.back());
  EXPECT_EQ(r.fc.value, fit_line(f, y, sigma).root().value);
  EXPECT_LT(r.window_end, int(r.series.points.size()));  // the points above 2 f_c are left out
}

TEST(CriticalFrequencyWindow, TheJoinRulesWindowGivenBackGivesTheSameFc) {
  // The join rule's window, fixed by hand, is the same estimator: a second series analysed
  // over that window is compared like with like.
  const FrequencySeries s = test::reference_series("fig4b_Tgran_vs_f_A0_3cm.csv", "T_gran");
  const CriticalFrequency rule = critical_frequency(s);
  ASSERT_TRUE(rule.determinable);
  EXPECT_FALSE(rule.window_fixed);
  EXPECT_EQ(rule.window_end, int(rule.series.points.size()));
  const double from = rule.series.points[size_t(rule.first_above_onset)].f;
  const double to = rule.series.points.back().f;
  const CriticalFrequency fixed = critical_frequency(s, window(from, to));
  ASSERT_TRUE(fixed.determinable) << fixed.reason;
  EXPECT_EQ(fixed.fc.value, rule.fc.value);
  EXPECT_EQ(fixed.fc.sigma, rule.fc.sigma);
}

TEST(CriticalFrequencyWindow, ConvexSeriesFcDependsOnTheWindow) {
  // T_gran = a (f - f_c) + b (f - f_c)^2: a chord through higher points is steeper and
  // crosses zero higher, so the window moves f_c.
  FrequencySeries s{"T_gran", {}};
  const double fc = 1.4;
  for (double f = 1.0; f < 3.05; f += 0.1)
    s.points.push_back({f, f <= fc ? 0.0 : 3e-3 * (f - fc) + 2e-3 * (f - fc) * (f - fc), 1e-5});
  const CriticalFrequency low = critical_frequency(s, window(1.45, 1.85));
  const CriticalFrequency high = critical_frequency(s, window(2.2, 3.0));
  ASSERT_TRUE(low.determinable && high.determinable);
  EXPECT_GT(high.fc.value, low.fc.value + 0.2);
  EXPECT_LT(std::abs(low.fc.value - fc), std::abs(high.fc.value - fc));
}

TEST(CriticalFrequencyWindow, TooFewPointsInTheWindowSaysSo) {
  test::Truth t;
  std::mt19937_64 rng(12);
  const FrequencySeries s = test::synthetic_t_gran(t, test::sweep(t), rng, true);
  const CriticalFrequency r = critical_frequency(s, window(1.5, 1.6));
  EXPECT_FALSE(r.determinable);
  EXPECT_NE(r.reason.find("the window 1.5 to 1.6 Hz holds 2"), std::string::npos) << r.reason;
}

TEST(CriticalFrequencyWindow, WindowWithNothingBelowIsNotBracketed) {
  test::Truth t;
  std::mt19937_64 rng(13);
  const FrequencySeries s = test::synthetic_t_gran(t, test::sweep(t, 0, 14), rng, true);
  const CriticalFrequency r =
      critical_frequency(s, window(std::numeric_limits<double>::quiet_NaN(), 2.0 * t.fc));
  EXPECT_FALSE(r.determinable);
  EXPECT_NE(r.reason.find("no point lies below the window"), std::string::npos) << r.reason;
}

TEST(CriticalFrequencyWindow, ReversedWindowRefusedNamingIt) {
  test::Truth t;
  std::mt19937_64 rng(14);
  const FrequencySeries s = test::synthetic_t_gran(t, test::sweep(t), rng, true);
  try {
    critical_frequency(s, window(2.5, 1.5));
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().front().path, "window");
    EXPECT_EQ(e.errors().front().value, "2.5:1.5");
  }
}

TEST(PowerLawOnset, SyntheticEkinGivesFcAndExponent) {
  test::Truth t;
  std::mt19937_64 rng(4);
  t.noise_e = 0.01;
  const FrequencySeries e = test::synthetic_e_kin(t, test::sweep(t), rng);
  const PowerLawOnset r = power_law_onset(e, t.fc * 1.01, 10.0);
  ASSERT_TRUE(r.determinable) << r.reason;
  EXPECT_LT(std::abs(r.fc.value - t.fc), 3.0 * r.fc.sigma);
  EXPECT_NEAR(r.exponent, t.lambda, 0.1);
}

}  // namespace
}  // namespace granlab
