// CommandLedger (common/dds/command_ledger.h): each (issuer, command id) once, however commands interleave, within
// its capacity.
#include "common/dds/command_ledger.h"

#include <gtest/gtest.h>

namespace lcerl::dds {
namespace {

TEST(CommandLedger, EachCommandOnceWhenIssuersInterleave) {
  CommandLedger ledger;
  EXPECT_TRUE(ledger.FirstTime("launcher 7", 1));
  EXPECT_TRUE(ledger.FirstTime("lcerl-topics h-9", 1)) << "another issuer's command 1";
  // lcerl-topics writes its command again as each new reader matches; the launcher's comes in between.
  EXPECT_FALSE(ledger.FirstTime("launcher 7", 1));
  EXPECT_FALSE(ledger.FirstTime("lcerl-topics h-9", 1));
  EXPECT_FALSE(ledger.FirstTime("launcher 7", 1));
  EXPECT_TRUE(ledger.FirstTime("launcher 7", 2));
}

TEST(CommandLedger, KeepsTheNewestCapacityNames) {
  CommandLedger ledger(3);
  for (uint64_t id = 1; id <= 3; ++id) EXPECT_TRUE(ledger.FirstTime("demo", id));
  EXPECT_FALSE(ledger.FirstTime("demo", 1));
  EXPECT_TRUE(ledger.FirstTime("demo", 4));  // forgets 1
  EXPECT_FALSE(ledger.FirstTime("demo", 2));
  EXPECT_TRUE(ledger.FirstTime("demo", 1)) << "older than the capacity: new again";
}

}  // namespace
}  // namespace lcerl::dds
