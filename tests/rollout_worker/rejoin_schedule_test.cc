// RejoinSchedule driven by hand-made times: the first rejoin after rejoin_seconds, doubling after each, capped,
// reset once every peer is there; 0 never rejoins.
#include "rollout_worker/rejoin_schedule.h"

#include <gtest/gtest.h>

namespace lcerl::rollout_worker {
namespace {

using Clock = RejoinSchedule::Clock;
using std::chrono::seconds;

TEST(RejoinSchedule, FirstAfterRejoinSecondsThenTwiceAsLongUpToTheCapAndOverOnceConnected) {
  const Clock::time_point t0;
  RejoinSchedule s(15, t0);
  EXPECT_FALSE(s.Due(t0 + seconds(14)));
  EXPECT_TRUE(s.Due(t0 + seconds(15)));
  Clock::time_point t = t0 + seconds(15);
  s.Rejoined(t);
  EXPECT_FALSE(s.Due(t + seconds(29)));
  EXPECT_TRUE(s.Due(t + seconds(30)));
  for (double expected : {60.0, 120.0, 240.0, 300.0, 300.0}) {
    t += seconds(1000);
    s.Rejoined(t);
    EXPECT_EQ(s.next_seconds(), expected);
  }
  s.Connected(t);
  EXPECT_EQ(s.next_seconds(), 15);
  EXPECT_FALSE(s.Due(t + seconds(14)));
  EXPECT_TRUE(s.Due(t + seconds(15)));
}

TEST(RejoinSchedule, ZeroNeverRejoinsAndALongFirstWaitIsItsOwnCap) {
  const Clock::time_point t0;
  RejoinSchedule never(0, t0);
  EXPECT_FALSE(never.Due(t0 + seconds(100000)));
  RejoinSchedule slow(1000, t0);
  slow.Rejoined(t0 + seconds(1000));
  EXPECT_EQ(slow.next_seconds(), 1000) << "never shorter than the configured first wait";
}

}  // namespace
}  // namespace lcerl::rollout_worker
