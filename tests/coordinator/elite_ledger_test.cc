// EliteLedger: each elite task compared once both counts are in, whichever comes first; the lag bound's state.
#include "coordinator/elite_ledger.h"

#include <gtest/gtest.h>

namespace lcerl::coordinator {
namespace {

TEST(EliteLedger, ATaskIsComparedOnceBothCountsAreInWhicheverComesFirst) {
  EliteLedger ledger;
  ledger.Submitted(1);
  ledger.Submitted(2);
  EXPECT_FALSE(ledger.AllApplied());
  ledger.EpisodeRan(1, 40);  // the result first
  ledger.Applied(2, 25);     // the learner first
  int64_t expected = 0, applied = 0;
  ASSERT_TRUE(ledger.Reconcile(&expected, &applied).ok());
  EXPECT_EQ(expected, 0) << "neither task has both counts yet";
  EXPECT_EQ(applied, 0);
  EXPECT_FALSE(ledger.AllApplied()) << "task 1 is not applied";

  ledger.Applied(1, 40);
  ledger.EpisodeRan(2, 25);
  EXPECT_TRUE(ledger.AllApplied());
  ASSERT_TRUE(ledger.Reconcile(&expected, &applied).ok());
  EXPECT_EQ(expected, 65);
  EXPECT_EQ(applied, 65);
  ASSERT_TRUE(ledger.Reconcile(&expected, &applied).ok());
  EXPECT_EQ(expected, 65) << "a reconciled task is forgotten, not counted twice";
}

TEST(EliteLedger, AMismatchIsNamedAndStillCounted) {
  EliteLedger ledger;
  for (uint64_t task : {7u, 8u}) ledger.Submitted(task);
  ledger.Applied(7, 39);
  ledger.EpisodeRan(7, 40);
  ledger.Applied(8, 12);
  ledger.EpisodeRan(8, 12);
  int64_t expected = 100, applied = 100;
  const Status s = ledger.Reconcile(&expected, &applied);
  EXPECT_EQ(s.code(), Status::Code::kInternal);
  EXPECT_EQ(s.message(), "learner applied 39 transitions of elite task 7, its episode has 40");
  EXPECT_EQ(expected, 152);
  EXPECT_EQ(applied, 151);
}

}  // namespace
}  // namespace lcerl::coordinator
