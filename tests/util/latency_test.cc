#include "common/util/latency.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lcerl {
namespace {

TEST(LatencyHistogram, EmptyHasNoFigures) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.Percentile(0.5), 0);
  EXPECT_EQ(h.mean_ms(), 0);
}

TEST(LatencyHistogram, PercentilesAreWithinOneBucketAboveTheTrueValue) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.Add(0.01 * i);  // 0.01 .. 10 ms
  EXPECT_EQ(h.count(), 1000);
  EXPECT_NEAR(h.mean_ms(), 5.005, 1e-9);
  EXPECT_DOUBLE_EQ(h.max_ms(), 10.0);
  const double p50 = h.Percentile(0.5), p99 = h.Percentile(0.99);
  EXPECT_GE(p50, 5.0);
  EXPECT_LE(p50, 5.0 * 1.26);
  EXPECT_GE(p99, 9.9);
  EXPECT_LE(p99, 10.0);  // capped at the largest value seen
  EXPECT_LE(h.Percentile(0.0), 0.01 * 1.26);
}

TEST(LatencyHistogram, NegativeAndNanCountAsZeroAndHugeValuesLandInTheLastBucket) {
  LatencyHistogram h;
  h.Add(-3);
  h.Add(std::nan(""));
  h.Add(1e9);
  EXPECT_EQ(h.count(), 3);
  EXPECT_LE(h.Percentile(0.5), 1e-3);
  EXPECT_DOUBLE_EQ(h.Percentile(1.0), 1e9);
}

TEST(MillisecondsSince, UnsetStampIsNanAndARecentStampIsSmallAndPositive) {
  EXPECT_TRUE(std::isnan(MillisecondsSince(0)));
  const double ms = MillisecondsSince(RealtimeNs() - 2'000'000);
  EXPECT_GE(ms, 2.0);
  EXPECT_LT(ms, 1000.0);
}

}  // namespace
}  // namespace lcerl
