// Values computed by hand (and agreeing with R's wilcox.test defaults).
#include "deploy/cli/rank_sum.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lcerl {
namespace {

TEST(RankSum, CompleteSeparationFiveByFiveIsExact) {
  // Ranks of A: 1..5, W = 15, U = 0. Only 1 of the C(10,5) = 252 arrangements is as extreme on each side.
  auto r = RankSumTest({1, 2, 3, 4, 5}, {6, 7, 8, 9, 10});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->exact);
  EXPECT_EQ(r->n1, 5);
  EXPECT_EQ(r->n2, 5);
  EXPECT_EQ(r->rank_sum, 15);
  EXPECT_EQ(r->u, 0);
  EXPECT_NEAR(r->p_value, 2.0 / 252, 1e-15);
}

TEST(RankSum, FiveByFiveWithUThree) {
  // A's ranks 1,2,3,5,7: W = 18, U = 3. Rank sums of 5 of 10 ranks with U <= 3: U = 0 (1 way), 1 (1), 2 (2),
  // 3 (3): 7 of 252, two-sided p = 14/252.
  auto r = RankSumTest({0.1, 0.2, 0.3, 0.5, 0.7}, {0.4, 0.6, 0.8, 0.9, 1.0});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->exact);
  EXPECT_EQ(r->rank_sum, 18);
  EXPECT_EQ(r->u, 3);
  EXPECT_NEAR(r->p_value, 14.0 / 252, 1e-15);
  // Swapping the samples mirrors U and keeps p.
  auto s = RankSumTest({0.4, 0.6, 0.8, 0.9, 1.0}, {0.1, 0.2, 0.3, 0.5, 0.7});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->u, 22);
  EXPECT_NEAR(s->p_value, r->p_value, 1e-15);
}

TEST(RankSum, TiesUseMidRanksAndTheCorrectedNormalApproximation) {
  // Pooled 1 2 2 2 3 3 4 5: ranks 1, 3 (x3), 5.5 (x2), 7, 8. A = {1,2,2,3}: W = 1 + 3 + 3 + 5.5 = 12.5, U = 2.5.
  // E[U] = 8; Var[U] = 16/12 * (9 - (24 + 6) / 56) = 11.285714...; z = (2.5 - 8 + 0.5) / sqrt(Var) = -1.48835;
  // p = erfc(1.48835 / sqrt 2) = 0.136658 (R: wilcox.test(c(1,2,2,3), c(2,3,4,5)) gives W = 2.5, p = 0.1367).
  auto r = RankSumTest({1, 2, 2, 3}, {2, 3, 4, 5});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->exact);
  EXPECT_EQ(r->rank_sum, 12.5);
  EXPECT_EQ(r->u, 2.5);
  EXPECT_NEAR(r->z, -5.0 / std::sqrt(16.0 / 12 * (9 - 30.0 / 56)), 1e-12);
  EXPECT_NEAR(r->p_value, 0.13665824773814753, 1e-12);
}

TEST(RankSum, LargeSamplesUseTheNormalApproximation) {
  std::vector<double> a, b;
  for (int i = 0; i < 50; ++i) a.push_back(i), b.push_back(i + 25.5);
  auto r = RankSumTest(a, b);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->exact);
  EXPECT_LT(r->p_value, 1e-3);
  EXPECT_GT(r->p_value, 0);
}

TEST(RankSum, DegenerateSamples) {
  auto one = RankSumTest({1}, {2});  // U = 0, P(U <= 0) = 1/2
  ASSERT_TRUE(one.ok());
  EXPECT_TRUE(one->exact);
  EXPECT_EQ(one->p_value, 1.0);
  auto equal = RankSumTest({3, 3}, {3, 3, 3});  // no variance at all
  ASSERT_TRUE(equal.ok());
  EXPECT_EQ(equal->p_value, 1.0);
  EXPECT_FALSE(RankSumTest({}, {1}).ok());
  EXPECT_FALSE(RankSumTest({NAN}, {1}).ok());
}

}  // namespace
}  // namespace lcerl
