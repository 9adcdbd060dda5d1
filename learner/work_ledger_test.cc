// WorkLedger: liveness by progress. A holder is overdue when it sits on an unfinished unit past
// its deadline (the floor, first_factor times it for a first delivery, a few times its measured
// interval when that is longer); finished units and idle actors never are; a unit taken away
// goes to another candidate, rotating, and back to its holder only if it is the only one.
#include "learner/work_ledger.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

using Ids = std::vector<std::string>;

TEST(WorkLedgerTest, AHolderThatDeliversNothingIsOverdueAfterItsFirstDeadline) {
  WorkLedger ledger(WorkDeadlines{5.0, 4.0, 2.0});
  ledger.Deal(0, "a", 100.0);
  ledger.Deal(1, "b", 100.0);
  EXPECT_DOUBLE_EQ(ledger.DeadlineOf("a"), 10.0);  // its first delivery: twice the floor
  ledger.Moved(1, 101.0);                          // b delivers, a does not
  EXPECT_DOUBLE_EQ(ledger.DeadlineOf("b"), 5.0);   // delivered: the floor
  EXPECT_TRUE(ledger.Overdue(105.9).empty());
  EXPECT_EQ(ledger.Overdue(106.5), Ids{"b"});  // b's 5 s since its delivery
  ledger.Moved(1, 106.6);
  EXPECT_EQ(ledger.Overdue(110.5), Ids{"a"});  // a: nothing in 10.5 s
  EXPECT_DOUBLE_EQ(ledger.IdleOf("a", 110.5), 10.5);
  EXPECT_EQ(ledger.UnitsOf("a"), std::vector<uint32_t>{0});
}

TEST(WorkLedgerTest, AUnitIsOfferedToEveryActorDealtItOrGivenACopyUntilCleared) {
  WorkLedger ledger;
  ledger.Deal(0, "a", 1.0);
  ledger.Offer(0, "c");      // a copy: a stays the holder
  ledger.Deal(0, "b", 2.0);  // taken from a: a's work of it still counts
  ledger.Offer(7, "c");      // a unit never dealt has no copies
  EXPECT_TRUE(ledger.WasOffered(0, "a"));
  EXPECT_TRUE(ledger.WasOffered(0, "b"));
  EXPECT_TRUE(ledger.WasOffered(0, "c"));
  EXPECT_EQ(ledger.HolderOf(0), "b");
  EXPECT_FALSE(ledger.WasOffered(0, "d"));
  EXPECT_FALSE(ledger.WasOffered(1, "a"));
  EXPECT_FALSE(ledger.WasOffered(7, "c"));
  ledger.Clear();
  EXPECT_FALSE(ledger.WasOffered(0, "a"));
}

TEST(WorkLedgerTest, FinishedUnitsAndIdleActorsAreNeverOverdue) {
  WorkLedger ledger(WorkDeadlines{5.0, 4.0, 2.0});
  ledger.Deal(0, "a", 0.0);
  ledger.Moved(0, 1.0);
  ledger.Finished(0);
  EXPECT_TRUE(ledger.finished(0));
  EXPECT_TRUE(ledger.UnitsOf("a").empty());
  EXPECT_TRUE(ledger.Overdue(1000.0).empty());  // its work is done: it waits for more
  EXPECT_DOUBLE_EQ(ledger.IdleOf("a", 1000.0), 0.0);
  ledger.Moved(7, 2.0);  // a unit never dealt: nothing
  EXPECT_EQ(ledger.HolderOf(7), "");
}

TEST(WorkLedgerTest, TheDeadlineFollowsTheHoldersMeasuredIntervals) {
  WorkLedger ledger(WorkDeadlines{1.0, 4.0, 2.0});
  ledger.Deal(0, "slow", 0.0);
  for (int k = 1; k <= 10; ++k) ledger.Moved(0, 3.0 * k);  // a delivery every 3 s
  EXPECT_NEAR(ledger.DeadlineOf("slow"), 12.0, 1e-9);      // 4 x 3 s, above the 1 s floor
  EXPECT_TRUE(ledger.Overdue(30.0 + 11.0).empty());
  EXPECT_EQ(ledger.Overdue(30.0 + 12.5), Ids{"slow"});
  // arrivals in one burst (an episode's frames) are one delivery: no tiny intervals
  ledger.Deal(1, "bursty", 0.0);
  ledger.Moved(1, 1.0);
  for (int k = 0; k < 9; ++k) ledger.Moved(1, 1.0 + 0.001 * k);
  EXPECT_DOUBLE_EQ(ledger.DeadlineOf("bursty"), 1.0);
  ledger.Moved(1, 3.0);
  EXPECT_NEAR(ledger.DeadlineOf("bursty"), 4.0 * (3.0 - 1.008), 1e-9);
  // the rates outlive a new round; its first delivery has twice the deadline again
  ledger.Clear();
  EXPECT_EQ(ledger.HolderOf(0), "");
  ledger.Deal(0, "slow", 100.0);
  EXPECT_NEAR(ledger.DeadlineOf("slow"), 24.0, 1e-9);
}

TEST(WorkLedgerTest, AUnitTakenAwayGoesToAnotherActorInTurnNeverBackToItsHolder) {
  WorkLedger ledger;
  const Ids actors = {"a", "b", "c"};
  ledger.Deal(0, "a", 0.0);
  const std::string first = ledger.PickFor(0, "a", actors);
  EXPECT_NE(first, "a");
  ledger.Deal(0, first, 1.0);
  const std::string second = ledger.PickFor(0, first, actors);
  EXPECT_NE(second, first);
  // repeated stalls of one unit visit the others in turn
  ledger.Deal(0, second, 2.0);
  EXPECT_NE(ledger.PickFor(0, second, actors), second);
  EXPECT_EQ(ledger.Deals(0), 3);
  // the holder itself only when it is the only candidate; nobody when there are none
  EXPECT_EQ(ledger.PickFor(0, "a", {"a"}), "a");
  EXPECT_EQ(ledger.PickFor(0, "a", {}), "");
  EXPECT_EQ(ledger.PickFor(0, "gone", {"b"}), "b");
}

TEST(WorkLedgerTest, ADealToABusyHolderRestartsItsClockButKeepsItsRate) {
  WorkLedger ledger(WorkDeadlines{5.0, 4.0, 2.0});
  ledger.Deal(0, "a", 0.0);
  ledger.Moved(0, 1.0);
  ledger.Deal(1, "a", 4.0);  // more work while it works: not a first delivery
  EXPECT_DOUBLE_EQ(ledger.DeadlineOf("a"), 5.0);
  EXPECT_TRUE(ledger.Overdue(8.9).empty());
  EXPECT_EQ(ledger.Overdue(9.5), Ids{"a"});
  EXPECT_EQ(ledger.UnitsOf("a"), (std::vector<uint32_t>{0, 1}));
}

}  // namespace
}  // namespace clrvis
