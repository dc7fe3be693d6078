// The weighted mean and the spread over packings the study reports, and the one reader of
// {value, sigma} that every client command uses.
#include "analysis/weighted_mean.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/engine_json.hpp"

namespace granlab {
namespace {

TEST(WeightedMean, InverseVarianceWeightsAndChiSquare) {
  // 1 ± 0.1 and 2 ± 0.2: weights 100 and 25, mean (100 + 50)/125 = 1.2, σ = 1/sqrt(125).
  const std::vector<Estimate> v = {{1.0, 0.1, 1}, {2.0, 0.2, 1}};
  const WeightedMean m = weighted_mean(v);
  EXPECT_NEAR(m.mean.value, 1.2, 1e-12);
  EXPECT_NEAR(m.mean.sigma, 1.0 / std::sqrt(125.0), 1e-12);
  EXPECT_EQ(m.mean.count, 2);
  EXPECT_EQ(m.dof, 1);
  // χ² = 100 (0.2)² + 25 (0.8)² = 4 + 16 = 20; Birge: σ sqrt(20).
  EXPECT_NEAR(m.chi2, 20.0, 1e-9);
  EXPECT_NEAR(m.birge_sigma(), m.mean.sigma * std::sqrt(20.0), 1e-12);
}

TEST(WeightedMean, EstimatesWithoutSigmaCarryNoWeight) {
  const std::vector<Estimate> v = {{1.0, 0.1, 1}, {5.0, NAN, 1}, {7.0, 0.0, 1}};
  const WeightedMean m = weighted_mean(v);
  EXPECT_EQ(m.mean.count, 1);
  EXPECT_DOUBLE_EQ(m.mean.value, 1.0);
  EXPECT_EQ(weighted_mean(std::vector<Estimate>{{1.0, NAN, 1}}).mean.count, 0);
}

TEST(SampleSpread, StandardDeviationBesideTheMeanSigma) {
  const std::vector<Estimate> v = {{1.0, 0.1, 1}, {2.0, 0.3, 1}, {3.0, 0.2, 1}};
  const SampleSpread s = sample_spread(v);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.standard_deviation, 1.0);
  EXPECT_NEAR(s.mean_sigma, 0.2, 1e-15);
  EXPECT_TRUE(std::isnan(sample_spread(std::vector<Estimate>{{1.0, 0.1, 1}}).mean));
}

TEST(EstimateFromJson, ReadsWhatValueSigmaJsonWrites) {
  const auto e = estimate_from_json(to_json(Estimate{1.5, 0.25, 7}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->value, 1.5);
  EXPECT_EQ(e->sigma, 0.25);
  EXPECT_EQ(e->count, 7);
  const auto no_sigma = estimate_from_json(value_sigma_json(2.0, NAN));
  ASSERT_TRUE(no_sigma);
  EXPECT_TRUE(std::isnan(no_sigma->sigma));
  EXPECT_FALSE(estimate_from_json(value_sigma_json(NAN, 0.1)));  // value null
  EXPECT_FALSE(estimate_from_json(nullptr));
  EXPECT_FALSE(estimate_from_json(nlohmann::json{{"value", "1.5"}}));
}

}  // namespace
}  // namespace granlab
