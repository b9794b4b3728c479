// The report's statistics (deploy/cli/statistics.h) against values computed by hand, and the bootstrap against the
// exact bootstrap distribution, enumerated.
#include "deploy/cli/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lcerl::stats {
namespace {

TEST(Statistics, MedianMeanStd) {
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6}), 3);
  EXPECT_DOUBLE_EQ(SampleStd({2, 4, 4, 4, 5, 5, 7, 9}), std::sqrt(32.0 / 7));
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_TRUE(std::isnan(SampleStd({1})));
}

TEST(Statistics, InterquartileMeanCutsAQuarterFromEachEnd) {
  // n = 5: floor(5/4) = 1 cut from each end -> mean of 2, 3, 4.
  EXPECT_DOUBLE_EQ(InterquartileMean({100, 3, 1, 4, 2}), 3);
  // n = 8: 2 from each end -> mean of 3, 4, 5, 6.
  EXPECT_DOUBLE_EQ(InterquartileMean({8, 7, 6, 5, 4, 3, 2, 1}), 4.5);
  // n = 3: nothing cut (floor(3/4) = 0).
  EXPECT_DOUBLE_EQ(InterquartileMean({0, 0, 9}), 3);
  // The study's shape: five seeds' finals, one outlier low.
  EXPECT_DOUBLE_EQ(InterquartileMean({864, 3170, 2694, 2843, 2718}), (2694.0 + 2718 + 2843) / 3);
  EXPECT_TRUE(std::isnan(InterquartileMean({})));
}

TEST(Statistics, QuantileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.025), 1.1);   // numpy.percentile([1..5], 2.5)
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.975), 4.9);
  EXPECT_DOUBLE_EQ(Quantile({10, 20}, 0.5), 15);
}

// The exact percentile interval of the bootstrap of {a, b, c}: every one of the 27 resamples, equally likely.
Interval ExactBootstrapCi(const std::vector<double>& v, double confidence) {
  std::vector<double> iqms;
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = 0; j < v.size(); ++j)
      for (size_t k = 0; k < v.size(); ++k) iqms.push_back(InterquartileMean({v[i], v[j], v[k]}));
  std::sort(iqms.begin(), iqms.end());
  // The distribution's quantiles (the limit of many replicates): the smallest value with CDF >= q.
  auto q = [&iqms](double p) { return iqms[static_cast<size_t>(std::ceil(p * iqms.size())) - 1]; };
  return {q((1 - confidence) / 2), q((1 + confidence) / 2)};
}

TEST(Statistics, BootstrapMatchesTheEnumeratedDistribution) {
  const std::vector<double> v = {0, 30, 300};
  // n = 3 cuts nothing: the IQM of a resample is its mean. By hand: P(mean 0) = 1/27 < 5 % <= P(mean <= 10) =
  // 4/27; P(mean <= 200) = 23/27 < 95 % <= P(mean <= 210) = 26/27.
  const Interval exact = ExactBootstrapCi(v, 0.9);
  EXPECT_DOUBLE_EQ(exact.low, 10);
  EXPECT_DOUBLE_EQ(exact.high, 210);
  const Interval ci = IqmBootstrapCi({v}, 20000, 0.9, /*seed=*/7);
  EXPECT_NEAR(ci.low, exact.low, 1e-9);
  EXPECT_NEAR(ci.high, exact.high, 1e-9);
}

TEST(Statistics, BootstrapIsAFunctionOfItsSeed) {
  const std::vector<std::vector<double>> strata = {{864, 3170, 2694, 2843, 2718}, {100, 102, 181}};
  const Interval a = IqmBootstrapCi(strata, 2000, 0.95, 3), b = IqmBootstrapCi(strata, 2000, 0.95, 3);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LE(a.low, InterquartileMean({864, 3170, 2694, 2843, 2718, 100, 102, 181}));
  EXPECT_GE(a.high, a.low);
  // A sample of one value has no spread.
  const Interval one = IqmBootstrapCi({{5, 5, 5}}, 100, 0.95, 0);
  EXPECT_EQ(one.low, 5);
  EXPECT_EQ(one.high, 5);
  EXPECT_TRUE(std::isnan(IqmBootstrapCi({{}}, 100, 0.95, 0).low));
}

TEST(Statistics, StratifiedBootstrapKeepsEachStratumsSize) {
  // Two strata far apart: every replicate pools two values of each, so its IQM (n = 4: one cut from each end)
  // is the mean of one value from each stratum's resample: never below (0 + 100) / 2 or above (1 + 101) / 2.
  const Interval ci = IqmBootstrapCi({{0, 1}, {100, 101}}, 5000, 0.99, 1);
  EXPECT_GE(ci.low, 50);
  EXPECT_LE(ci.high, 51);
}

TEST(Statistics, CollapseCountAndArea) {
  const std::vector<int64_t> steps = {0, 10, 20, 30, 40, 50};
  const std::vector<double> returns = {10, 300, 100, 400, 199, 350};
  // From step 20 on: 100 < 150 (half of 300), 199 < 200 (half of 400); 350 is not.
  EXPECT_EQ(CollapseCount(steps, returns, 20), 2);
  // From step 40 on: only 199.
  EXPECT_EQ(CollapseCount(steps, returns, 40), 1);
  // A best that is not positive counts nothing (returns of a task below zero).
  EXPECT_EQ(CollapseCount({0, 1, 2}, {-10, -50, -100}, 0), 0);
  EXPECT_DOUBLE_EQ(AreaUnderCurve(returns), (10 + 300 + 100 + 400 + 199 + 350) / 6.0);
}

}  // namespace
}  // namespace lcerl::stats
