// Are the error bars honest? 200 seeded synthetic experiments with known f_c and λ: the
// reported 95 % intervals must contain the truth in 90–99 % of them.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/critical_exponent.hpp"
#include "analysis/critical_frequency.hpp"
#include "analysis_test_support.hpp"

namespace granlab {
namespace {

constexpr int kTrials = 200;

struct Coverage {
  int inside = 0, determinable = 0;
  double fraction() const { return double(inside) / determinable; }
};

void expect_honest(const Coverage& c, const char* what) {
  EXPECT_GE(c.determinable, kTrials * 95 / 100) << what;
  EXPECT_GE(c.fraction(), 0.90) << what;
  EXPECT_LE(c.fraction(), 0.99) << what;
  ::testing::Test::RecordProperty(what,
                                  std::to_string(c.inside) + "/" + std::to_string(c.determinable));
}

Coverage fc_coverage(bool with_sigma) {
  test::Truth t;
  Coverage c;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::mt19937_64 rng(1000 + trial);
    const CriticalFrequency r =
        critical_frequency(test::synthetic_t_gran(t, test::sweep(t), rng, with_sigma));
    if (!r.determinable) continue;
    ++c.determinable;
    c.inside += r.ci95_low <= t.fc && t.fc <= r.ci95_high;
  }
  return c;
}

TEST(AnalysisCoverage, CriticalFrequencyWithErrorBars) {
  expect_honest(fc_coverage(true), "fc_coverage_sigma_given");
}

TEST(AnalysisCoverage, CriticalFrequencyScatterEstimated) {
  expect_honest(fc_coverage(false), "fc_coverage_scatter_estimated");
}

TEST(AnalysisCoverage, ExponentWithFcFromTheSameSweep) {
  test::Truth t;
  Coverage c;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::mt19937_64 rng(5000 + trial);
    const std::vector<double> f = test::sweep(t);
    const CriticalFrequency fc = critical_frequency(test::synthetic_t_gran(t, f, rng, true));
    if (!fc.determinable) continue;
    const CriticalExponent r =
        critical_exponent(test::synthetic_e_kin(t, f, rng), fc.fc.value, fc.sigma_total);
    if (!r.determinable) continue;
    ++c.determinable;
    c.inside += r.ci95_low <= t.lambda && t.lambda <= r.ci95_high;
  }
  expect_honest(c, "lambda_coverage");
}

}  // namespace
}  // namespace granlab
