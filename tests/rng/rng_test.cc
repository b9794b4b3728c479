#include "common/rng/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lcerl {
namespace {

TEST(RngTest, SameStreamSameDraws) {
  Rng a = Rng::Stream(7, "exploration", 3);
  Rng b = Rng::Stream(7, "exploration", 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, PurposeSeedAndIndexSeparateStreams) {
  const uint64_t base = Rng::Stream(7, "exploration", 3).NextU64();
  EXPECT_NE(base, Rng::Stream(8, "exploration", 3).NextU64());
  EXPECT_NE(base, Rng::Stream(7, "mutation", 3).NextU64());
  EXPECT_NE(base, Rng::Stream(7, "exploration", 4).NextU64());
}

TEST(RngTest, UniformAndNormalMoments) {
  Rng rng = Rng::Stream(1, "moments");
  const int n = 200000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0;
  for (int i = 0; i < n; ++i) {
    double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    double z = rng.Normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  EXPECT_NEAR(sum_u / n, 0.5, 0.005);
  EXPECT_NEAR(sum_n / n, 0.0, 0.01);
  EXPECT_NEAR(sum_n2 / n, 1.0, 0.015);
}

TEST(RngTest, BelowIsInRangeAndCoversIt) {
  Rng rng(42);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    uint64_t k = rng.Below(7);
    ASSERT_LT(k, 7u);
    ++hits[k];
  }
  for (int h : hits) EXPECT_GT(h, 800);
}

}  // namespace
}  // namespace lcerl
